#pragma once
// Solar radiation pressure on a cannonball (sphere) spacecraft:
//
//   a = nu Cr (A / m) P(d) (r - r_sun) / |r - r_sun|,   P(d) = L / (4 pi c d^2),  d = |r - r_sun|
//
// Cr as in STK and GMAT (1: a perfect absorber, 2: a perfect mirror), A the cross-section,
// m the current mass, L the solar luminosity (3.839e26 W, the value of the station-keeping
// study's STK set-up: 1365 W/m^2 at 1 au), c the speed of light. nu is the lit fraction of
// the Sun's disc with both the Moon and the Earth as occulting bodies, each by the conical
// (umbra + penumbra) lens formula of models/shadow.hpp, combined as the product of the two
// (exact unless both discs overlap the Sun at once, which at a low lunar orbit they do only
// during a lunar eclipse's penumbral fringe). Geometric Sun (no light-time or aberration:
// the apparent position moves the shadow edge by ~8 s of the Sun's apparent motion).
// Montenbruck & Gill (2000), "Satellite Orbits", sec. 3.4 treat the same model.
// Accuracy: the model's own (the cannonball ignores attitude and reflectivity geometry); the
// implementation reproduces the closed form to round-off (tests/force_model_additions_test.cpp).
#include <Eigen/Dense>

namespace perilune::models {

using Vec3 = Eigen::Vector3d;

inline constexpr double kSolarLuminosityW = 3.839e26;
inline constexpr double kSpeedOfLightMps = 299792458.0;

// Lit fraction in [0, 1] at r (km, Moon-centred) with the Sun at sun_km and the Earth at
// earth_km (both Moon-centred).
double srp_lit_fraction(const Vec3& r_km, const Vec3& sun_km, const Vec3& earth_km);

// Unshadowed radiation pressure at distance d_km from the Sun, N/m^2.
double solar_radiation_pressure_npm2(double d_km);

// Acceleration in km/s^2 of a body with Cr A / m = cr_area_over_mass (m^2/kg) at r_km,
// including the lit fraction.
Vec3 srp_acceleration(const Vec3& r_km, const Vec3& sun_km, const Vec3& earth_km, double cr_area_over_mass);

}  // namespace perilune::models
