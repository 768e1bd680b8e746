#pragma once
// The lunar kind's cost model for `perilune validate` and for longest-first scheduling: the
// core-seconds one sample takes, as (days flown) x (force evaluations per day) x (seconds per
// evaluation) + a fixed set-up per sample. Calibrated on measured runs (n_force_evals and
// wall_seconds of the quick presets and of dispersed 30 km polar orbits at degree 8, 20 and
// 165, each method, with and without the surrogate; tests/python/cost_estimate.py compares
// estimate and measurement, within a factor 2 on every one of them):
//   evaluations per day   rkf78: 5300 max(1, (n / 20)^0.55) (1e-10 / tol)^(1/8), with law
//                         liu2022 after its first half day (the orbit starts on its target) x
//                         (1 + 1.97 (F / m in mN/kg)^0.84) (its thrust arcs, shorter and more
//                         frequent the larger the acceleration: x1.4 at 0.15 mm/s^2, x4.5 at
//                         2 mm/s^2); the deadband corrector's lookahead flights are in its
//                         per-evaluation cost;
//                         stormer, stormer_thrust: 86400 / step_s (one evaluation a step);
//   seconds per evaluation  field + method overhead: exact field 0.8 ns (n + 2)(n + 3) / 2
//                         + 15 ns n (the recursion over (n + 2)(n + 3) / 2 coefficients and its
//                         per-degree set-up; degree 165: 13.7 us, degree 20: 0.5 us), surrogate (0.9 + 0.01 n) us (a cache-missing lookup in a
//                         ~400 MB table, its interpolated orders growing with n); rkf78 + 0.45 us,
//                         stormer 1.1 x field + 0.9 us, stormer_thrust + 0.6 us; + 0.15 us for law
//                         liu2022, + 11 us km^2 / band_km^2 for law deadband (its corrector's
//                         lookahead flights, as often as the orbit leaves its band: 0.45 us at
//                         5 km, 0.1 us at 10 km), + 0.05 us SRP, + 0.1 us solid tide, + 1.6 us
//                         coverage (the swath and station sampling);
//   alone                 x 0.8: the figures above were measured with the other core busy; on a
//                         machine left to the run, evaluations take about 20 % less;
//   days flown            max_days, except law "none": the typical lifetime of an uncontrolled
//                         orbit of periapsis altitude h and inclination i,
//                         12.6 days exp((h - 20 km) / 23.4 km) (0.2 + 0.8 sin^2 i), a fit to the
//                         LP165P degree-165 lifetimes of circular orbits at 20-50 km, i = 30, 60,
//                         90 deg, two nodes each (bench/degree; polar 12.6, 18.1, 45.5 days at 20,
//                         30, 50 km, i = 30 deg about 0.45 of those), and to the 7.96-day
//                         equatorial 50 km case; never beyond max_days. One orbit's lifetime
//                         differs from it by up to a factor 3 (the node decides too): a
//                         campaign-level figure, not a sample's.
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_inputs.hpp"

namespace perilune::lunar {

// Days the sample is expected to fly (see above).
double expected_days_flown(const LunarSettings& L, const LunarInputs& s);
// Core-seconds of one sample's flight, weight tuning excluded.
double flight_core_seconds(const LunarSettings& L, const LunarInputs& s);

}  // namespace perilune::lunar
