#include "campaigns/campaign_runner.hpp"

#include <sched.h>
#include <unistd.h>

#include <tbb/concurrent_queue.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <ostream>
#include <sstream>
#include <thread>

#include "campaigns/sample_runner.hpp"
#include "models/constants.hpp"

namespace perilune::campaigns {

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

double expected_cost(const Scenario& s) {
  return s.max_days * (s.degree + 2.0) * (s.degree + 2.0) * std::pow(1e-10 / s.tolerance, 0.125);
}

io::ResultsLayout make_layout(const Campaign& c, const CampaignModels& m) {
  io::ResultsLayout L;
  const std::size_t n = c.sample_count();
  L.n_samples = n;
  L.string_attrs = {{"format", "perilune-campaign"},
                    {"software_version", PERILUNE_VERSION},
                    {"campaign_name", c.name},
                    {"campaign_toml", c.text},
                    {"campaign_sha256", c.sha256},
                    {"gravity_model", m.field().name},
                    {"gravity_sha256", m.field().sha256},
                    {"epoch_utc", c.epoch_utc},
                    {"ephemeris", c.ephemeris},
                    {"orientation", c.orientation},
                    {"control_law", c.law}};
  {
    const std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    L.string_attrs["created_utc"] = buf;
  }
  L.number_attrs = {{"format_version", 1.0},
                    {"seed", static_cast<double>(c.seed)},
                    {"n_samples", static_cast<double>(n)},
                    {"gravity_degree", c.base.degree},
                    {"gravity_order", c.base.order}};
  for (const NumericKey& k : numeric_keys()) {
    io::InputColumn col;
    col.name = k.name;
    std::replace(col.name.begin(), col.name.end(), '.', '_');
    col.unit = k.unit;
    col.values.resize(n);
    for (std::size_t s = 0; s < n; ++s) col.values[s] = c.sample(s).*(k.field);
    L.inputs.push_back(std::move(col));
  }
  for (const GridAxis& ax : c.grid) {
    L.grid_axes.push_back(ax.key);
    L.grid_values.push_back(ax.values);
  }
  L.grid_index.resize(n);
  for (std::size_t s = 0; s < n; ++s) L.grid_index[s] = c.grid_index(s);
  L.histogram_edges_km = c.histogram.edges();
  const std::size_t n_out = trajectory_length(c);
  if (n_out > 0) {
    L.trajectory_vars = c.trajectory;
    for (std::size_t k = 0; k < n_out; ++k) L.time_days.push_back(static_cast<double>(k) * c.trajectory_step_min / 1440.0);
  }
  return L;
}

namespace {

std::string format_duration(double s) {
  std::ostringstream o;
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60) o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else o << t << "s";
  return o.str();
}

}  // namespace

RunSummary run_campaign(const Campaign& c, const CampaignModels& m, const RunOptions& o, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.n_samples = c.sample_count();
  sum.threads = o.threads > 0 ? o.threads : available_cpus();

  io::ResultsWriter writer(o.out, make_layout(c, m), o.overwrite);

  std::vector<std::size_t> order(sum.n_samples);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return expected_cost(c.sample(a)) > expected_cost(c.sample(b));
  });

  tbb::concurrent_bounded_queue<SampleResult> queue;
  queue.set_capacity(4 * sum.threads + 4);
  std::thread workers([&] {
    tbb::task_arena arena(sum.threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 1), [&](const auto& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          SampleResult r;
          try {
            r = run_sample(c, m, order[k]);
          } catch (const std::exception& e) {
            r = SampleResult{};
            r.index = order[k];
            r.status = SampleStatus::kFailed;
            r.message = e.what();
          }
          queue.push(std::move(r));
        }
      });
    });
  });

  const bool tty = isatty(STDERR_FILENO);
  const ProgressMode mode = o.progress == ProgressMode::kAuto ? (tty ? ProgressMode::kBar : ProgressMode::kLog) : o.progress;
  auto last_log = std::chrono::steady_clock::now();
  auto last_flush = last_log;
  for (std::size_t done = 0; done < sum.n_samples; ++done) {
    SampleResult r;
    queue.pop(r);
    if (r.status == SampleStatus::kFailed) ++sum.n_failed;
    if (r.status == SampleStatus::kImpact) ++sum.n_impact;
    if (r.status == SampleStatus::kMaxDuration) ++sum.n_max_duration;
    writer.write(r);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush > std::chrono::seconds(2)) {
      writer.flush();
      last_flush = now;
    }
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    const std::size_t finished = done + 1;
    const double per_min = elapsed > 0 ? 60.0 * static_cast<double>(finished) / elapsed : 0.0;
    const double eta = per_min > 0 ? 60.0 * static_cast<double>(sum.n_samples - finished) / per_min : 0.0;
    std::ostringstream line;
    line << finished << "/" << sum.n_samples << " done, " << sum.n_failed << " failed, " << std::fixed
         << std::setprecision(1) << per_min << " samples/min, elapsed " << format_duration(elapsed) << ", ETA "
         << format_duration(eta);
    if (mode == ProgressMode::kBar) {
      log << "\r" << line.str() << "   " << std::flush;
      if (finished == sum.n_samples) log << "\n";
    } else if (mode == ProgressMode::kLog && (now - last_log > std::chrono::seconds(30) || finished == sum.n_samples)) {
      log << line.str() << "\n" << std::flush;
      last_log = now;
    }
  }
  workers.join();
  writer.close();
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace perilune::campaigns
