#include "campaigns/campaign_runner.hpp"

#include "campaigns/precision_stop.hpp"
#include "io/crash_probe.hpp"
#include "io/damaged_file.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <iostream>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <map>
#include <numeric>
#include <optional>
#include <ostream>
#include <queue>
#include <sstream>
#include <thread>

#include "campaigns/grid_refinement.hpp"
#include "campaigns/row_source.hpp"
#include "campaigns/statistics.hpp"
#include "io/row_journal.hpp"
#include "campaigns/row_queue.hpp"
#include "engine/parallel_region.hpp"

namespace perilune::campaigns {

namespace fs = std::filesystem;

int available_cpus() {
  int n = 0;
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  // cgroup v2 quota: "max 100000" or "200000 100000"
  std::ifstream q("/sys/fs/cgroup/cpu.max");
  std::string quota, period;
  if (q >> quota >> period && quota != "max") {
    const double cpus = std::stod(quota) / std::stod(period);
    n = std::min(n, std::max(1, static_cast<int>(std::ceil(cpus))));
  }
  return std::max(1, n);
}

double expected_cost(const Campaign& c, const Scenario& s) { return c.kind->relative_cost(c, s); }

Campaign campaign_of_file(const io::RootAttributes& attrs, const fs::path& file, const KindRegistry& kinds) {
  const std::string toml = attrs.get("campaign_toml");
  if (toml.empty()) throw std::runtime_error(file.string() + ": no campaign_toml attribute (not a Perilune results file?)");
  try {
    Campaign c = parse_campaign(toml, file.string() + " (campaign_toml)", kinds);
    if (!attrs.get("campaign_name").empty()) c.name = attrs.get("campaign_name");
    return c;
  } catch (const CampaignError& e) {
    throw io::DamagedFile(file, std::string("its stored campaign (root attribute campaign_toml) does not parse: ") + e.what());
  }
}

io::ResultsLayout make_layout(const Campaign& c, const KindModels* models) {
  io::ResultsLayout L;
  const std::size_t n = c.sample_count();
  L.n_samples = n;
  L.string_attrs = {{"format", "perilune-campaign"},
                    {"software_version", PERILUNE_VERSION},
                    {"campaign_name", c.name},
                    {"campaign_toml", c.text},
                    {"campaign_sha256", c.sha256},
                    {"kind", c.kind->name()}};
  {
    const std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    L.string_attrs["created_utc"] = buf;
  }
  L.number_attrs = {{"format_version", static_cast<double>(io::kResultsFormatVersion)},
                    {"seed", static_cast<double>(c.seed)},
                    {"n_samples", static_cast<double>(n)},
                    {"samples_per_point", static_cast<double>(c.dispersion.samples_per_point)}};
  if (models) {
    for (const auto& [k, v] : models->string_attrs) L.string_attrs[k] = v;
    for (const auto& [k, v] : models->number_attrs) L.number_attrs[k] = v;
  }
  // /inputs and /inputs/grid_index are generated block by block while the file is created
  // (ResultsLayout::input_rows): no per-sample table is held in memory.
  const std::vector<NumericKey>& keys = c.keys();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    io::InputColumn col;
    col.name = keys[k].name;
    std::replace(col.name.begin(), col.name.end(), '.', '_');
    col.unit = keys[k].unit;
    for (const DispersionSpec& d : c.dispersion.keys)
      if (d.key == keys[k].name) col.dispersion = d.text;
    L.inputs.push_back(std::move(col));
  }
  L.status_skipped = c.refine.enabled() || c.stop.enabled();
  if (c.refine.enabled()) {
    // Which level each sample belongs to (0: the base grid), and the rule that chose them.
    L.inputs.push_back(io::InputColumn{"refine_level", "1", {}, ""});
    std::string axes;
    for (std::size_t a : c.refine.axes) axes += (axes.empty() ? "" : ",") + c.grid[a].key;
    L.string_attrs["refine_value"] = c.refine.value;
    L.string_attrs["refine_axes"] = axes;
    L.number_attrs["refine_levels"] = c.refine.levels;
    L.number_attrs["refine_threshold"] = c.refine.threshold;
    L.number_attrs["base_samples"] = static_cast<double>(c.base_sample_count());
  }
  for (const GridAxis& ax : c.grid) L.grid_axes.push_back(ax.key);
  // The campaign outlives the layout (both live through one run or merge).
  L.input_rows = [&c](std::size_t begin, std::size_t end, std::vector<std::vector<double>>& inputs,
                      std::vector<std::int32_t>& grid_index) {
    const std::size_t nk = c.keys().size(), na = c.grid.size(), width = std::max<std::size_t>(na, 1);
    inputs.assign(nk + (c.refine.enabled() ? 1 : 0), std::vector<double>(end - begin));
    grid_index.assign((end - begin) * width, 0);
    for (std::size_t s = begin; s < end; ++s) {
      const Scenario sc = c.sample(s);
      for (std::size_t k = 0; k < nk; ++k) inputs[k][s - begin] = sc[k];
      if (c.refine.enabled())
        inputs[nk][s - begin] = s < c.base_sample_count() ? 0.0 : c.refine_slots[s - c.base_sample_count()].level;
      const std::vector<int> gi = c.grid_index(s);
      for (std::size_t a = 0; a < na; ++a) grid_index[(s - begin) * width + a] = gi[a];
    }
  };
  L.schema = c.kind->schema(c);
  const std::size_t n_out = c.trajectory_length();
  if (n_out > 0) {
    L.trajectory_vars = c.trajectory;
    for (std::size_t k = 0; k < n_out; ++k) L.time_days.push_back(static_cast<double>(k) * c.trajectory_step_min / 1440.0);
  }
  plan_statistics(c, L);
  return L;
}

