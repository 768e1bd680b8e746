#include "apps/bench_command.hpp"

#include <nlohmann/json.hpp>

#include <limits>

#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "kinds/registry.hpp"
#include "apps/fma_peak.hpp"

#include <GeographicLib/SphericalHarmonic.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "io/gravity_readers.hpp"
#include "io/write_error.hpp"
#include "models/spherical_harmonic_gravity.hpp"

namespace perilune::apps {
namespace {

namespace fs = std::filesystem;

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

// CPU time of this thread: on a shared machine wall time would count other jobs' time slices.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

template <class F>
double best_ns_per_call(F&& f, int calls, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu_ns();
    for (int k = 0; k < calls; ++k) f(k);
    best = std::min(best, (thread_cpu_ns() - t0) / calls);
  }
  return best;
}

// Median and range of repeated measurements of one figure: a real regression moves the
// median beyond the range, a noisy neighbour widens the range.
struct Spread {
  double median = NAN, min = NAN, max = NAN;
  int n = 0;
};
Spread spread_of(std::vector<double> v) {
  Spread s;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  s.median = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  s.min = v.front();
  s.max = v.back();
  return s;
}
nlohmann::json spread_json(const Spread& s) {
  if (s.n == 0) return nullptr;
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}, {"repeats", s.n}};
}
std::string spread_text(const Spread& s) {
  if (s.n == 0) return "not measured";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << s.median << "x (range " << s.min << "-" << s.max << " over " << s.n << " repeats)";
  return o.str();
}

// A core's double-precision peak: clock (cpuinfo "cpu MHz", the nominal one: turbo raises it)
// x SIMD lanes x 2 (FMA) x `units` FMA units, for avx512 (8 lanes) and avx2 + fma (4); SSE2 has
// no FMA: 2 lanes x `units` ports.
double peak_gflops(const std::string& isa, double ghz, int units) {
  if (isa == "avx512") return ghz * 8 * 2 * units;
  if (isa == "avx2") return ghz * 4 * 2 * units;
  return ghz * 2 * units;
}
std::pair<std::string, double> core_isa_and_ghz() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, isa = "sse2";
  double mhz = NAN;
  while (std::getline(in, line)) {
    if (line.rfind("cpu MHz", 0) == 0 && std::isnan(mhz)) mhz = std::strtod(line.substr(line.find(':') + 1).c_str(), nullptr);
    if (line.rfind("flags", 0) == 0 && isa == "sse2") {
      const bool avx512 = line.find(" avx512f") != std::string::npos;
      const bool avx2 = line.find(" avx2") != std::string::npos && line.find(" fma") != std::string::npos;
      isa = avx512 ? "avx512" : avx2 ? "avx2" : "sse2";
    }
  }
  return {isa, mhz / 1000.0};
}
// The instructions the exact kernel runs here: its 4-lane vectors are 256 bits, so AVX2 + FMA
// at best (the x86-64-v3 clone picked at load time, models/spherical_harmonic_gravity.cpp), even
// on an AVX-512 core; SSE2 on cores without AVX2.
std::string kernel_isa(const std::string& core_isa) { return core_isa == "sse2" ? "sse2" : "avx2"; }

std::string campaign_text(double days, int degree, const std::string& law, int samples) {
  std::ostringstream o;
  o << "[campaign]\nname = \"bench\"\nmax_days = " << days << "\n[orbit]\na_km = 1788.0\ne = 0.0005\nraan_deg = 240.0\n"
    << "[gravity]\ndegree = " << degree << "\n[control]\nlaw = \"" << law << "\"\n[output]\ntrajectory_step_min = 0.0\n";
  if (samples > 1) o << "[grid]\n\"orbit.i_deg\" = { start = 1.0, stop = " << samples << ".0, step = 1.0 }\n";
  return o.str();
}

