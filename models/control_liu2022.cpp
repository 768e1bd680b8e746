#include "models/control_liu2022.hpp"

#include <algorithm>
#include <cmath>

namespace perilune::models {

Eigen::Matrix3d unw_basis(const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  Eigen::Matrix3d b;
  const Eigen::Vector3d eu = v.normalized();
  const Eigen::Vector3d ew = r.cross(v).normalized();
  b.col(0) = eu;
  b.col(1) = ew.cross(eu);
  b.col(2) = ew;
  return b;
}

Eigen::Vector3d Liu2022Law::gradient_unw(const OsculatingDetail& osc) const {
  return gradient_unw(osc, std::cos(osc.true_anomaly), std::sin(osc.eccentric_anomaly), std::cos(osc.arg_latitude));
}

Eigen::Vector3d Liu2022Law::gradient_unw(const OsculatingDetail& osc, double cos_f, double sin_E, double cos_u) const {
  const double a = osc.el.a, e = osc.el.e, n = osc.mean_motion;
  const double p = 1.0 + 2.0 * e * cos_f + e * e;
  const double sp = std::sqrt(p), s1e2 = std::sqrt(1.0 - e * e);
  const double da = target.a_km - a, de = target.e - e, di = target.i_rad - osc.el.i;
  const double cu = weights.a_km * da * 2.0 * sp / (n * s1e2) +
                    weights.e * de * 2.0 * s1e2 * (cos_f + e) / (n * a * sp);
  const double cn = -weights.e * de * (1.0 - e * e) * sin_E / (n * a * sp);
  const double cw = weights.i_rad * di * osc.radius * cos_u / (n * a * a * s1e2);
  return {cu, cn, cw};
}

Eigen::Vector3d Liu2022Law::direction_from_state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu) const {
  return direction_from_shape(cartesian_to_shape_with_vectors(r, v, mu), r, v);
}

Eigen::Vector3d Liu2022Law::direction_from_shape(const ShapeWithVectors& sv, const Eigen::Vector3d& r,
                                                 const Eigen::Vector3d& v) const {
  const OsculatingDetail& shape = sv.shape;
  const double rn = shape.radius, e = shape.el.e;
  const Eigen::Vector3d& h = sv.h;
  const double hn = h.norm();
  Eigen::Vector3d node(-h.y(), h.x(), 0.0);
  const double nn = node.norm();
  node = nn < 1e-14 * hn ? Eigen::Vector3d::UnitX() : (node / nn).eval();
  const double cos_u = node.dot(r) / rn;
  double cos_f = cos_u, sin_f = h.dot(node.cross(r)) / (hn * rn);  // e = 0: periapsis at the node
  if (e > 1e-14) {
    const Eigen::Vector3d& evec = sv.evec;
    cos_f = evec.dot(r) / (e * rn);
    sin_f = h.dot(evec.cross(r)) / (hn * e * rn);
  }
  const double sin_E = std::sqrt(1.0 - e * e) * sin_f / (1.0 + e * cos_f);
  const Eigen::Vector3d c = gradient_unw(shape, cos_f, sin_E, cos_u);
  const double norm = c.norm();
  if (!(norm > 0.0)) return Eigen::Vector3d::Zero();
  return unw_basis(r, v) * (c / norm);
}

Eigen::Vector3d Liu2022Law::direction(const OsculatingDetail& osc, const Eigen::Vector3d& r,
                                      const Eigen::Vector3d& v) const {
  const Eigen::Vector3d c = gradient_unw(osc);
  const double norm = c.norm();
  if (!(norm > 0.0)) return Eigen::Vector3d::Zero();
  return unw_basis(r, v) * (c / norm);
}

void Liu2022Law::optimal_angles(const OsculatingDetail& osc, double& alpha, double& beta) const {
  // gamma_1, gamma_2 of the study: the direction of (c_U, c_N) in the orbit plane and the
  // elevation of c out of it; alpha = pi/2 - gamma_1 = atan2(c_N, c_U), beta = pi/2 - gamma_2.
  // F(alpha, beta) = A cos(a) cos(b) + B sin(a) cos(b) + C sin(b); the study's stationary
  // point: gamma_1 = atan2(A, B), gamma_2 = atan2(sqrt(A^2 + B^2), C).
  const Eigen::Vector3d c = gradient_unw(osc);
  const double A = c[0], B = c[1], C = c[2];
  const double gamma1 = std::atan2(A, B);
  const double gamma2 = std::atan2(std::sqrt(A * A + B * B), C);
  alpha = 0.5 * 3.14159265358979323846 - gamma1;
  beta = 0.5 * 3.14159265358979323846 - gamma2;
}

double Liu2022Law::deviation_ratio(const OsculatingDetail& osc, const ElementTriple& tol) const {
  return std::max({std::abs(target.a_km - osc.el.a) / tol.a_km,
                   std::abs(target.e - osc.el.e) / tol.e,
                   std::abs(target.i_rad - osc.el.i) / tol.i_rad});
}

double Liu2022Law::objective(const OsculatingDetail& osc, const Eigen::Vector3d& unw) const {
  return gradient_unw(osc).dot(unw);
}

}  // namespace perilune::models
