#pragma once
// FILE.journal: an append-only copy of every final row of a results file, kept beside it
// while a campaign writes the file, so that no computed row is lost when the HDF5 file is.
// HDF5 promises a readable file after a crash between flushes (SWMR), but not after a write
// that fails in the middle of a flush (disk full, quota, file-size limit, EIO): its metadata
// can then be torn. `perilune run --resume` takes the final rows of the file, of this journal
// and of a resume source together, and rebuilds the file from the journal when the file is
// unreadable (campaigns/campaign_runner.cpp).
//
// The journal is synced before each checkpoint of the results file, so it holds every row the
// file holds (and rows written since); it is removed once the file is complete and closed.
//
// Layout, native byte order (it is read by the build that wrote it, like the MPI messages):
//   header  "perilune-row-journal 1\n", u32 n + n bytes campaign sha256 (hex),
//           u32 CRC-32 of everything before it
//   record  u32 stored length L, u32 raw length, u32 CRC-32 of the L bytes, then the L bytes:
//           io::encode_rows of one row, deflated by zlib (level 1)
// A record counts once its CRC matches: a torn last record (a crash or a failed write in the
// middle of it) is ignored, with anything after it.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/sample_row.hpp"
#include "io/sample_row_codec.hpp"

namespace perilune::io {

std::filesystem::path journal_path(const std::filesystem::path& results_file);

class RowJournal {
 public:
  // Writes the header and the `initial` rows to PATH.tmp, syncs it and renames it over `path`,
  // so an existing journal is only ever replaced by a complete one. Throws WriteError.
  RowJournal(const std::filesystem::path& path, const std::string& campaign_sha256, std::span<const SampleRow> initial);
  // Writes the header to PATH.tmp only: rows appended and synced stay there, and `path` (an
  // older journal being read for --resume, say) is replaced by commit().
  struct Deferred {};
  RowJournal(const std::filesystem::path& path, const std::string& campaign_sha256, Deferred);
  // Syncs and renames PATH.tmp over `path` (once). Throws WriteError.
  void commit();
  bool committed() const { return committed_; }
  ~RowJournal();
  RowJournal(const RowJournal&) = delete;
  RowJournal& operator=(const RowJournal&) = delete;

  // Buffers a row; it is durable after the next sync().
  void append(const SampleRow& row);
  // Writes the buffered rows and waits for the device (fdatasync). Throws WriteError; the
  // rows synced before stay valid.
  void sync();
  std::size_t synced_rows() const { return synced_rows_; }
  const std::filesystem::path& path() const { return path_; }
  // Deletes the journal: the results file is complete.
  void remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool committed_ = false;
  void seal();  // the rows appended since the last record become one record in buffer_
  RowEncoder raw_;
  std::vector<char> buffer_;
  std::size_t buffered_rows_ = 0, synced_rows_ = 0;
  long long synced_bytes_ = 0;
};

struct JournalContents {
  std::string campaign_sha256;
  std::vector<SampleRow> rows;
  std::size_t ignored_bytes = 0;  // a torn or corrupt tail
};
// Reads a journal. Throws std::runtime_error naming the file when it is not one.
JournalContents read_journal(const std::filesystem::path& path);

// The same, one record at a time (a journal can hold millions of rows).
class JournalReader {
 public:
  explicit JournalReader(const std::filesystem::path& path);  // reads and checks the header
  ~JournalReader();
  JournalReader(const JournalReader&) = delete;
  JournalReader& operator=(const JournalReader&) = delete;
  const std::string& campaign_sha256() const { return sha_; }
  // The next record's rows; false at the end or at the first torn or corrupt record.
  bool next(std::vector<SampleRow>& rows);
  std::size_t ignored_bytes() const { return ignored_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string sha_;
  std::size_t ignored_ = 0;
};

}  // namespace perilune::io
