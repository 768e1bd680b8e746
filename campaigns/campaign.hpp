#pragma once
// A campaign file (TOML, ../shared/spec/interface.md) parsed and validated into a base
// scenario plus the axes that turn it into samples.
//
// Every numeric scalar key ("orbit.i_deg", "spacecraft.thrust_mN", ...) is addressable by
// its dotted name, so [grid] can vary any of them and /inputs records all of them.
// Errors name the file, line and key and say what would be valid (CampaignError).
#include <array>
#include <string>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/dispersion.hpp"

namespace perilune::campaigns {

class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every numeric input of one sample, addressable by dotted key. Non-numeric settings
// (model names, law, frame, ...) are campaign-wide.
struct Scenario {
  double max_days = 365.0;
  double a_km = 1788.0, e = 0.001, i_deg = 0.0, raan_deg = 0.0, argp_deg = 0.0,
         mean_anomaly_deg = 0.0;
  double degree = 165, order = 165;
  double tolerance = 1e-10;
  double max_steps = 5e7;  // a sample taking more steps ends as failed
  double step_s = 12.0;    // method "stormer": the fixed step (its accuracy; tolerance unused)
  double mass_kg = 100.0, fuel_kg = 10.0, thrust_mN = 20.0, isp_s = 1000.0;
  double start_a_km = 3.0, start_e = 0.0015, start_i_deg = 0.5;
  double stop_a_km = 1.0, stop_e = 0.0005, stop_i_deg = 0.1;
  double weight_a = 0.0, weight_e = 0.0, weight_i = 0.0;  // 0: auto (1 / start_tol^2)
  double e_fraction_bound = 4e-3;
};

// Registry of the numeric keys: name, unit, and where the value lives in a Scenario.
struct NumericKey {
  const char* name;
  const char* unit;
  double Scenario::*field;
};
const std::vector<NumericKey>& numeric_keys();
const NumericKey* find_numeric_key(const std::string& dotted);

struct GridAxis {
  std::string key;
  std::vector<double> values;
};

struct HistogramSpec {
  double start_km = 40.0, stop_km = 60.0, step_km = 2.0;
  // n_bins + 1 edges including -inf and +inf for under/overflow.
  std::vector<double> edges() const;
};

// [tuning]: used when [control] weights = "optimize" (campaigns/tuning.hpp).
struct TuningSpec {
  bool enabled = false;
  double horizon_days = 30.0;  // objective: fuel used per day over this horizon
  int budget = 60;             // candidate evaluations per tuned orbit
  std::string optimizer = "pso";  // "pso" (generations evaluated in parallel) or "cmaes"
  std::string per = "orbit";      // once per grid point ("orbit") or per "sample"
  double log10_range = 2.0;    // search log10(W_k / W_k,auto) in [-range, +range]
};

struct Campaign {
  std::filesystem::path path;
  std::string text;    // the file as read
  std::string sha256;  // of `text`
  std::string name;
  std::uint64_t seed = 0;
  std::string epoch_utc = "2030-01-01T00:00:00";
  std::string frame = "moon_equator_epoch";
  std::string gravity_model = "LP165P";
  // [gravity] surrogate = "grid": models/gravity_surrogate.hpp over the altitude band
  // (default: 20 km to the highest initial apoapsis + 30 km), cached in surrogate_cache
  // (default io::default_surrogate_cache_dir()).
  std::string surrogate = "none";
  std::optional<std::array<double, 2>> surrogate_altitude_km;
  std::string surrogate_cache;
  bool earth = true, earth_j2 = true, sun = true;
  std::string ephemeris = "erfa";
  std::string orientation = "iau2009";
  std::string method = "rkf78";
  std::string law = "none";
  bool weights_given = false;
  TuningSpec tuning;
  std::vector<std::array<double, 3>> tuned_weights;  // per sample, filled by the tuner
  std::string shadow = "cylindrical";
  double trajectory_step_min = 60.0;
  std::vector<std::string> trajectory = {"altitude_km", "a_km", "e", "i_deg", "raan_deg",
                                         "argp_deg"};
  HistogramSpec histogram;
  Scenario base;
  bool order_follows_degree = true;  // [gravity] order absent: order = degree
  std::vector<GridAxis> grid;
  DispersionSet dispersion;        // samples_per_point = 1 and no keys: none
  std::vector<double> dispersed;   // [sample][dispersion key] values, built at parse time

  std::size_t grid_point_count() const;
  std::size_t sample_count() const { return grid_point_count() * dispersion.samples_per_point; }
  // Inputs of sample k: grid point k / samples_per_point (row-major, last axis fastest),
  // then that point's dispersion draw k % samples_per_point.
  Scenario sample(std::size_t k) const;
  Scenario grid_point(std::size_t g) const;
  std::vector<int> grid_index(std::size_t k) const;
};

// Names of the trajectory variables a campaign may request.
const std::vector<std::string>& trajectory_variables();

Campaign load_campaign(const std::filesystem::path& path);
Campaign parse_campaign(const std::string& text, const std::filesystem::path& name_for_errors);

}  // namespace perilune::campaigns