// A figure measured by one of the bench/ executables (they link the peers, Boost.Odeint
// among them, which this binary does not): run from the directory this binary lives in,
// its report echoed, the number read from its JSON. nullopt when it is missing or fails.
std::map<std::string, std::optional<double>> bench_figures(const std::string& exe, const std::string& args,
                                                           const std::vector<std::string>& keys,
                                                           const fs::path& dir, std::ostream& out) {
  std::map<std::string, std::optional<double>> got;
  for (const auto& k : keys) got[k] = std::nullopt;
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path() / exe;
  if (!fs::exists(bin)) {
    out << "  (" << exe << " not found beside this binary: not measured)\n";
    return got;
  }
  const fs::path json = dir / (exe + ".json"), log = dir / (exe + ".log");
  const std::string cmd = bin.string() + " " + args + " --json " + json.string() + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream lg(log);
  for (std::string line; std::getline(lg, line);) out << "  " << line << "\n";
  if (rc != 0) return got;
  std::ifstream j(json);
  const nlohmann::json doc = nlohmann::json::parse(j, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) return got;
  for (const auto& key : keys)
    if (const auto it = doc.find(key); it != doc.end() && it->is_number() && std::isfinite(it->get<double>())) got[key] = it->get<double>();
  return got;
}

// null when not measured (or not a number: JSON has no NaN). value_or rather than *v: GCC 12
// warns of an uninitialized optional inside nlohmann's constructor otherwise.
nlohmann::json json_number(const std::optional<double>& v) {
  const double x = v.value_or(std::numeric_limits<double>::quiet_NaN());
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// The median of a repeated figure (null when it was not measured).
nlohmann::json median_or_null(const Spread& s) { return s.n ? nlohmann::json(s.median) : nlohmann::json(nullptr); }

// A map keyed by degree or thread count as a JSON object with string keys.
nlohmann::json by_key(const std::map<int, double>& m) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [k, v] : m) o[std::to_string(k)] = v;
  return o;
}

// Gravity ns per evaluation at degree 20/50/100/165, Perilune's kernel and GeographicLib's,
// with the ratio from interleaved repeats; returns Perilune's ns at degree 165.
double bench_gravity(const models::GravityField& field, bool quick, std::ostream& out, nlohmann::json& j) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> G(0, 1);
  std::uniform_real_distribution<double> H(10.0, 100.0);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 1000; ++k) pts.push_back(Eigen::Vector3d(G(rng), G(rng), G(rng)).normalized() * (1738.0 + H(rng)));
  const int calls = quick ? 500 : 5000, repeats = quick ? 5 : 9;
  std::map<int, double> ours, geolib;
  std::map<int, Spread> ratio_spread;
  out << "gravity, LP165P, ns per evaluation (same 1000 points, 10-100 km):\n"
      << "  degree    Perilune  GeographicLib   ratio (median of " << repeats << " interleaved repeats, range)\n";
  for (int n : {20, 50, 100, 165}) {
    models::SphericalHarmonicGravity kernel(field, n, n);
    auto ws = kernel.make_workspace();
    volatile double sink = 0;
    std::vector<double> C, S;
    field.column_major(n, C, S);
    const GeographicLib::SphericalHarmonic sh(C, S, n, field.radius_km, GeographicLib::SphericalHarmonic::FULL);
    const int gcalls = std::max(100, calls / 4);
    // Interleaved: each repeat times both, so a neighbour's burst hits one ratio, not one side.
    std::vector<double> ratios;
    ours[n] = geolib[n] = 1e300;
    for (int r = 0; r < repeats; ++r) {
      const double o = best_ns_per_call([&](int k) { sink = sink + kernel.acceleration(pts[static_cast<std::size_t>(k) % 1000], ws).x(); }, calls, 1);
      const double g = best_ns_per_call([&](int k) {
        double gx, gy, gz;
        const auto& p = pts[static_cast<std::size_t>(k) % 1000];
        sink = sink + sh(p.x(), p.y(), p.z(), gx, gy, gz) + gx;
      }, gcalls, 1);
      ours[n] = std::min(ours[n], o);
      geolib[n] = std::min(geolib[n], g);
      ratios.push_back(g / o);
    }
    ratio_spread[n] = spread_of(ratios);
    out << "  " << std::setw(6) << n << std::setw(12) << std::fixed << std::setprecision(0) << ours[n] << std::setw(15)
        << geolib[n] << "   " << spread_text(ratio_spread[n]) << "\n";
  }

  nlohmann::json ratios = nlohmann::json::object();
  for (const auto& [n, sp] : ratio_spread) ratios[std::to_string(n)] = spread_json(sp);
  j["gravity_ns_per_eval"] = by_key(ours);
  j["geographiclib_ns_per_eval"] = by_key(geolib);
  j["gravity_ratio_vs_geographiclib"] = ratios;
  return ours[165];
}

