// The row journal (io/row_journal.hpp) and write errors (io/write_error.hpp): rows survive a
// round trip bit for bit, a torn or corrupted tail is cut off at the last whole record, an
// existing journal is only replaced by a complete one, and a failed write names the file and
// the OS reason - for the journal's own writes and for HDF5's (its errno read from the error
// stack), here under a file-size limit set by the test (EFBIG; SIGXFSZ ignored as perilune does).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "io/results_file.hpp"
#include "io/row_journal.hpp"
#include "io/write_error.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace perilune;

namespace {

io::SampleRow row(std::size_t k, io::SampleStatus st, std::size_t n_out) {
  io::SampleRow r;
  r.index = k;
  r.status = st;
  r.stop_event = st == io::SampleStatus::kImpact ? "impact" : "max_days";
  r.message = k % 3 == 0 ? "" : "why sample " + std::to_string(k) + " ended";
  r.wall_seconds = 0.125 * static_cast<double>(k) + 1e-17;
  r.values = {std::sqrt(static_cast<double>(k)), -1.0 / 3.0, std::nan(""), 1e300};
  r.trajectory.assign(2, std::vector<float>(n_out));
  for (std::size_t v = 0; v < 2; ++v)
    for (std::size_t t = 0; t < n_out; ++t) r.trajectory[v][t] = static_cast<float>(std::sin(0.01 * static_cast<double>(t * (k + v + 1))));
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_equal(const io::SampleRow& a, const io::SampleRow& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.stop_event, b.stop_event);
  EXPECT_EQ(a.message, b.message);
  EXPECT_TRUE(same_bits(a.wall_seconds, b.wall_seconds));
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) EXPECT_TRUE(same_bits(a.values[k], b.values[k])) << k;
  EXPECT_EQ(a.trajectory, b.trajectory);
}

const std::string kSha(64, 'a');

}  // namespace

TEST(RowJournal, RowsRoundTripBitForBitWithEveryStatus) {
  const fs::path dir = perilune::testing::temp_dir("journal-roundtrip");
  const fs::path p = io::journal_path(dir / "r.h5");
  EXPECT_EQ(p.filename(), "r.h5.journal");
  std::vector<io::SampleRow> rows = {row(0, io::SampleStatus::kImpact, 50), row(7, io::SampleStatus::kMaxDuration, 50)};
  {
    io::RowJournal j(p, kSha, rows);  // the initial rows: synced before the constructor returns
    EXPECT_EQ(j.synced_rows(), 2u);
    rows.push_back(row(3, io::SampleStatus::kFailed, 50));
    rows.push_back(row(9, io::SampleStatus::kSkipped, 0));
    j.append(rows[2]);
    j.append(rows[3]);
    EXPECT_EQ(j.synced_rows(), 2u) << "appended rows count once synced";
    j.sync();
    EXPECT_EQ(j.synced_rows(), 4u);
  }
  const io::JournalContents got = io::read_journal(p);
  EXPECT_EQ(got.campaign_sha256, kSha);
  EXPECT_EQ(got.ignored_bytes, 0u);
  ASSERT_EQ(got.rows.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) expect_equal(got.rows[k], rows[k]);
  fs::remove_all(dir);
}

