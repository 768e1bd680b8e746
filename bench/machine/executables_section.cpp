#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/machine/measure.hpp"
#include "bench/machine/sections.hpp"

namespace perilune::machine_bench {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

// Their timed ratios are repeated (median and range).
void executables_section(bool quick, const std::filesystem::path& dir, std::ostream& out, nlohmann::json& j) {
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

}  // namespace perilune::machine_bench
