// The time-only part of the force model (models/lunar_environment.hpp) per evaluation, in the
// same run as what it replaces: the Chebyshev table (Earth, Sun, Earth's pole, the Moon's
// orientation: one call per right-hand-side evaluation) against the sources it tabulates
// (ERFA's Moon98 and Epv00, the IAU 2006/2000A precession-nutation matrix, the IAU 2009 lunar
// angles and their rotation) evaluated directly, and against the table evaluated one
// component at a time (the layout before the components were evaluated together).
// Times follow the RKF7(8) stage times of 60-second steps, as a propagation reads the table.
#include <benchmark/benchmark.h>

#include "models/ephemeris.hpp"
#include "models/lunar_environment.hpp"
#include "models/lunar_orientation.hpp"

using namespace perilune;

namespace {

constexpr double kT0 = 946728000.0;  // 2030-01-01 TDB seconds since J2000, about

const models::LunarEnvironment& table() {
  static const models::ErfaEphemeris eph;
  static const models::LunarEnvironment env(eph, models::OrientationModel::kIau2009, nullptr, kT0, kT0 + 30 * 86400.0);
  return env;
}

// Stage times: 13 per 60-second step, spread over the step as the RKF7(8) nodes are.
double stage_time(std::int64_t k) {
  static const double c[13] = {0, 2.0 / 27, 1.0 / 9, 1.0 / 6, 5.0 / 12, 0.5, 5.0 / 6, 1.0 / 6, 2.0 / 3, 1.0 / 3, 1, 0, 1};
  return kT0 + 3600.0 + 60.0 * static_cast<double>((k / 13) % 20000) + 60.0 * c[k % 13];
}

void BM_EnvironmentTable(benchmark::State& state) {
  const auto& env = table();
  std::int64_t k = 0;
  for (auto _ : state) {
    const models::EnvironmentState s = env.at(stage_time(k++));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_EnvironmentTable);

void BM_EnvironmentSources(benchmark::State& state) {
  const models::ErfaEphemeris eph;
  std::int64_t k = 0;
  for (auto _ : state) {
    const double t = stage_time(k++);
    models::EnvironmentState s;
    s.earth_km = eph.earth_from_moon_km(t);
    s.sun_km = eph.sun_from_moon_km(t);
    s.earth_pole = models::earth_pole_of_date(t);
    s.icrf_to_body = models::icrf_to_body_iau2009_from_angles(models::iau2009_moon_angles(t));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_EnvironmentSources);

// The same table's 12 series evaluated one after another by the scalar recurrence (as
// engine::chebyshev_eval runs it, reading the coefficients with stride 12), then the same
// rotation: what evaluating the components together saves.
void BM_EnvironmentPerComponent(benchmark::State& state) {
  const auto& env = table();
  const engine::SegmentedChebyshev<12>& t = env.chebyshev_table();
  const int n = t.coefficients();
  std::int64_t k = 0;
  for (auto _ : state) {
    double x = 0.0;
    const double* c = t.segment_coefficients(stage_time(k++), x);
    Eigen::Matrix<double, 12, 1> v;
    for (int d = 0; d < 12; ++d) {
      double b1 = 0.0, b2 = 0.0;
      for (int j = n - 1; j >= 1; --j) {
        const double b0 = 2.0 * x * b1 - b2 + c[j * 12 + d];
        b2 = b1;
        b1 = b0;
      }
      v[d] = x * b1 - b2 + c[d];
    }
    models::EnvironmentState s;
    s.earth_km = v.segment<3>(0);
    s.sun_km = v.segment<3>(3);
    s.earth_pole = v.segment<3>(6).normalized();
    s.icrf_to_body = models::icrf_to_body_iau2009_from_angles(v.segment<3>(9));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_EnvironmentPerComponent);


}  // namespace

BENCHMARK_MAIN();
