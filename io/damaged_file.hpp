#pragma once
// A results file (or another file Perilune reads back) whose bytes fail HDF5's checks or
// Perilune's own: a metadata block with a bad checksum, a stored campaign that does not parse.
// The commands refuse it with exit status 2 and this message, which names the file and the part
// that could not be read, and says what to do.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace perilune::io {

class DamagedFile : public std::runtime_error {
 public:
  DamagedFile(const std::filesystem::path& file, const std::string& what)
      : std::runtime_error(file.string() + ": damaged, " + what +
                           "; the file cannot be trusted: restore it from a copy, or run its campaign again "
                           "(--resume reuses the rows of its journal, if one is left)") {}
};

// Rows of one dataset that HDF5 cannot read: a chunk whose Fletcher-32 checksum fails, or a
// damaged chunk index. Names the dataset and the rows; --resume flies such rows again (or takes
// them from the journal), every other reader refuses the file.
class UnreadableRows : public std::runtime_error {
 public:
  UnreadableRows(const std::string& dataset, std::size_t begin, std::size_t end)
      : std::runtime_error(dataset + " rows " + std::to_string(begin) + "-" + std::to_string(end - 1) +
                           " cannot be read (a failed checksum or a damaged chunk)"),
        begin_(begin), end_(end) {}
  std::size_t begin() const { return begin_; }
  std::size_t end() const { return end_; }

 private:
  std::size_t begin_, end_;
};

}  // namespace perilune::io
