#include "kinds/lunar/lunar_cost.hpp"

#include <algorithm>
#include <cmath>

#include "models/constants.hpp"

namespace perilune::lunar {

double expected_days_flown(const LunarSettings& L, const LunarInputs& s) {
  if (L.law != ControlLaw::kNone) return s.max_days;
  const double h = s.a_km * (1.0 - s.e) - models::constants::kRadiusMoon;
  const double sin_i = std::sin(s.i_deg * models::constants::kDeg);
  return std::min(s.max_days, 12.6 * std::exp((h - 20.0) / 23.4) * (0.2 + 0.8 * sin_i * sin_i));
}

double flight_core_seconds(const LunarSettings& L, const LunarInputs& s) {
  const double n = s.degree;
  double evals_per_day = 5300.0 * std::max(1.0, std::pow(n / 20.0, 0.55)) * std::pow(1e-10 / s.tolerance, 0.125);
  // The switching law's thrust arcs are shorter and more frequent the larger the thrust
  // acceleration: each arc's two events restart the steps (measured: x1.4 at 0.15 mm/s^2,
  // x4.5 at 2 mm/s^2).
  // The first half day coasts: the orbit starts on its target and the law thrusts only once a
  // deviation passes its start tolerance.
  const double days = expected_days_flown(L, s);
  double thrust_days_factor = 1.0;
  if (L.law == ControlLaw::kLiu2022 && s.thrust_mN > 0 && days > 0) {
    const double boost = 1.97 * std::pow(s.thrust_mN / s.mass_kg, 0.84);
    thrust_days_factor = 1.0 + boost * std::max(0.0, days - 0.5) / days;
  }
  evals_per_day *= thrust_days_factor;
  if (L.method != IntegratorMethod::kRkf78) evals_per_day = 86400.0 / s.step_s;
  const double exact = 0.8e-9 * (n + 2.0) * (n + 3.0) / 2.0 + 15e-9 * n;
  const double field = L.surrogate == "grid" ? (0.9 + 0.01 * n) * 1e-6 : exact;
  double per_eval = 0.0;
  switch (L.method) {
    case IntegratorMethod::kRkf78: per_eval = field + 0.45e-6; break;
    case IntegratorMethod::kStormer: per_eval = 1.1 * field + 0.9e-6; break;
    case IntegratorMethod::kStormerThrust: per_eval = field + 0.6e-6; break;
  }
  if (L.law == ControlLaw::kLiu2022) per_eval += 0.15e-6;
  // The deadband corrector's lookahead flights, as often as the orbit leaves its band (measured:
  // about 0.45 us an evaluation with a 5 km half band and burn errors, 0.1 us at 10 km).
  if (L.law == ControlLaw::kDeadband) per_eval += 11e-6 / std::pow(std::max(s.band_km, 1.0), 2.0);
  if (L.srp) per_eval += 0.05e-6;
  if (L.solid_tide) per_eval += 0.1e-6;
  if (L.coverage.enabled) per_eval += 1.6e-6;
  constexpr double kSetUp = 0.2e-3;  // per sample: the strategy, recorder and buffers
  // The per-evaluation figures were measured with the machine's other core busy; alone (as
  // `perilune run` and the estimate test fly) an evaluation takes about 20 % less.
  constexpr double kAlone = 0.8;
  return kAlone * (days * evals_per_day * per_eval + kSetUp);
}

}  // namespace perilune::lunar