// The exact kernel's achieved rate at degree 165 against the core's measured FMA peak.
void bench_kernel_peak(const models::GravityField& field, double ns_165, std::ostream& out, nlohmann::json& j) {
  const double flops_165 = models::SphericalHarmonicGravity(field, 165, 165).flops_per_evaluation();
  const double gflops_165 = flops_165 / ns_165;
  const auto [core_isa, ghz] = core_isa_and_ghz();
  // Peaks measured by an FMA-bound loop at the core's widest vectors and at the kernel's (4
  // lanes); the nominal-clock figures only where no such loop can run (SSE2 cores).
  const double nominal_core = peak_gflops(core_isa, ghz, 2), nominal_kernel = peak_gflops(kernel_isa(core_isa), ghz, 2);
  const std::optional<double> fma8 = core_isa == "avx512" ? measured_fma_gflops(8) : std::nullopt;
  const std::optional<double> fma4 = measured_fma_gflops(4);
  const double kernel_peak = fma4.value_or(nominal_kernel);
  const double core_peak = fma8 ? *fma8 : fma4 ? *fma4 : nominal_core;
  out << "\nexact kernel at degree 165: " << std::setprecision(0) << flops_165 << " flops per evaluation, "
      << std::setprecision(2) << gflops_165 << " GFLOP/s; core peak " << core_peak << " GFLOP/s (" << core_isa << ", "
      << (fma4 ? "measured by an FMA-bound loop" : "nominal clock, 2 FMA units assumed") << "; "
      << std::setprecision(0) << 100.0 * gflops_165 / core_peak << "%), " << std::setprecision(2) << kernel_peak
      << " GFLOP/s for the kernel's " << kernel_isa(core_isa) << " code (" << std::setprecision(0)
      << 100.0 * gflops_165 / kernel_peak << "%); the nominal " << std::setprecision(2) << ghz << " GHz would give "
      << nominal_core << " and " << nominal_kernel << "\n" << std::setprecision(2);

  j["gravity_flops_per_eval_165"] = flops_165;
  j["gravity_gflops_165"] = gflops_165;
  j["core_peak_gflops"] = core_peak;
  j["kernel_code_peak_gflops"] = kernel_peak;
  j["core_isa"] = core_isa;
  j["kernel_isa"] = kernel_isa(core_isa);
}

// Simulated days per core-second, one uncontrolled orbit per degree.
void bench_propagation(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j) {
  std::map<int, double> days_per_cs;
  const double days = quick ? 0.25 : 1.0;
  out << "\npropagation, one uncontrolled 50 km orbit, " << days << " day(s):\n";
  for (int n : {50, 165}) {
    const lunar::LunarCampaign c = lunar::parse_lunar_campaign(campaign_text(days, n, "none", 1), "bench.toml");
    const lunar::LunarModels m(c, data);
    const double c0 = cpu_seconds();
    const auto r = lunar::fly_sample(c, m, 0);
    const double cs = cpu_seconds() - c0;
    days_per_cs[n] = r.lifetime_days / cs;
    out << "  degree " << std::setw(3) << n << ": " << std::setprecision(2) << days_per_cs[n] << " simulated days per core-second ("
        << r.n_force_evals << " force evaluations)\n";
  }
  j["days_per_core_second"] = by_key(days_per_cs);
}