std::vector<std::size_t> shard_samples(const Campaign& c, int k, int n) {
  const std::size_t total = c.base_sample_count();  // refinement candidates: after the merge
  std::vector<std::size_t> order(total);
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> cost(total);
  for (std::size_t s = 0; s < total; ++s) cost[s] = expected_cost(c, c.sample(s));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  // Longest processing time first: each sample to the least-loaded shard (ties: lowest id).
  using Load = std::pair<double, int>;
  std::priority_queue<Load, std::vector<Load>, std::greater<>> loads;
  for (int s = 0; s < n; ++s) loads.push({0.0, s});
  std::vector<std::size_t> mine;
  for (std::size_t idx : order) {
    Load l = loads.top();
    loads.pop();
    if (l.second == k) mine.push_back(idx);
    l.first += cost[idx];
    loads.push(l);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

namespace {


// An exclusive advisory lock on FILE.lock for the lifetime of the run.
class FileLock {
 public:
  explicit FileLock(const fs::path& out) : path_(out.string() + ".lock") {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw RunRefused("cannot create lock file " + path_ + " (is the directory writable?)");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw RunRefused("another perilune process is writing " + out.string() + " (lock " + path_ + " is held)");
    }
  }
  ~FileLock() {
    if (fd_ >= 0) {
      ::unlink(path_.c_str());
      ::flock(fd_, LOCK_UN);
      ::close(fd_);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// Where --resume takes the final rows of a previous run of the same campaign from: the row
// journal, a resume source left by an interrupted resume, and the file. Checked (headers and
// campaign hashes) before anything is replaced. A file the journal covers may be unreadable
// (torn by a failed write): it is rebuilt from the journal, with a note.
struct ResumeSources {
  bool journal = false;
  std::vector<fs::path> files;  // readable results files of this campaign, in reading order
};

ResumeSources resume_sources(const Campaign& c, const io::ResultSchema& schema, const fs::path& out, const fs::path& source,
                             std::ostream& log) {
  ResumeSources rs;
  const fs::path journal = io::journal_path(out);
  if (fs::exists(journal)) {
    std::string sha;
    try {
      sha = io::JournalReader(journal).campaign_sha256();
    } catch (const std::exception& e) {
      throw RunRefused(std::string("cannot resume: ") + e.what() + "; move it away to resume from " + out.string() + " alone");
    }
    if (sha != c.sha256)
      throw RunRefused("cannot resume: " + journal.string() + " belongs to a campaign with sha256 " + sha.substr(0, 12) + ", but " +
                       c.path.string() + " has sha256 " + c.sha256.substr(0, 12) + "; use --overwrite to start again");
    rs.journal = true;
  }
  for (const fs::path& p : {source, out}) {
    if (!fs::exists(p)) continue;
    std::string sha, name;
    try {
      io::refuse_if_strings_crash(p);
      const io::ResultsReader reader(p, schema);  // its metadata and attributes; rows are checked block by block
      sha = reader.attrs().get("campaign_sha256");
      name = reader.attrs().get("campaign_name");
    } catch (const std::exception& e) {
      if (p == out && fs::exists(source)) continue;  // a half-created file from an interrupted resume
      if (rs.journal) {
        log << "note: " << p.string() << " is unreadable (" << e.what() << "); rebuilding it from its journal "
            << journal.string() << "\n";
        continue;
      }
      throw RunRefused("cannot resume from " + p.string() + ": " + e.what());
    }
    if (sha != c.sha256) {
      throw RunRefused("cannot resume: " + p.string() + " holds campaign '" + name + "' with sha256 " + sha.substr(0, 12) +
                       ", but " + c.path.string() + " has sha256 " + c.sha256.substr(0, 12) + "; use --overwrite to start again");
    }
    rs.files.push_back(p);
  }
  if (!rs.journal && rs.files.empty()) throw RunRefused("cannot resume: " + out.string() + " does not exist");
  return rs;
}

// Hands each final row of `reader` not yet `seen` to `take` (marking it), reading blocks of
// rows, and skipping the blocks with none. A block that cannot be read (a failed checksum, a
// damaged dataset header) goes to `unreadable` with the reason and is skipped, its rows left
// unseen (flown again); without it the error is thrown.
using UnreadableBlock = std::function<void(const std::string& why)>;
void for_each_new_final_row(const io::ResultsReader& reader, std::vector<char>& seen, bool trajectories,
                            const std::function<void(const io::SampleRow&)>& take, const UnreadableBlock& unreadable = {}) {
  const std::size_t m = std::min(seen.size(), reader.n_samples());
  for (std::size_t b = 0; b < m; b += kRowBlock) {
    const std::size_t e = std::min(m, b + kRowBlock);
    std::vector<std::int8_t> st;
    std::vector<io::SampleRow> rows;
    try {
      st = reader.statuses(b, e);
      bool any = false;
      for (std::size_t k = b; k < e; ++k) any |= st[k - b] != 0 && !seen[k];
      if (!any) continue;
      rows = reader.rows(b, e, trajectories);
    } catch (const io::UnreadableRows& u) {
      if (!unreadable) throw;
      unreadable(u.what());
      continue;
    } catch (const std::runtime_error& err) {  // reads only: take() runs below, outside
      if (!unreadable) throw;
      unreadable("rows " + std::to_string(b) + "-" + std::to_string(e - 1) + " cannot be read (" + err.what() + ")");
      continue;
    }
    for (const io::SampleRow& r : rows) {
      if (r.status == io::SampleStatus::kPending || seen[r.index]) continue;
      seen[r.index] = 1;
      take(r);
    }
  }
}

// Hands every final row of the sources to `take` once (the journal first, then the files in
// order; the first copy of a row wins), reading a journal record or a block of rows at a time.
// Returns how many. A block of a file that fails its checksums is not reused: its rows not in
// the journal are flown again (each such block noted on `log` when given).
std::size_t for_each_reused(const ResumeSources& rs, const fs::path& out, const io::ResultSchema& schema, std::size_t n,
                            const std::function<void(const io::SampleRow&)>& take, std::ostream* log = nullptr) {
  std::vector<char> seen(n, 0);
  std::size_t count = 0;
  auto offer = [&](const io::SampleRow& r) {
    if (r.status == io::SampleStatus::kPending || r.index >= n || seen[r.index]) return;
    seen[r.index] = 1;
    ++count;
    take(r);
  };
  if (rs.journal) {
    io::JournalReader j(io::journal_path(out));
    std::vector<io::SampleRow> rows;
    while (j.next(rows))
      for (const io::SampleRow& r : rows) offer(r);
  }
  for (const fs::path& p : rs.files)
    for_each_new_final_row(
        io::ResultsReader(p, schema), seen, true,
        [&](const io::SampleRow& r) {
          ++count;
          take(r);
        },
        [&](const std::string& why) {
          if (log) *log << "note: " << p.string() << ": " << why << "; those not in the journal are flown again\n";
        });
  return count;
}

}  // namespace

io::SampleRow fly_or_fail(const Campaign& c, const KindModels& m, std::size_t k, const std::atomic<bool>* cancel,
                          const io::ResultSchema& schema) {
  io::SampleRow r;
  r.index = k;
  if (cancel && cancel->load()) {
    r.status = io::SampleStatus::kPending;
    return r;
  }
  try {
    const Scenario s = c.sample(k);
    // A drawn state that is not physical (under the surface, e < 0, ...) is a failed sample
    // with its reason, never a flight whose outcome would enter the statistics.
    if (std::string why = invalid_sample(c, s); !why.empty()) {
      r.status = io::SampleStatus::kFailed;
      r.stop_event = "invalid_input";
      r.message = std::move(why);
      r.values = schema.blank_values();
      return r;
    }
    r = c.kind->fly(c, m, s, k, cancel, true);
  } catch (const std::exception& e) {
    // A sample that cannot be flown is recorded as failed; the campaign goes on.
    r = io::SampleRow{};
    r.index = k;
    r.status = io::SampleStatus::kFailed;
    r.stop_event = "error";
    r.message = e.what();
    r.values = schema.blank_values();
  }
  return r;
}

void ThreadExecutor::run(const Campaign& c, const KindModels& m, const std::vector<std::size_t>& todo, int threads,
                         const std::atomic<bool>* cancel, const std::function<void(io::SampleRow&&)>& deliver) {
  const io::ResultSchema schema = c.kind->schema(c);
  tbb::task_arena arena(threads);
  const engine::ParallelRegion region;
  arena.execute([&] {
    // The index form (grain 1, as a blocked_range of grain 1 would be): the range object TBB
    // splits between workers stays in its own frames, where ThreadSanitizer is told to look away.
    tbb::parallel_for(std::size_t{0}, todo.size(), region.body([&](std::size_t k) {
      deliver(fly_or_fail(c, m, todo[k], cancel, schema));
    }));
  });
  region.joined();
}

namespace {

constexpr std::size_t kCheckpointRows = 16384;

// Writes the reused rows, flies the rest (refinement levels after the base grid), writes the
// statistics. Every final row goes to the journal and the file; a checkpoint syncs the journal
// first. A WriteError stops the samples in flight (`stop`) before it leaves. One method per
// phase; the members are what the phases share (which samples are final, the progress state).
class SampleRun {
 public:
  SampleRun(const Campaign& c, const KindModels& m, const RunOptions& o, std::ostream& log, std::atomic<bool>& stop,
            std::chrono::steady_clock::time_point t0, const io::ResultSchema& schema, io::RowJournal& journal,
            io::ResultsWriter& writer, RunSummary& sum)
      : c_(c), m_(m), o_(o), log_(log), stop_(stop), t0_(t0), schema_(schema), journal_(journal), writer_(writer), sum_(sum),
        done_(sum.n_samples, 0) {
    const ProgressMode mode = o.progress;
    mode_ = mode == ProgressMode::kAuto ? (isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLog) : mode;
  }

  // The previous run's rows, block by block into the new journal and the new file; then the
  // new journal replaces the old one, and the resume source can go.
  void reuse(const std::function<void(const std::function<void(const io::SampleRow&)>&)>& rows) {
    if (rows) {
      std::size_t since = 0;
      rows([&](const io::SampleRow& r) {
        store(r);
        if (++since == kCheckpointRows) {
          checkpoint();
          since = 0;
        }
      });
      sum_.n_reused = n_final_;
      journal_.commit();
    }
    writer_.checkpoint();
    if (o_.resume) fs::remove(o_.out.string() + ".resume-source");
    last_log_ = last_checkpoint_ = std::chrono::steady_clock::now();  // the progress clocks start with the flying
  }

  // The base samples not final yet (this shard's), most expensive first.
  std::vector<std::size_t> base_todo() const {
    std::vector<std::size_t> todo =
        o_.shard_count > 1 ? shard_samples(c_, o_.shard_index, o_.shard_count) : std::vector<std::size_t>();
    if (o_.shard_count <= 1) {
      todo.resize(c_.base_sample_count());  // refinement candidates fly level by level (refine)
      std::iota(todo.begin(), todo.end(), 0);
    }
    todo.erase(std::remove_if(todo.begin(), todo.end(), [&](std::size_t k) { return done_[k] != 0; }), todo.end());
    return longest_first(std::move(todo));
  }

  std::vector<std::size_t> longest_first(std::vector<std::size_t> todo) const {
    std::vector<double> cost(sum_.n_samples, 0.0);
    for (std::size_t k : todo) cost[k] = expected_cost(c_, c_.sample(k));
    std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    return todo;
  }

  // Flies `list` through the executor while this thread writes the rows as they come. A write
  // failure stops the samples in flight, drains what they still deliver and leaves once every
  // thread has joined; so does a failure of the executor itself (the queue is aborted).
  void fly_all(const std::vector<std::size_t>& list) {
    ThreadExecutor threaded;
    SampleExecutor& executor = o_.executor ? *o_.executor : threaded;
    RowQueue<io::SampleRow> queue(4 * static_cast<std::size_t>(sum_.threads) + 4);
    std::exception_ptr worker_error, write_error;
    std::thread workers([&] {
      try {
        executor.run(c_, m_, list, sum_.threads, &stop_, [&](io::SampleRow&& r) { queue.push(std::move(r)); });
      } catch (...) {
        worker_error = std::current_exception();
        stop_.store(true);
        queue.abort();
      }
    });
    for (std::size_t received = 0; received < list.size(); ++received) {
      io::SampleRow r;
      if (!queue.pop(r)) break;  // aborted: the fliers failed
      if (write_error) continue;  // draining: the workers see `stop`
      const auto now = std::chrono::steady_clock::now();
      try {
        receive(r, now);
      } catch (const io::WriteError&) {
        write_error = std::current_exception();
        stop_.store(true);
        if (mode_ == ProgressMode::kBar) log_ << "\n";
        continue;
      }
      sum_.writer_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
      report_progress(now, list.size() - received - 1);
    }
    workers.join();
    if (write_error) std::rethrow_exception(write_error);
    if (worker_error) std::rethrow_exception(worker_error);
  }

  // Grid refinement: level L's candidates once level L - 1 is final (not in a shard, which
  // lacks the other shards' rows; a --resume of the merged file flies them).
  void refine(const StoredRowSource& stored) {
    for (int level = 1; level <= c_.refine.levels && o_.shard_count <= 1; ++level) {
      if (stop_.load()) break;
      // The rows so far, read back (a refined grid is a map of thousands of samples, not 10^7).
      checkpoint();
      const std::vector<io::SampleRow> so_far = stored.rows(0, sum_.n_samples);
      std::vector<const io::SampleRow*> by_index(sum_.n_samples, nullptr);
      for (const io::SampleRow& r : so_far)
        if (done_[r.index]) by_index[r.index] = &r;
      const LevelPlan plan = plan_refinement_level(c_, level, by_index, schema_);
      std::vector<std::size_t> fly_now;
      for (std::size_t k : plan.fly)
        if (!done_[k]) fly_now.push_back(k);
      for (std::size_t k : plan.skip) {
        if (done_[k]) continue;
        io::SampleRow r;
        r.index = k;
        r.status = io::SampleStatus::kSkipped;
        r.stop_event = "skipped";
        r.values = schema_.blank_values();
        store(r);
        ++sum_.n_skipped;
      }
      checkpoint();
      if (mode_ != ProgressMode::kNone)
        log_ << "refinement level " << level << ": " << plan.fly.size() << " candidate(s) to fly, " << plan.skip.size()
             << " skipped (neighbours agree)\n" << std::flush;
      fly_all(fly_now);
    }
  }

  // [dispersion] stop: each grid point (this shard's: g % shards == index) flies block after
  // block in sample order until the rule is met or samples_per_point are flown; the rest of
  // its samples are stored as skipped. Decisions read only stored rows, so a resume (whose
  // reused rows are already in the file) makes the same ones.
  void fly_until_precise(const StoredRowSource& stored) {
    const PrecisionStop& rule = c_.stop;
    const StatisticsSpec spec = statistics_of(c_);
    const std::size_t G = c_.grid_point_count(), N = c_.dispersion.samples_per_point, B = rule.block;
    std::vector<char> active(G, 0);
    for (std::size_t g = 0; g < G; ++g) active[g] = o_.shard_count <= 1 || static_cast<int>(g % static_cast<std::size_t>(o_.shard_count)) == o_.shard_index;
    std::vector<std::vector<double>> values(G);
    for (std::size_t first = 0; first < N; first += B) {
      const std::size_t last = std::min(N, first + B);
      std::vector<std::size_t> todo;
      for (std::size_t g = 0; g < G; ++g)
        for (std::size_t j = first; j < last && active[g]; ++j)
          if (!done_[g * N + j]) todo.push_back(g * N + j);
      fly_all(longest_first(std::move(todo)));
      if (stop_.load()) return;
      checkpoint();
      bool any = false;
      for (std::size_t g = 0; g < G; ++g) {
        if (!active[g]) continue;
        for (const io::SampleRow& r : stored.rows(g * N + first, g * N + last))
          if (const double v = precision_value(rule, spec, schema_, r); !std::isnan(v)) values[g].push_back(v);
        if (!check_precision(rule, values[g]).met && last < N) {
          any = true;
          continue;
        }
        active[g] = 0;
        for (std::size_t k = g * N + last; k < (g + 1) * N; ++k) {
          if (done_[k]) continue;
          io::SampleRow r;
          r.index = k;
          r.status = io::SampleStatus::kSkipped;
          r.stop_event = "precision_reached";
          r.message = "not needed: the grid point met " + rule.describe() + " after " + std::to_string(last) + " samples";
          r.values = schema_.blank_values();
          store(r);
          ++sum_.n_skipped;
        }
      }
      if (!any) break;
    }
  }

  void finish(const StoredRowSource& stored) {
    sum_.n_run = finished_;
    sum_.interrupted = stop_.load();
    sum_.n_pending = sum_.n_samples - n_final_;
    checkpoint();
    writer_.write_statistics(compute_statistics(c_, schema_, stored));
  }

 private:
  // Only which samples are final is kept: statistics and refinement read the rows back from
  // the file in blocks (campaigns/row_source.hpp), so memory does not grow with the rows.
  void store(const io::SampleRow& r) {
    journal_.append(r);
    writer_.write(r);
    if (!done_[r.index]) ++n_final_;
    done_[r.index] = 1;
    if (r.status == io::SampleStatus::kFailed) ++sum_.n_failed;
  }
  void checkpoint() {
    journal_.sync();
    writer_.checkpoint();
  }

  // One row from the executor: stored when final; a checkpoint every 2 s, or sooner once the
  // rows waiting fill a block (each syncs the journal to the device and flushes the file
  // twice, which costs about a millisecond).
  void receive(const io::SampleRow& r, std::chrono::steady_clock::time_point now) {
    if (r.status != io::SampleStatus::kPending) {
      store(r);
      ++finished_;
      ++since_checkpoint_;
    }
    if (since_checkpoint_ >= kCheckpointRows ||
        std::chrono::duration<double>(now - last_checkpoint_).count() >= o_.checkpoint_seconds) {
      checkpoint();
      last_checkpoint_ = now;
      since_checkpoint_ = 0;
    }
  }

  void report_progress(std::chrono::steady_clock::time_point now, std::size_t still_to_receive) {
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const double per_min = elapsed > 0 ? 60.0 * static_cast<double>(finished_) / elapsed : 0.0;
    const double eta = per_min > 0 ? 60.0 * static_cast<double>(still_to_receive) / per_min : 0.0;
    const bool last = still_to_receive == 0;
    if (o_.on_progress) o_.on_progress(finished_ + sum_.n_reused + sum_.n_skipped, sum_.n_failed, sum_.n_samples);
    std::ostringstream line;
    line << finished_ + sum_.n_reused + sum_.n_skipped << "/" << sum_.n_samples << " done, " << sum_.n_failed << " failed, "
         << std::fixed << std::setprecision(1) << per_min << " samples/min, elapsed " << format_duration(elapsed) << ", ETA "
         << format_duration(eta);
    if (mode_ == ProgressMode::kBar) {
      log_ << "\r" << line.str() << "   " << std::flush;
      if (last) log_ << "\n";
    } else if (mode_ == ProgressMode::kLog && (now - last_log_ > std::chrono::seconds(30) || last)) {
      log_ << line.str() << "\n" << std::flush;
      last_log_ = now;
    }
  }

  const Campaign& c_;
  const KindModels& m_;
  const RunOptions& o_;
  std::ostream& log_;
  std::atomic<bool>& stop_;
  const std::chrono::steady_clock::time_point t0_;
  const io::ResultSchema& schema_;
  io::RowJournal& journal_;
  io::ResultsWriter& writer_;
  RunSummary& sum_;
  std::vector<char> done_;
  std::size_t n_final_ = 0, finished_ = 0, since_checkpoint_ = 0;
  ProgressMode mode_;
  std::chrono::steady_clock::time_point last_log_, last_checkpoint_;
};

void run_samples(const Campaign& c, const KindModels& m, const RunOptions& o, std::ostream& log, std::atomic<bool>& stop,
                 std::chrono::steady_clock::time_point t0, const io::ResultSchema& schema,
                 const std::function<void(const std::function<void(const io::SampleRow&)>&)>& reuse,
                 io::RowJournal& journal, io::ResultsWriter& writer, RunSummary& sum) {
  SampleRun run(c, m, o, log, stop, t0, schema, journal, writer, sum);
  run.reuse(reuse);
  const StoredRowSource stored(writer, schema);
  if (c.stop.enabled()) run.fly_until_precise(stored);
  else run.fly_all(run.base_todo());
  run.refine(stored);
  run.finish(stored);
}

}  // namespace

RunSummary run_campaign(const Campaign& c, const KindModels& m, const RunOptions& o, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.n_samples = c.sample_count();
  sum.threads = o.threads > 0 ? o.threads : available_cpus();

  FileLock lock(o.out);
  const fs::path source = o.out.string() + ".resume-source";
  io::ResultsLayout layout = make_layout(c, &m);
  layout.fixed = o.extra;
  const io::ResultSchema& schema = layout.schema;
  ResumeSources sources;
  std::size_t n_reused = 0;  // safe in the sources until the new journal holds them
  if (o.resume) {
    sources = resume_sources(c, schema, o.out, source, log);
    n_reused = for_each_reused(sources, o.out, schema, sum.n_samples, [](const io::SampleRow&) {}, &log);
    log << "resume: " << n_reused << " of " << sum.n_samples << " samples already final in " << o.out.string()
        << " and its journal; they are not flown again\n";
  } else {
    check_output_path(o.out, o.overwrite, false);
  }
  std::atomic<bool> local_stop{false};
  std::atomic<bool>& stop = o.cancel ? *o.cancel : local_stop;

  std::optional<io::RowJournal> journal;
  std::optional<io::ResultsWriter> writer;
  try {
    // The journal first. A resume copies the reused rows into a new one (a temporary until
    // every row is in it) while it copies them into the new file: the old journal, file and
    // resume source stay until then, so nothing computed exists in one place only.
    if (o.resume) {
      journal.emplace(io::journal_path(o.out), c.sha256, io::RowJournal::Deferred{});
      const auto at = std::find(sources.files.begin(), sources.files.end(), o.out);
      if (at != sources.files.end() && !fs::exists(source)) {
        fs::rename(o.out, source);
        *at = source;
      }
    } else {
      journal.emplace(io::journal_path(o.out), c.sha256, std::span<const io::SampleRow>{});
    }
    writer.emplace(o.out, layout, o.resume || o.overwrite);
    std::function<void(const std::function<void(const io::SampleRow&)>&)> reuse;
    if (o.resume)
      reuse = [&](const std::function<void(const io::SampleRow&)>& take) {
        for_each_reused(sources, o.out, schema, sum.n_samples, take);
      };
    run_samples(c, m, o, log, stop, t0, schema, reuse, *journal, *writer, sum);  // ends on a checkpoint
    writer->close();
    c.kind->finish(c, o.out, log);
    journal->remove();  // the file is complete
  } catch (const io::WriteError& e) {
    stop.store(true);
    if (writer) writer->abandon();
    writer.reset();
    const std::size_t safe = journal && journal->committed() ? std::max(journal->synced_rows(), n_reused) : n_reused;
    throw RunWriteFailure(e, RunWriteFailure::Stage::kRun, o.out, safe, sum.n_samples);
  }
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

void check_output_path(const fs::path& out, bool overwrite, bool resume) {
  if (fs::exists(out) && !overwrite && !resume)
    throw RunRefused(out.string() + " exists; pass --resume to continue it or --overwrite to replace it");
}

std::size_t merge_results(const fs::path& out, const std::vector<fs::path>& shards, bool overwrite, const KindRegistry& kinds) {
  if (shards.empty()) throw RunRefused("merge needs at least one shard file");
  if (fs::exists(out) && !overwrite) throw RunRefused(out.string() + " exists; pass --overwrite to replace it");
  for (const fs::path& p : shards) io::refuse_if_strings_crash(p);
  auto damaged = [](const fs::path& p, const std::exception& e) {
    return io::DamagedFile(p, std::string("a shard that cannot be read (") + e.what() + ")");
  };
  const Campaign c = [&] {
    try {
      return campaign_of_file(io::read_root_attributes(shards.front()), shards.front(), kinds);
    } catch (const io::DamagedFile&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw damaged(shards.front(), e);
    }
  }();
  io::ResultsLayout layout = make_layout(c, nullptr);
  const io::ResultSchema& schema = layout.schema;
  std::vector<std::unique_ptr<io::ResultsReader>> readers;
  for (const fs::path& p : shards) {
    try {
      readers.push_back(std::make_unique<io::ResultsReader>(p, schema));
    } catch (const io::DamagedFile&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw damaged(p, e);
    }
    const std::string sha = readers.back()->attrs().get("campaign_sha256");
    if (sha != c.sha256)
      throw RunRefused(p.string() + " belongs to another campaign (sha256 " + sha.substr(0, 12) + " vs " + c.sha256.substr(0, 12) + ")");
  }
  // What the run wrote is authoritative: the first shard's root attributes (surrogate
  // description, gravity checksum, format), its /inputs (tuned weights applied) and /tuning.
  const io::ResultsReader& r0 = *readers.front();
  layout.string_attrs = r0.attrs().strings;
  layout.number_attrs = r0.attrs().numbers;
  layout.number_attrs["format_version"] = io::kResultsFormatVersion;
  layout.string_attrs["kind"] = c.kind->name();
  const auto read_first = [&](auto&& read) {
    try {
      return read();
    } catch (const std::runtime_error& e) {
      throw damaged(shards.front(), e);
    }
  };
  layout.fixed = read_first([&] { return r0.fixed(); });
  {
    const std::vector<std::string> have = read_first([&] { return r0.input_names(); });
    const auto generated = layout.input_rows;
    std::vector<std::string> names;
    for (const io::InputColumn& col : layout.inputs) names.push_back(col.name);
    layout.input_rows = [&r0, &damaged, first = shards.front(), have, generated, names, n = r0.n_samples()](
                            std::size_t b, std::size_t e, std::vector<std::vector<double>>& inputs, std::vector<std::int32_t>& grid_index) {
      generated(b, e, inputs, grid_index);
      try {
        for (std::size_t k = 0; k < names.size(); ++k)
          if (e <= n && std::find(have.begin(), have.end(), names[k]) != have.end()) inputs[k] = r0.input(names[k], b, e);
      } catch (const std::runtime_error& err) {
        throw damaged(first, err);  // the writer passes a DamagedFile through (not a write failure)
      }
    };
  }
  FileLock lock(out);
  std::optional<io::ResultsWriter> writer;
  std::size_t n_final = 0;
  try {
    writer.emplace(out, layout, overwrite);
    // Shard by shard, block by block (the first final copy of a row wins), so a merge's memory
    // does not grow with the rows either. Progress on the set-up channel: large merges take minutes.
    std::unique_ptr<ProgressLine> line = setup_progress("merge", static_cast<double>(shards.size()), "files");
    std::vector<char> seen(layout.n_samples, 0);
    std::size_t since = 0;
    for (std::size_t s = 0; s < readers.size(); ++s) {
      try {
        for_each_new_final_row(*readers[s], seen, true, [&](const io::SampleRow& r) {
          ++n_final;
          writer->write(r);
          if (++since == kCheckpointRows) {
            writer->checkpoint();
            since = 0;
          }
        });
      } catch (const io::WriteError&) {
        throw;
      } catch (const io::DamagedFile&) {
        throw;
      } catch (const std::runtime_error& e) {  // a read of the shard (its rows' writes throw WriteError)
        throw damaged(shards[s], e);
      }
      if (line) line->update(static_cast<double>(s + 1), std::to_string(n_final) + " final rows");
    }
    if (line) line->finish(std::to_string(n_final) + " final rows");
    writer->checkpoint();
    writer->write_statistics(compute_statistics(c, schema, StoredRowSource(*writer, schema)));
    writer->close();
    c.kind->finish(c, out, std::cerr);
  } catch (const io::DamagedFile&) {
    // A damaged shard: nothing half-merged is left behind.
    if (writer) writer->abandon();
    writer.reset();
    std::error_code ec;
    fs::remove(out, ec);
    throw;
  } catch (const io::WriteError& e) {
    // The shards are untouched: a half-written merge is removed, and the merge can run again.
    writer.reset();
    std::error_code ec;
    fs::remove(out, ec);
    throw RunWriteFailure(e, RunWriteFailure::Stage::kMerge, out, 0, c.sample_count());
  }
  return c.sample_count() - n_final;
}

}  // namespace perilune::campaigns
