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

RowJournal::RowJournal(const fs::path& path, const std::string& campaign_sha256, Deferred) : path_(path) {
  const fs::path tmp = path.string() + ".tmp";
  fd_ = ::open(tmp.c_str(), O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(tmp, errno, "create the row journal");
  buffer_ = header(campaign_sha256);
}

RowJournal::RowJournal(const fs::path& path, const std::string& campaign_sha256, std::span<const SampleRow> initial)
    : RowJournal(path, campaign_sha256, Deferred{}) {
  for (const SampleRow& r : initial) {
    append(r);
    if (raw_.rows() == kRowsPerRecord) seal();
  }
  commit();
}

void RowJournal::commit() {
  if (committed_) return;
  const fs::path tmp = path_.string() + ".tmp";
  auto give_up = [&](int err, const char* what) {
    ::close(fd_);
    fd_ = -1;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw WriteError(path_, err, what);
  };
  try {
    sync();
  } catch (const WriteError& e) {
    give_up(e.os_error(), "sync the row journal");
  }
  if (::rename(tmp.c_str(), path_.c_str()) != 0) give_up(errno, "rename the row journal into place");
  sync_directory(path_.parent_path());
  committed_ = true;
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
  fs::remove(committed_ ? path_ : fs::path(path_.string() + ".tmp"), ec);
}

struct JournalReader::Impl {
  std::ifstream in;
  fs::path path;
  std::uint64_t size = 0;  // bytes in the file: no record length read from it may exceed what is left
};

JournalReader::JournalReader(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->in.open(path, std::ios::binary);
  if (!impl_->in) throw std::runtime_error(path.string() + ": cannot open the row journal");
  std::error_code ec;
  impl_->size = fs::file_size(path, ec);
  const std::size_t magic = sizeof kMagic - 1;
  std::vector<char> head(magic + 4);
  try {
    if (!impl_->in.read(head.data(), static_cast<std::streamsize>(head.size()))) throw std::runtime_error("short");
    if (std::memcmp(head.data(), kMagic, magic) != 0) throw std::runtime_error("bad magic");
    std::uint32_t n = 0;
    std::memcpy(&n, head.data() + magic, 4);
    if (n > 4096) throw std::runtime_error("bad length");
    sha_.resize(n);
    if (!impl_->in.read(sha_.data(), n)) throw std::runtime_error("short");
    std::uint32_t crc = 0;
    if (!impl_->in.read(reinterpret_cast<char*>(&crc), 4)) throw std::runtime_error("short");
    head.insert(head.end(), sha_.begin(), sha_.end());
    if (crc != crc_of(head.data(), head.size())) throw std::runtime_error("header checksum");
  } catch (const std::exception&) {
    throw std::runtime_error(path.string() + ": not a Perilune row journal (or its header is damaged)");
  }
}

JournalReader::~JournalReader() = default;

bool JournalReader::next(std::vector<SampleRow>& rows) {
  rows.clear();
  std::istream& in = impl_->in;
  const std::streampos at = in.tellg();
  auto stop = [&] {
    in.clear();
    in.seekg(0, std::ios::end);
    ignored_ = static_cast<std::size_t>(in.tellg() - at);
    return false;
  };
  std::uint32_t h[3];
  if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return in.gcount() == 0 ? false : stop();
  const std::uint32_t stored = h[0], raw = h[1], crc = h[2];
  // The lengths are not under the CRC (it covers the stored bytes): a damaged length must not
  // reach the allocator. A record lies within the file, and deflate expands at most 1032:1.
  const std::uint64_t left = impl_->size - static_cast<std::uint64_t>(in.tellg());
  if (stored > left || static_cast<std::uint64_t>(raw) > 1032ull * stored + 1024) return stop();
  std::vector<char> z(stored);
  if (!in.read(z.data(), stored) || crc_of(z.data(), stored) != crc) return stop();
  std::vector<char> decoded(raw);
  uLongf n = raw;
  if (uncompress(reinterpret_cast<Bytef*>(decoded.data()), &n, reinterpret_cast<const Bytef*>(z.data()), stored) != Z_OK ||
      n != raw)
    return stop();
  try {
    rows = decode_rows(decoded);
  } catch (const std::exception&) {
    rows.clear();
    return stop();
  }
  return true;
}

JournalContents read_journal(const fs::path& path) {
  JournalReader r(path);
  JournalContents out;
  out.campaign_sha256 = r.campaign_sha256();
  std::vector<SampleRow> rows;
  while (r.next(rows))
    for (SampleRow& x : rows) out.rows.push_back(std::move(x));
  out.ignored_bytes = r.ignored_bytes();
  return out;
}

}  // namespace perilune::io