// Core-seconds per maintained simulated day, one cell (20 mN, a = 1788 km, i = 0) flown with
// RKF7(8) at 1e-10 and with stormer_thrust as the 50 km fast presets fly it (20 s, order 6), interleaved (each repeat times both, so
// a neighbour's burst hits one ratio, not one side); exact kernel at the bench's degree.
void bench_maintained(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j) {
  const int mdeg = quick ? 20 : 165, mrep = quick ? 3 : 5;
  const double mdays = quick ? 0.5 : 2.0;
  std::vector<double> per_day_st, per_day_rk, speedups;
  for (int r = 0; r < mrep; ++r) {
    double per_day[2] = {0.0, 0.0};
    for (int k = 0; k < 2; ++k) {
      const std::string integ = k == 0 ? "[integrator]\nmethod = \"rkf78\"\ntolerance = 1e-10\n"
                                       : "[integrator]\nmethod = \"stormer_thrust\"\nstep_s = 20.0\norder = 6\n";
      const lunar::LunarCampaign c = lunar::parse_lunar_campaign(campaign_text(mdays, mdeg, "liu2022", 1) + integ, "bench.toml");
      const lunar::LunarModels m(c, data);
      const double c0 = cpu_seconds();
      const auto res = lunar::fly_sample(c, m, 0);
      per_day[k] = (cpu_seconds() - c0) / res.lifetime_days;
    }
    per_day_rk.push_back(per_day[0]);
    per_day_st.push_back(per_day[1]);
    speedups.push_back(per_day[0] / per_day[1]);
  }
  const Spread maint_st = spread_of(per_day_st), maint_rk = spread_of(per_day_rk), maint_speedup = spread_of(speedups);
  out << "\nmaintained propagation, 20 mN, degree " << mdeg << ", " << mdays << " day(s), core-seconds per simulated day:\n"
      << std::setprecision(4) << "  stormer_thrust (20 s, order 6): " << maint_st.median << " (" << maint_st.min << "-" << maint_st.max
      << ")\n  rkf78 (1e-10): " << maint_rk.median << " (" << maint_rk.min << "-" << maint_rk.max
      << ")\n  speed-up: " << spread_text(maint_speedup) << "\n" << std::setprecision(2);

  j["maintained_core_s_per_day"] = spread_json(maint_st);
  j["maintained_core_s_per_day_rkf78"] = spread_json(maint_rk);
  j["maintained_speedup_vs_rkf78"] = spread_json(maint_speedup);
}

// Parallel efficiency and samples per minute on a small maintained campaign (files in dir).
void bench_campaign(bool quick, const io::DataPath& data, const fs::path& dir, std::ostream& out, nlohmann::json& j) {
  const int cpus = campaigns::available_cpus();
  const int samples = std::max(8, 8 * cpus);
  const lunar::LunarCampaign pc = lunar::parse_lunar_campaign(campaign_text(quick ? 1.0 : 5.0, 20, "liu2022", samples), "bench.toml");
  const lunar::LunarModels pm(pc, data);
  std::map<int, double> wall, eff;
  std::ostringstream sink_log;
  for (int t = 1; t <= cpus; ++t) {
    campaigns::RunOptions o;
    std::string file = "p";  // (built stepwise: GCC 12 warns falsely on a + chain here)
    file += std::to_string(t);
    file += ".h5";
    o.out = dir / file;
    o.threads = t;
    o.overwrite = true;
    o.progress = campaigns::ProgressMode::kNone;
    wall[t] = campaigns::run_campaign(pc, pm, o, sink_log).wall_seconds;
    eff[t] = wall[1] / (t * wall[t]);
  }
  out << "\ncampaign, " << samples << " maintained samples (degree 20):\n";
  for (int t = 1; t <= cpus; ++t)
    out << "  " << t << " thread(s): " << std::setprecision(2) << wall[t] << " s, " << 60.0 * samples / wall[t]
        << " samples/min, parallel efficiency " << eff[t] << "\n";
  const double rss = peak_rss_mb();  // of this process; the bench/ runs below report their own
  out << "\npeak RSS: " << std::setprecision(1) << rss << " MB\n";

  j["machine"]["cpus"] = cpus;
  j["samples_per_minute"] = 60.0 * samples / wall[cpus];
  j["parallel_efficiency"] = by_key(eff);
  j["peak_rss_mb"] = rss;
}

