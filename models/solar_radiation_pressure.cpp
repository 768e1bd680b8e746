#include "models/solar_radiation_pressure.hpp"

#include "models/constants.hpp"
#include "models/shadow.hpp"

namespace perilune::models {
namespace {

// Lit fraction with one occulting sphere of radius R centred at c.
double lit_by(const Vec3& r, const Vec3& sun, const Vec3& c, double radius) {
  const Vec3 rel = r - c, sun_rel = sun - c;
  // Occulter behind the spacecraft as seen from the Sun's side: the discs are at least 90 deg
  // apart, no trigonometry needed (the day side of every low orbit).
  if ((sun_rel - rel).dot(-rel) <= 0.0) return 1.0;
  return conical_lit_fraction(conical_geometry(rel, sun_rel, radius, constants::kRadiusSun));
}

}  // namespace

double srp_lit_fraction(const Vec3& r_km, const Vec3& sun_km, const Vec3& earth_km) {
  return lit_by(r_km, sun_km, Vec3::Zero(), constants::kRadiusMoon) *
         lit_by(r_km, sun_km, earth_km, constants::kRadiusEarth);
}

double solar_radiation_pressure_npm2(double d_km) {
  const double d_m = d_km * 1e3;
  return kSolarLuminosityW / (4.0 * constants::kPi * d_m * d_m * kSpeedOfLightMps);
}

Vec3 srp_acceleration(const Vec3& r_km, const Vec3& sun_km, const Vec3& earth_km, double cr_area_over_mass) {
  const double nu = srp_lit_fraction(r_km, sun_km, earth_km);
  if (nu == 0.0) return Vec3::Zero();
  const Vec3 from_sun = r_km - sun_km;
  const double d = from_sun.norm();
  // N/m^2 * m^2/kg = m/s^2 -> km/s^2
  return (nu * cr_area_over_mass * solar_radiation_pressure_npm2(d) * 1e-3 / d) * from_sun;
}

}  // namespace perilune::models
