#pragma once
// Third-body accelerations on a spacecraft at r relative to the Moon (direct minus indirect
// term: the Moon-centred frame is accelerated by the same body).
//
//   a = g(r - r_b) - g(-r_b)
// with g the body's field at a position relative to its centre. For the Sun g is a point
// mass; for the Earth a point mass plus J2 about its pole of date k:
//   g(d) = -mu d / |d|^3 - (3/2) J2 mu R^2 / |d|^5 [ (1 - 5 (d.k)^2/|d|^2) d + 2 (d.k) k ].
#include <Eigen/Dense>

#include <cmath>

namespace perilune::models {

using Vec3 = Eigen::Vector3d;

inline Vec3 point_mass_field(double mu, const Vec3& d) {
  const double r2 = d.squaredNorm();
  return -mu / (r2 * std::sqrt(r2)) * d;
}

inline Vec3 oblate_field(double mu, double j2, double radius, const Vec3& pole, const Vec3& d) {
  const double r2 = d.squaredNorm();
  const double r = std::sqrt(r2);
  const double dk = d.dot(pole);
  const double f = -1.5 * j2 * mu * radius * radius / (r2 * r2 * r);
  return point_mass_field(mu, d) + f * ((1.0 - 5.0 * dk * dk / r2) * d + 2.0 * dk * pole);
}

// r_body: the body's position relative to the Moon.
inline Vec3 third_body_point_mass(double mu, const Vec3& r, const Vec3& r_body) {
  return point_mass_field(mu, r - r_body) - point_mass_field(mu, -r_body);
}

inline Vec3 third_body_oblate(double mu, double j2, double radius, const Vec3& pole,
                              const Vec3& r, const Vec3& r_body) {
  return oblate_field(mu, j2, radius, pole, r - r_body) -
         oblate_field(mu, j2, radius, pole, -r_body);
}

}  // namespace perilune::models
