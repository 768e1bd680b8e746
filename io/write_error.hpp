#pragma once
// A failed write of an output file (a results file, its row journal, a shard, a merge, the
// gravity surrogate cache): which file, the operating system's reason and what was being
// written. The reason is errno of the failed call (ENOSPC when the disk is full, EDQUOT over
// a quota, EFBIG past a file-size limit - SIGXFSZ is ignored so that the limit arrives this
// way - EIO for a failing device); 0 when the OS gave none.
//
// HDF5 reports its file driver's errno only as text on its error stack ("..., errno = 28,
// error message = 'No space left on device', ..."): note_hdf5_failure() reads it from there
// right after a failed call, before the next call clears the stack.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace perilune::io {

class WriteError : public std::runtime_error {
 public:
  WriteError(const std::filesystem::path& file, int os_error, const std::string& doing);
  const std::filesystem::path& file() const { return file_; }
  int os_error() const { return os_error_; }
  // "No space left on device (ENOSPC)", or "unknown reason" when os_error is 0.
  std::string reason() const;

 private:
  std::filesystem::path file_;
  int os_error_ = 0;
};

// write(2) until all n bytes are written (retrying after signals); false with errno set.
bool write_fully(int fd, const char* p, std::size_t n);

// Writes a small text file (a tuned campaign, a JSON report) to a temporary name and renames
// it into place, so a failure leaves the old file or none, never half of one. Throws WriteError.
void write_text_file(const std::filesystem::path& path, const std::string& text);

// "No space left on device (ENOSPC)" for errno 28.
std::string describe_os_error(int err);

// Records errno from the HDF5 error stack of this thread (call it right after a failed HDF5
// call); take_hdf5_os_error() returns the last one recorded and forgets it (0 if none).
void note_hdf5_failure();
int take_hdf5_os_error();

// Keeps HDF5 from closing still-open files when the process exits (H5dont_atexit; call it
// before any other HDF5 call). Every file is closed explicitly by its owner; the one a failed
// write left open must not be flushed again at exit, and HDF5 1.10 crashes trying.
void skip_hdf5_exit_handler();

}  // namespace perilune::io
