#include "io/row_journal.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "io/byte_buffer.hpp"
#include "io/sample_row_codec.hpp"
#include "io/write_error.hpp"

namespace perilune::io {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[] = "perilune-row-journal 1\n";
constexpr std::size_t kRowsPerRecord = 4096;  // rows of one record when the journal starts with many

std::uint32_t crc_of(const char* p, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

// write(2) until done; false with errno set on failure.
bool write_fully(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void sync_directory(const fs::path& dir) {
  const int d = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d >= 0) {
    ::fsync(d);  // the rename is durable; a failure here loses nothing already written
    ::close(d);
  }
}

std::vector<char> header(const std::string& sha) {
  ByteWriter w;
  for (const char* c = kMagic; *c; ++c) w.put(*c);
  w.put_string(sha);
  w.put(crc_of(w.data().data(), w.data().size()));
  return std::move(w.data());
}

}  // namespace

fs::path journal_path(const fs::path& results_file) { return results_file.string() + ".journal"; }

RowJournal::RowJournal(const fs::path& path, const std::string& campaign_sha256, std::span<const SampleRow> initial)
    : path_(path) {
  const fs::path tmp = path.string() + ".tmp";
  fd_ = ::open(tmp.c_str(), O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(tmp, errno, "create the row journal");
  buffer_ = header(campaign_sha256);
  for (const SampleRow& r : initial) {
    append(r);
    if (raw_.rows() == kRowsPerRecord) seal();
  }
  try {
    sync();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw WriteError(path, err, "rename the row journal into place");
  }
  sync_directory(path.parent_path());
}

RowJournal::~RowJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RowJournal::append(const SampleRow& row) { raw_.add(row); }

// The buffered rows as one record: deflated together (zlib's set-up costs more than a small
// row, and rows of one campaign compress well against each other).
void RowJournal::seal() {
  if (raw_.rows() == 0) return;
  const std::size_t rows = raw_.rows();
  const std::vector<char> raw = raw_.take();
  uLongf stored = compressBound(static_cast<uLong>(raw.size()));
  std::vector<char> z(stored);
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &stored, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 1) != Z_OK)
    throw std::runtime_error("row journal: zlib could not deflate a block of rows");
  ByteWriter w;
  w.put(static_cast<std::uint32_t>(stored));
  w.put(static_cast<std::uint32_t>(raw.size()));
  w.put(crc_of(z.data(), stored));
  buffer_.insert(buffer_.end(), w.data().begin(), w.data().end());
  buffer_.insert(buffer_.end(), z.begin(), z.begin() + static_cast<std::ptrdiff_t>(stored));
  buffered_rows_ += rows;
}

void RowJournal::sync() {
  if (fd_ < 0) throw std::logic_error("row journal " + path_.string() + " is closed");
  seal();
  if (!write_fully(fd_, buffer_.data(), buffer_.size()) || ::fdatasync(fd_) != 0) {
    const int err = errno;
    // Cut a torn record off (best effort: the reader ignores one anyway).
    if (::ftruncate(fd_, synced_bytes_) == 0) ::lseek(fd_, synced_bytes_, SEEK_SET);
    throw WriteError(path_, err, "append to the row journal");
  }
  synced_bytes_ += static_cast<long long>(buffer_.size());
  synced_rows_ += buffered_rows_;
  buffered_rows_ = 0;
  buffer_.clear();
}

void RowJournal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove(path_, ec);
}

JournalContents read_journal(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the row journal");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t magic = sizeof kMagic - 1;
  JournalContents out;
  std::size_t pos = 0;
  try {
    ByteReader h(bytes);
    for (std::size_t k = 0; k < magic; ++k)
      if (h.get<char>() != kMagic[k]) throw std::runtime_error("bad magic");
    out.campaign_sha256 = h.get_string();
    pos = magic + 4 + out.campaign_sha256.size();
    if (h.get<std::uint32_t>() != crc_of(bytes.data(), pos)) throw std::runtime_error("header checksum");
    pos += 4;
  } catch (const std::exception&) {
    throw std::runtime_error(path.string() + ": not a Perilune row journal (or its header is damaged)");
  }
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 12) break;
    std::uint32_t stored, raw, crc;
    std::memcpy(&stored, bytes.data() + pos, 4);
    std::memcpy(&raw, bytes.data() + pos + 4, 4);
    std::memcpy(&crc, bytes.data() + pos + 8, 4);
    if (bytes.size() - pos - 12 < stored || crc_of(bytes.data() + pos + 12, stored) != crc) break;
    std::vector<char> decoded(raw);
    uLongf n = raw;
    if (uncompress(reinterpret_cast<Bytef*>(decoded.data()), &n, reinterpret_cast<const Bytef*>(bytes.data() + pos + 12),
                   stored) != Z_OK || n != raw)
      break;
    std::vector<SampleRow> rows;
    try {
      rows = decode_rows(decoded);
    } catch (const std::exception&) {
      break;
    }
    for (SampleRow& r : rows) out.rows.push_back(std::move(r));
    pos += 12 + stored;
  }
  out.ignored_bytes = bytes.size() - pos;
  return out;
}

}  // namespace perilune::io
