#include "models/shadow.hpp"

#include <algorithm>
#include <cmath>

#include "models/constants.hpp"

namespace perilune::models {

double cylindrical_shadow_function(const Vec3& r, const Vec3& sun, double radius) {
  const Vec3 s = sun.normalized();
  const double along = r.dot(s);
  if (along >= 0.0) return r.squaredNorm() - radius * radius;
  return (r - along * s).squaredNorm() - radius * radius;
}

ConicalGeometry conical_geometry(const Vec3& r, const Vec3& sun, double radius,
                                 double sun_radius) {
  const Vec3 to_sun = sun - r;
  const Vec3 to_moon = -r;
  const double ds = to_sun.norm(), dm = to_moon.norm();
  ConicalGeometry g;
  g.a_sun = std::asin(std::min(1.0, sun_radius / ds));
  g.a_moon = std::asin(std::min(1.0, radius / dm));
  const double c = std::clamp(to_sun.dot(to_moon) / (ds * dm), -1.0, 1.0);
  g.separation = std::acos(c);
  return g;
}

double conical_lit_fraction(const ConicalGeometry& g) {
  const double a = g.a_sun, b = g.a_moon, c = g.separation;
  if (c >= a + b) return 1.0;           // no overlap
  if (c <= b - a) return 0.0;           // umbra: Sun fully behind the Moon
  const double sun_area = constants::kPi * a * a;
  if (c <= a - b) return 1.0 - (constants::kPi * b * b) / sun_area;  // annular (not at low orbit)
  // Lens area of two overlapping discs (planar approximation of the small angular discs).
  const double x = (c * c + a * a - b * b) / (2.0 * c);
  const double y = std::sqrt(std::max(0.0, a * a - x * x));
  const double area = a * a * std::acos(std::clamp(x / a, -1.0, 1.0)) +
                      b * b * std::acos(std::clamp((c - x) / b, -1.0, 1.0)) - c * y;
  return std::clamp(1.0 - area / sun_area, 0.0, 1.0);
}

}  // namespace perilune::models
