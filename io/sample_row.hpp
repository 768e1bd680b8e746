#pragma once
// What one sample produces: one row of /results and one row of each /trajectories variable
// (the row the results writer stores; campaigns fill it).
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace perilune::io {

enum class SampleStatus : std::int8_t { kPending = 0, kImpact = 1, kMaxDuration = 2, kFailed = 3 };

struct SampleRow {
  std::size_t index = 0;
  SampleStatus status = SampleStatus::kPending;
  double lifetime_days = std::numeric_limits<double>::quiet_NaN();
  double fuel_depleted_days = std::numeric_limits<double>::quiet_NaN();
  double maintenance_days = 0.0;
  double fuel_used_kg = 0.0;
  double thrust_time_days = 0.0;
  std::int32_t burn_count = 0;
  double min_altitude_km = std::numeric_limits<double>::quiet_NaN();
  double max_altitude_km = std::numeric_limits<double>::quiet_NaN();
  double e_below_fraction = std::numeric_limits<double>::quiet_NaN();  // during maintenance
  // Time fraction of maintenance with some |Delta_k| above its start tolerance.
  double out_of_band_fraction = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> altitude_fraction;  // during maintenance, per histogram bin
  std::array<double, 3> control_weights = {0.0, 0.0, 0.0};
  // Day at which 1%, 2%, ..., 10% of the initial mass had been burnt (NaN if never).
  std::array<double, 10> days_at_fuel_fraction = {
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::int64_t n_steps = 0;
  std::int64_t n_force_evals = 0;
  double wall_seconds = 0.0;
  std::string message;
  std::vector<std::vector<float>> trajectory;  // [variable][n_out], NaN after the end
};

}  // namespace perilune::io
