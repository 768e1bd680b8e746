#pragma once
// The Moon's shadow on the spacecraft.
//
// - Cylindrical (the study's choice): in shadow when r.s < 0 and |r - (r.s) s| < R, s the
//   unit Moon->Sun vector. Switching function (continuous, negative exactly in shadow):
//     g = |r_perp|^2 - R^2 on the night side (r.s < 0),  |r|^2 - R^2 on the day side.
// - Conical (umbra and penumbra, Sun of finite size): apparent radii a_s = asin(R_s/|r_s - r|),
//   a_m = asin(R/|r|) and separation c of the two discs seen from the spacecraft. Lit fraction
//   of the Sun's disc = 1 - (overlap area)/(pi a_s^2), the circle-circle lens area (Montenbruck
//   & Gill 2000, sec. 3.4.2 treat the same geometry). Penumbra starts at c = a_s + a_m,
//   umbra at c = a_m - a_s; thrust (and mass flow) scale with the lit fraction.
#include <Eigen/Dense>

namespace perilune::models {

using Vec3 = Eigen::Vector3d;

enum class ShadowModel { kNone, kCylindrical, kConical };

double cylindrical_shadow_function(const Vec3& r, const Vec3& sun, double radius);

struct ConicalGeometry {
  double a_sun, a_moon, separation;  // radians
};
ConicalGeometry conical_geometry(const Vec3& r, const Vec3& sun, double radius,
                                 double sun_radius);
// Lit fraction in [0, 1] of the solar disc.
double conical_lit_fraction(const ConicalGeometry& g);

}  // namespace perilune::models