// A record (the rows of one sync) torn by a crash or a failed write, or damaged later, ends
// the journal there: the whole records before it are read, nothing after it.
TEST(RowJournal, TornOrCorruptTailIsCutAtTheLastWholeRecord) {
  const fs::path dir = perilune::testing::temp_dir("journal-torn");
  const fs::path p = dir / "t.h5.journal";
  std::vector<io::SampleRow> rows;
  for (std::size_t k = 0; k < 5; ++k) rows.push_back(row(k, io::SampleStatus::kImpact, 200));
  auto write_one_record_per_row = [&] {
    io::RowJournal j(p, kSha, std::span<const io::SampleRow>{});
    for (const io::SampleRow& r : rows) {
      j.append(r);
      j.sync();  // one record per sync
    }
  };
  write_one_record_per_row();
  const auto full = fs::file_size(p);
  fs::resize_file(p, full - 7);  // the last record torn
  io::JournalContents got = io::read_journal(p);
  ASSERT_EQ(got.rows.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) expect_equal(got.rows[k], rows[k]);
  EXPECT_GT(got.ignored_bytes, 0u);

  write_one_record_per_row();
  {  // one flipped bit in the middle of the file: the record holding it and the rest go
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(full / 2));
    f.put('\x5a');
  }
  got = io::read_journal(p);
  EXPECT_LT(got.rows.size(), 5u);
  EXPECT_GE(got.rows.size(), 1u);
  for (std::size_t k = 0; k < got.rows.size(); ++k) expect_equal(got.rows[k], rows[k]);

  // A damaged length field (not under the CRC) claiming gigabytes ends the journal there,
  // without allocating them (under AddressSanitizer a 4 GB allocation would abort the test):
  // the second record's stored length (field 0), then its raw length (field 1).
  for (const int field : {0, 1}) {
    write_one_record_per_row();
    std::vector<char> bytes;
    {
      std::ifstream in(p, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::size_t pos = std::strlen("perilune-row-journal 1\n");  // header: magic, u32 n, n bytes, u32 CRC
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + pos, 4);
    pos += 4 + n + 4;
    std::uint32_t stored = 0;  // the first record: u32 stored, u32 raw, u32 CRC, stored bytes
    std::memcpy(&stored, bytes.data() + pos, 4);
    const std::size_t second = pos + 12 + stored;
    ASSERT_LT(second + 12, bytes.size());
    const std::uint32_t huge = 0xF0000000u;
    std::memcpy(bytes.data() + second + 4 * static_cast<std::size_t>(field), &huge, 4);
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    got = io::read_journal(p);
    ASSERT_EQ(got.rows.size(), 1u) << "field " << field;
    expect_equal(got.rows[0], rows[0]);
    EXPECT_GT(got.ignored_bytes, 0u);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // their shadow memory needs the address space
    // The same read with 512 MB of address space: a reader that allocated the claimed length
    // would throw std::bad_alloc here.
    const pid_t child = fork();
    if (child == 0) {
      const rlimit cap{512ull << 20, 512ull << 20};
      setrlimit(RLIMIT_AS, &cap);
      try {
        _exit(io::read_journal(p).rows.size() == 1 ? 0 : 1);
      } catch (...) {
        _exit(2);
      }
    }
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "field " << field << ": status " << status;
#endif
  }

  std::ofstream(dir / "not.journal") << "something else entirely";
  try {
    io::read_journal(dir / "not.journal");
    FAIL() << "a foreign file was read as a journal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not.journal: not a Perilune row journal"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// --resume writes a new journal with every reused row before it touches the file: the old
// journal is replaced by rename only once the new one is complete, and no temporary is left.
TEST(RowJournal, ReplacesAnExistingJournalOnlyWhenComplete) {
  const fs::path dir = perilune::testing::temp_dir("journal-replace");
  const fs::path p = dir / "x.h5.journal";
  std::vector<io::SampleRow> first = {row(1, io::SampleStatus::kImpact, 10)};
  { io::RowJournal j(p, kSha, first); }
  std::vector<io::SampleRow> second = {row(1, io::SampleStatus::kImpact, 10), row(2, io::SampleStatus::kImpact, 10)};
  {
    io::RowJournal j(p, kSha, second);
    EXPECT_EQ(io::read_journal(p).rows.size(), 2u);
    j.remove();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  fs::remove_all(dir);
}

TEST(WriteError, NamesTheFileAndTheOperatingSystemsReason) {
  EXPECT_EQ(io::describe_os_error(ENOSPC), "No space left on device (ENOSPC)");
  EXPECT_EQ(io::describe_os_error(EDQUOT), "Disk quota exceeded (EDQUOT)");
  EXPECT_EQ(io::describe_os_error(EFBIG), "File too large (EFBIG)");
  const io::WriteError e("/data/run.h5", EIO, "flush");
  EXPECT_EQ(std::string(e.what()), "cannot write /data/run.h5: Input/output error (EIO) (flush)");
  // The journal's own writes: a directory that does not exist.
  const fs::path nowhere = fs::temp_directory_path() / "perilune-no-such-dir" / "r.h5.journal";
  try {
    io::RowJournal j(nowhere, kSha, std::span<const io::SampleRow>{});
    FAIL() << "a journal was created in a missing directory";
  } catch (const io::WriteError& w) {
    EXPECT_EQ(w.os_error(), ENOENT);
    EXPECT_NE(std::string(w.what()).find("perilune-no-such-dir"), std::string::npos) << w.what();
  }
}

// HDF5's own failed writes arrive as WriteError with errno from HDF5's error stack: a file-size
// limit of 64 kB against a layout whose trajectories need more. In a child process: the limit
// stays there, and so does the file a failed write leaves open in HDF5 (perilune skips HDF5's
// exit handler for it; the child leaves by _exit).
TEST(WriteError, Hdf5WritesPastAFileSizeLimitReportEfbig) {
  const fs::path dir = perilune::testing::temp_dir("write-efbig");
  const fs::path report = dir / "what.txt";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    io::ResultsLayout L;
    L.n_samples = 64;
    L.string_attrs = {{"format", "perilune-campaign"}};
    io::ResultColumn column;
    column.name = "x";
    column.units = "1";
    L.schema.columns.push_back(column);
    L.schema.trajectory.push_back(io::TrajectoryVariable{"noise", "1", "incompressible"});
    L.trajectory_vars = {"noise"};
    for (int k = 0; k < 2000; ++k) L.time_days.push_back(k);
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{};
    getrlimit(RLIMIT_FSIZE, &lim);
    lim.rlim_cur = 64 * 1024;
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(10);
    int code = 1;  // no failure seen
    try {
      io::ResultsWriter w(dir / "big.h5", L, true);
      std::uint32_t state = 12345;
      for (std::size_t k = 0; k < L.n_samples; ++k) {
        io::SampleRow r;
        r.index = k;
        r.status = io::SampleStatus::kMaxDuration;
        r.values = {1.0};
        r.trajectory.assign(1, std::vector<float>(L.time_days.size()));
        for (float& x : r.trajectory[0]) x = static_cast<float>((state = state * 1664525u + 1013904223u) >> 8);
        w.write(r);
        w.checkpoint();
      }
      w.close();
    } catch (const io::WriteError& e) {
      std::ofstream(report) << e.what();
      code = e.os_error() == EFBIG ? 0 : 2;
    } catch (const std::exception& e) {
      std::ofstream(report) << "not a WriteError: " << e.what();
      code = 3;
    }
    _exit(code);
  }
  int st = 0;
  waitpid(child, &st, 0);
  std::ifstream in(report);
  const std::string what((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(st)) << "the child died: " << what;
  EXPECT_EQ(WEXITSTATUS(st), 0) << "1: no failure, 2: another errno, 3: not a WriteError: " << what;
  EXPECT_NE(what.find((dir / "big.h5").string()), std::string::npos) << what;
  EXPECT_NE(what.find("File too large (EFBIG)"), std::string::npos) << what;
  fs::remove_all(dir);
}
