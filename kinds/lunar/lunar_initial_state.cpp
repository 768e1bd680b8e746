#include "kinds/lunar/lunar_initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "models/constants.hpp"
#include "models/orbital_elements.hpp"

namespace perilune::lunar {

void orbit_from_altitudes(campaigns::Scenario& s) {
  const double R = models::constants::kRadiusMoon;
  const double h = s[lunar_key_index("orbit.altitude_km")];
  const double hp = s[lunar_key_index("orbit.periapsis_altitude_km")], ha = s[lunar_key_index("orbit.apoapsis_altitude_km")];
  double& a = s[lunar_key_index("orbit.a_km")];
  double& e = s[lunar_key_index("orbit.e")];
  if (!std::isnan(h)) {
    a = R + h;
  } else if (!std::isnan(hp) && !std::isnan(ha)) {
    a = R + 0.5 * (hp + ha);
    e = (ha - hp) / (2.0 * a);
  }
}

double initial_radius_km(const LunarInputs& x) {
  const double M = std::remainder(x.mean_anomaly_deg * models::constants::kDeg, 2.0 * M_PI);
  const double E = models::eccentric_from_mean(M, x.e);
  return x.a_km * (1.0 - x.e * std::cos(E));
}

namespace {

// The dispersed ones among the keys that set the initial radius, as "the dispersion of K drew
// V" phrases; all of them when none was dispersed.
std::string origins(const std::vector<std::string>& keys, const std::function<std::string(const std::string&)>& origin,
                    const std::function<bool(const std::string&)>& dispersed) {
  std::vector<std::string> chosen;
  for (const std::string& k : keys)
    if (dispersed(k)) chosen.push_back(k);
  if (chosen.empty()) chosen = keys;
  std::string s;
  for (std::size_t j = 0; j < chosen.size(); ++j) s += (j == 0 ? "" : j + 1 == chosen.size() ? " and " : ", ") + origin(chosen[j]);
  return s;
}

}  // namespace

std::string lunar_start_problem(const LunarInputs& x, const std::function<std::string(const std::string&)>& origin,
                                const std::function<bool(const std::string&)>& dispersed) {
  const double R = models::constants::kRadiusMoon;
  const std::string surface = campaigns::number_text(R) + (R == std::floor(R) ? ".0" : "") + " km surface";
  const struct {
    const char* key;
    double value;
  } elements[] = {{"orbit.a_km", x.a_km}, {"orbit.e", x.e}, {"orbit.i_deg", x.i_deg}, {"orbit.raan_deg", x.raan_deg},
                  {"orbit.argp_deg", x.argp_deg}, {"orbit.mean_anomaly_deg", x.mean_anomaly_deg}};
  for (const auto& el : elements)
    if (!std::isfinite(el.value)) return "initial element " + std::string(el.key) + " is not finite: " + origin(el.key);
  // Which inputs set a and e: the altitude keys when the orbit was given by altitude.
  std::vector<std::string> a_keys = {"orbit.a_km"}, e_keys = {"orbit.e"};
  if (!std::isnan(x.altitude_km)) {
    a_keys = {"orbit.altitude_km"};
  } else if (!std::isnan(x.periapsis_altitude_km)) {
    a_keys = e_keys = {"orbit.periapsis_altitude_km", "orbit.apoapsis_altitude_km"};
  }
  if (!(x.a_km > 0)) return "semi-major axis " + campaigns::number_text(x.a_km) + " km is not positive: " + origins(a_keys, origin, dispersed);
  if (!(x.e >= 0 && x.e < 1))
    return "eccentricity " + campaigns::number_text(x.e) + " is outside [0, 1): " + origins(e_keys, origin, dispersed) +
           (x.e < 0 ? " (a dispersion of e around a circular orbit: rayleigh = S draws magnitudes >= 0)" : "");
  const double r0 = initial_radius_km(x);
  if (r0 > R) return "";
  std::ostringstream alt;
  alt.precision(1);
  alt << std::fixed << r0 - R;
  const std::string head = "initial altitude " + alt.str() + " km: ";
  // A near-circular orbit below the surface: the semi-major axis (or altitude) put it there.
  if (x.a_km <= R && a_keys.size() == 1) return head + origin(a_keys[0]) + ", below the " + surface;
  std::vector<std::string> keys = a_keys;
  for (const std::string& k : e_keys)
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  keys.push_back("orbit.mean_anomaly_deg");
  return head + "the start (radius " + campaigns::number_text(r0) + " km) lies below the " + surface + ": " + origins(keys, origin, dispersed);
}

}  // namespace perilune::lunar
