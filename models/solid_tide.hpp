#pragma once
// Degree-2 solid tide of the Moon raised by a point mass (Earth, Sun), elastic (no lag),
// one Love number k2 for m = 0, 1, 2. The tidal potential of body j at the surface,
// W2 = GM_j R^2 / r_j^3 P2(cos psi), deforms the Moon, whose induced external potential is
//
//   dU(r) = k2 GM_j R^5 / (r_j^3 r^3) P2(cos psi),   cos psi = r . r_j / (r r_j),
//
// and its gradient, with A = k2 GM_j R^5 / (2 r_j^3) and u = r_j / r_j,
//
//   a = A [ 6 (r.u) u / r^5 - 15 (r.u)^2 r / r^7 + 3 r / r^5 ].
//
// This is the same field as the IERS Conventions (2010) eq. 6.6 corrections
// dC2m - i dS2m = k2/5 (GM_j/GM) (R/r_j)^3 Pbar2m(sin phi_j) e^{-i m lambda_j} added to the
// body-fixed coefficients (a few 1e-8 for the Earth's tide on the Moon), evaluated without
// going through the body frame; tests/force_model_additions_test.cpp checks the two against
// each other. Permanent and time-varying parts together ("full tide", the station-keeping
// study's STK setting): no permanent part is removed from the field's C20, C22 (choice:
// the fields' tide systems are not stated). R: the field's reference radius.
#include <Eigen/Dense>

#include <cmath>

namespace perilune::models {

inline Eigen::Vector3d solid_tide_acceleration(const Eigen::Vector3d& r, const Eigen::Vector3d& body, double mu_body,
                                               double k2, double radius) {
  const double rj2 = body.squaredNorm(), rj = std::sqrt(rj2);
  const Eigen::Vector3d u = body / rj;
  const double r2 = r.squaredNorm(), r1 = std::sqrt(r2);
  const double r5 = r2 * r2 * r1, ru = r.dot(u);
  const double R2 = radius * radius;
  const double A = 0.5 * k2 * mu_body * R2 * R2 * radius / (rj2 * rj);
  return (A / r5) * (6.0 * ru * u + (3.0 - 15.0 * ru * ru / r2) * r);
}

}  // namespace perilune::models