// The bench/ executables beside this binary (integrator, surrogate, peer pipeline), their
// timed ratios repeated (median and range).
void bench_executables(bool quick, const fs::path& dir, std::ostream& out, nlohmann::json& j) {
  const std::string q = quick ? "--quick" : "";
  out << "\nintegrator work-precision (bench/integrator_bench" << (quick ? ", quick: 0.1 day, 1 cm" : "") << "):\n";
  const auto ratio = bench_figures("integrator_bench", q, {"integrator_evals_ratio_vs_odeint_rkf78"}, dir, out)
                         .at("integrator_evals_ratio_vs_odeint_rkf78");
  // The timed ratios of the bench/ executables: repeated, median and range reported.
  const int exe_repeats = 3;
  auto repeated = [&](const std::string& exe, const std::string& args, const std::vector<std::string>& keys,
                      const std::string& timed) {
    std::map<std::string, std::optional<double>> first;
    std::vector<double> values;
    for (int r = 0; r < exe_repeats; ++r) {
      std::ostringstream quiet;
      auto got = bench_figures(exe, args, keys, dir, r == 0 ? out : quiet);
      if (r == 0) first = got;
      if (got.at(timed)) values.push_back(*got.at(timed));
    }
    return std::pair{first, spread_of(values)};
  };
  out << "\ngravity surrogate (bench/surrogate_bench" << (quick ? ", quick: degree 40, 40-60 km" : ", degree 165, 40-60 km")
      << "):\n";
  const std::string sargs = quick ? "--quick" : "--degree 165 --alt 40:60 --points 50000";
  const auto [sur, speedup_spread] = repeated("surrogate_bench", sargs, {"speedup_orbit", "max_accel_error_mps2"}, "speedup_orbit");
  const auto sur_err = sur.at("max_accel_error_mps2");
  out << "  surrogate speed-up: " << spread_text(speedup_spread) << "\n";
  out << "\npeer pipeline (bench/peer_pipeline_bench" << (quick ? ", quick: degree 30, 0.3 days" : ", 5 days") << "):\n";
  const auto [peer_first, peer_spread] = repeated("peer_pipeline_bench", q, {"peer_pipeline_ratio"}, "peer_pipeline_ratio");
  out << "  peer pipeline ratio: " << spread_text(peer_spread) << "\n";
  j["integrator_evals_ratio_vs_odeint_rkf78"] = json_number(ratio);
  j["surrogate_speedup_165"] = median_or_null(speedup_spread);
  j["surrogate_speedup_165_spread"] = spread_json(speedup_spread);
  j["surrogate_max_accel_error_mps2"] = json_number(sur_err);
  j["peer_pipeline_ratio"] = median_or_null(peer_spread);
  j["peer_pipeline_ratio_spread"] = spread_json(peer_spread);
}

}  // namespace

int run_bench(bool quick, const std::string& json_path, const io::DataPath& data, std::ostream& out) {
  const models::GravityField field = io::load_gravity_model("LP165P", data);
  out << "machine: " << cpu_model() << ", " << campaigns::available_cpus() << " CPU(s) usable\n\n";
  nlohmann::json j = {{"machine", {{"cpu", cpu_model()}}}, {"quick", quick}};
  const double ns_165 = bench_gravity(field, quick, out, j);
  bench_kernel_peak(field, ns_165, out, j);
  std::string dirname = "perilune-bench-";
  dirname += std::to_string(getpid());
  const fs::path dir = fs::temp_directory_path() / dirname;
  fs::create_directories(dir);
  bench_propagation(quick, data, out, j);
  bench_maintained(quick, data, out, j);
  bench_campaign(quick, data, dir, out, j);
  bench_executables(quick, dir, out, j);
  fs::remove_all(dir);
  if (!json_path.empty()) {
    io::write_text_file(json_path, j.dump(2) + "\n");
    out << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace perilune::apps

namespace perilune::apps {

Subcommand add_bench_command(CLI::App& app, const CommandContext&) {
  struct Args {
    bool quick = false;
    std::string json, data_dir;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "measure this machine's throughput (gravity vs GeographicLib, days per core-second, parallel efficiency)");
  cmd->add_flag("--quick", a->quick, "a short run (about a minute)");
  cmd->add_option("--json", a->json, "also write the figures as JSON");
  add_data_dir_option(cmd, a->data_dir);
  return {cmd, [a] { return run_bench(a->quick, a->json, data_path(a->data_dir), std::cout); }};
}

}  // namespace perilune::apps
