#include "kinds/lunar/tuning_horizon.hpp"

#include <algorithm>
#include <cmath>

#include "models/constants.hpp"
#include "models/lunar_orientation.hpp"
#include "models/orbital_elements.hpp"

namespace perilune::lunar {

namespace {
constexpr double kHorizonPerCycle = 1.2;                 // one cycle plus 20 % for its phase
constexpr double kLongestHorizonDays = 365.0;
}  // namespace

double nodal_cycle_days(const models::GravityField& field, double a_km, double e, double i_rad) {
  const double j2 = -std::sqrt(5.0) * field.c(2, 0);
  const double n = std::sqrt(field.mu_km3s2 / (a_km * a_km * a_km)) * 86400.0;  // rad/day
  const double p = a_km * (1.0 - e * e);
  const double node_rate = -1.5 * n * j2 * std::pow(field.radius_km / p, 2) * std::cos(i_rad);
  const double relative = models::kIau2009MoonRotationDegPerDay * models::constants::kDeg - node_rate;
  return 2.0 * M_PI / std::abs(relative);
}

double tuning_horizon_days(const LunarModels& m, const LunarInputs& s) {
  const TuningSpec& t = m.settings().tuning;
  if (!t.horizon_auto) return t.horizon_days;
  const double deg = models::constants::kDeg;
  double i_rad = s.i_deg * deg;
  if (m.settings().frame != ElementsFrame::kMoonEquatorEpoch) {
    // The elements are given in other axes: the inclination that sets the node's motion is
    // the one over the Moon's equator of epoch.
    models::Vec3 r, v;
    models::kepler_to_cartesian({s.a_km, s.e, s.i_deg * deg, s.raan_deg * deg, s.argp_deg * deg, s.mean_anomaly_deg * deg},
                                m.field().mu_km3s2, r, v);
    const models::Mat3 to_equator = m.equator_to_icrf().transpose() * m.elements_to_icrf();
    i_rad = models::cartesian_to_kepler(to_equator * r, to_equator * v, m.field().mu_km3s2).i;
  }
  const double days = std::ceil(kHorizonPerCycle * nodal_cycle_days(m.field(), s.a_km, s.e, i_rad));
  return std::min(days, kLongestHorizonDays);
}

}  // namespace perilune::lunar
