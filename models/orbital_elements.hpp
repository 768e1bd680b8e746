#pragma once
// Osculating Keplerian elements <-> Cartesian state, robust at e -> 0 and i -> 0 or 180 deg.
//
// Conventions where angles are undefined: for an equatorial orbit (|node| < 1e-14 |h|) the
// node is taken along +x (raan = 0); for a circular orbit (e < 1e-14) periapsis is taken at
// the node (argp = 0) and the anomalies equal the argument of latitude. The argument of
// latitude u = argp + f is always well defined and is what the round trip uses, so the
// Cartesian state is reproduced to ~1e-15 relative even where argp and f separately are not.
// Elliptic orbits only (0 <= e < 1).
#include <Eigen/Dense>

namespace perilune::models {

using Vec3 = Eigen::Vector3d;

struct KeplerElements {
  double a = 0.0;     // semi-major axis (length unit of the state)
  double e = 0.0;
  double i = 0.0;     // rad
  double raan = 0.0;  // rad, [0, 2 pi)
  double argp = 0.0;  // rad, [0, 2 pi)
  double mean_anomaly = 0.0;  // rad, [0, 2 pi)
};

// Extra angles the control law uses, computed together with the elements.
struct OsculatingDetail {
  KeplerElements el;
  double true_anomaly = 0.0;
  double eccentric_anomaly = 0.0;
  double arg_latitude = 0.0;  // u = argp + f
  double mean_motion = 0.0;   // rad per time unit
  double radius = 0.0;
};

OsculatingDetail cartesian_to_osculating(const Vec3& r, const Vec3& v, double mu);
// The orbit's shape alone (`shape`: a, e, i, the radius and the mean motion, by the same
// operations as cartesian_to_osculating, equal to the bit; the node, periapsis and anomalies
// left zero), with the two vectors it is built from. One atan2 instead of five, for the callers
// that need no angle in the plane (a switching function on a, e, i, time fractions of the
// recorder) or go on to angles without arctangents (models/control_liu2022.cpp).
struct ShapeWithVectors {
  OsculatingDetail shape;
  Vec3 h, evec;  // angular momentum r x v, eccentricity vector
};
ShapeWithVectors cartesian_to_shape_with_vectors(const Vec3& r, const Vec3& v, double mu);
// The same by a cheaper route that may differ in the last bits: i = atan2(sqrt(h_x^2 + h_y^2), h_z)
// on h itself (no hypot, no unit vector; h ~ 1e4 km^2/s cannot overflow), within 2 ulp of the
// above (tests/control_test.cpp, OrbitalElements.ShapeEstimateRouteMatchesTheExactOne). For the fixed-step methods' estimates
// (LunarDynamics::set_direction_estimate); RKF7(8) keeps the route above.
ShapeWithVectors cartesian_to_shape_with_vectors_estimate(const Vec3& r, const Vec3& v, double mu);
inline KeplerElements cartesian_to_kepler(const Vec3& r, const Vec3& v, double mu) {
  return cartesian_to_osculating(r, v, mu).el;
}
void kepler_to_cartesian(const KeplerElements& el, double mu, Vec3& r, Vec3& v);

// Kepler's equation M = E - e sin E, Newton iteration to machine precision.
double eccentric_from_mean(double M, double e);
double true_from_eccentric(double E, double e);
double eccentric_from_true(double f, double e);

}  // namespace perilune::models
