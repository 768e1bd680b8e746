#pragma once
// The non-averaged validation model of the frozen-orbit theory (reference
// ../shared/reference/frozen-orbits.md, section 2): a Moon-centred frame rotating at nu about
// the lunar pole, x toward the Earth, the lunar equator taken as the Moon's orbit plane:
//   x'' - 2 nu y' = 3 nu^2 x - mu x/r^3 + dZ/dx
//   y'' + 2 nu x' =          - mu y/r^3 + dZ/dy
//   z''           = -nu^2 z  - mu z/r^3 + dZ/dz
//   Z = (mu/r) sum_{n=2..N} (rho/r)^n C_n P_n(z/r),  C_n = sqrt(2n + 1) Cbar_n0
// Coriolis, centrifugal and the Hill tidal potential (nu^2/2)(3 x^2 - r^2); no Sun, no
// tesserals. Jacobi integral C = |v|^2/2 - (nu^2/2)(3 x^2 - z^2) - mu/r - Z is conserved
// (tests/frozen_orbits_test.cpp). Accuracy: the right-hand side is exact to rounding
// (Legendre recurrences in u = z/r).
#include <Eigen/Dense>

#include <cmath>
#include <vector>

#include "engine/ode_types.hpp"

namespace perilune::models {

// An axially symmetric field: the central term plus zonals C_2..C_N (unnormalized).
struct ZonalField {
  double mu = 0, rho = 0;
  std::vector<double> cn;  // cn[n], n = 0..N (0, 1 unused)

  double potential(const Eigen::Vector3d& r) const {  // mu/r + Z
    const double rn = r.norm(), u = r.z() / rn;
    double p0 = 1, p1 = u, z = 0;
    for (std::size_t n = 1; n + 1 < cn.size(); ++n) {
      const double p2 = ((2.0 * n + 1) * u * p1 - n * p0) / (n + 1.0);
      p0 = p1, p1 = p2;
      z += cn[n + 1] * std::pow(rho / rn, static_cast<double>(n + 1)) * p1;
    }
    return mu / rn * (1.0 + z);
  }
  Eigen::Vector3d acceleration(const Eigen::Vector3d& r) const {  // grad(mu/r + Z)
    const double rn = r.norm(), u = r.z() / rn;
    const Eigen::Vector3d rh = r / rn, grad_u = (Eigen::Vector3d::UnitZ() - u * rh) / rn;
    Eigen::Vector3d acc = -mu / (rn * rn) * rh;
    double p0 = 1, p1 = u, dp0 = 0, dp1 = 1;
    for (std::size_t n = 1; n + 1 < cn.size(); ++n) {
      const double p2 = ((2.0 * n + 1) * u * p1 - n * p0) / (n + 1.0), dp2 = dp0 + (2.0 * n + 1) * p1;
      p0 = p1, p1 = p2, dp0 = dp1, dp1 = dp2;
      const double m = static_cast<double>(n + 1);
      const double k = mu * cn[n + 1] * std::pow(rho, m) / std::pow(rn, m + 1);
      acc += k * (-(m + 1) / rn * p1 * rh + dp1 * grad_u);
    }
    return acc;
  }
};

class HillZonalDynamics {
 public:
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  using State = engine::Vec<kDim>;

  HillZonalDynamics(ZonalField field, double nu) : f_(std::move(field)), nu_(nu) {}

  void derivative(double, const State& y, State& dy) const {
    const Eigen::Vector3d r = y.head<3>();
    const Eigen::Vector3d g = f_.acceleration(r);
    dy.head<3>() = y.segment<3>(3);
    dy[3] = 2 * nu_ * y[4] + 3 * nu_ * nu_ * r.x() + g.x();
    dy[4] = -2 * nu_ * y[3] + g.y();
    dy[5] = -nu_ * nu_ * r.z() + g.z();
  }
  bool rhs_smooth() const { return true; }

  double jacobi(const State& y) const {
    const Eigen::Vector3d r = y.head<3>();
    return 0.5 * y.segment<3>(3).squaredNorm() - 0.5 * nu_ * nu_ * (3 * r.x() * r.x() - r.z() * r.z()) - f_.potential(r);
  }
  // Inertial position and velocity (axes coinciding with the rotating ones at t = 0).
  void to_inertial(double t, const State& y, Eigen::Vector3d& r, Eigen::Vector3d& v) const {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(nu_ * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d rr = y.head<3>();
    r = R * rr;
    v = R * (y.segment<3>(3) + nu_ * Eigen::Vector3d::UnitZ().cross(rr));
  }
  State from_inertial(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const {  // at t = 0
    State y;
    y << r, v - nu_ * Eigen::Vector3d::UnitZ().cross(r);
    return y;
  }
  const ZonalField& field() const { return f_; }
  double nu() const { return nu_; }

 private:
  ZonalField f_;
  double nu_;
};

}  // namespace perilune::models
