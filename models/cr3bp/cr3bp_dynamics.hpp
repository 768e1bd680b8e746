#pragma once
// Circular restricted three-body problem of the Earth-Moon system with a constant
// low-thrust acceleration fixed in the rotating frame (De Leo & Pontani 2022; reference
// ../shared/reference/cr3bp-low-thrust.md, sections 1-2).
//
// Synodic frame, barycentric, +x from Earth to Moon, canonical units (DU = Earth-Moon
// distance, TU = 1 / mean motion); Earth at (-mu, 0, 0), Moon at (1 - mu, 0, 0):
//   x'' = 2 y' + Omega_x + a_x,   y'' = -2 x' + Omega_y + a_y,   z'' = Omega_z + a_z
//   Omega = (x^2 + y^2)/2 + (1 - mu)/r1 + mu/r2
//   a = a_lt (cos alpha cos beta, sin alpha cos beta, sin beta)
// Modified Jacobi integral C = 2 Omega + 2 a.r - |v|^2: constant while a is constant in the
// rotating frame (a.r is then a potential); a change of a at r changes C by 2 (a_new - a_old).r.
// Accuracy: the right-hand side is exact to rounding; conservation of C along a propagation
// measures the integrator (tests/cr3bp_test.cpp).
#include <Eigen/Dense>

#include "engine/ode_types.hpp"

namespace perilune::models {

class Cr3bpDynamics {
 public:
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  using State = engine::Vec<kDim>;
  using Vec3 = Eigen::Vector3d;

  explicit Cr3bpDynamics(double mu) : mu_(mu) {}

  // Thrust acceleration (canonical DU/TU^2) and its angles in the rotating frame (radians).
  void set_thrust(double a_lt, double alpha, double beta) {
    a_lt_ = a_lt;
    alpha_ = alpha;
    beta_ = beta;
    a_ = a_lt * Vec3(std::cos(alpha) * std::cos(beta), std::sin(alpha) * std::cos(beta), std::sin(beta));
  }
  double a_lt() const { return a_lt_; }
  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  const Vec3& thrust() const { return a_; }
  double mu() const { return mu_; }

  void derivative(double, const State& y, State& dy) const {
    const Vec3 r = y.head<3>();
    const Vec3 g = grad_omega(mu_, r);
    dy.head<3>() = y.segment<3>(3);
    dy[3] = 2.0 * y[4] + g.x() + a_.x();
    dy[4] = -2.0 * y[3] + g.y() + a_.y();
    dy[5] = g.z() + a_.z();
  }
  bool rhs_smooth() const { return true; }

  Vec3 earth() const { return Vec3(-mu_, 0.0, 0.0); }
  Vec3 moon() const { return Vec3(1.0 - mu_, 0.0, 0.0); }
  // Modified Jacobi value with the current thrust vector.
  double jacobi(const State& y) const {
    const Vec3 r = y.head<3>();
    return 2.0 * omega(mu_, r) + 2.0 * a_.dot(r) - y.segment<3>(3).squaredNorm();
  }

  static double omega(double mu, const Vec3& r) {
    const double r1 = (r - Vec3(-mu, 0, 0)).norm(), r2 = (r - Vec3(1 - mu, 0, 0)).norm();
    return 0.5 * (r.x() * r.x() + r.y() * r.y()) + (1 - mu) / r1 + mu / r2;
  }
  static Vec3 grad_omega(double mu, const Vec3& r) {
    const Vec3 d1 = r - Vec3(-mu, 0, 0), d2 = r - Vec3(1 - mu, 0, 0);
    const double r1 = d1.norm(), r2 = d2.norm();
    const double k1 = (1 - mu) / (r1 * r1 * r1), k2 = mu / (r2 * r2 * r2);
    return Vec3(r.x(), r.y(), 0.0) - k1 * d1 - k2 * d2;
  }
  static Eigen::Matrix3d hessian_omega(double mu, const Vec3& r) {
    const Vec3 d1 = r - Vec3(-mu, 0, 0), d2 = r - Vec3(1 - mu, 0, 0);
    const double r1 = d1.norm(), r2 = d2.norm();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    h(0, 0) = h(1, 1) = 1.0;
    for (const auto& [d, k, rr] : {std::tuple{d1, 1 - mu, r1}, std::tuple{d2, mu, r2}}) {
      const double r3 = rr * rr * rr, r5 = r3 * rr * rr;
      h += k * (3.0 * d * d.transpose() / r5 - Eigen::Matrix3d::Identity() / r3);
    }
    return h;
  }

 private:
  double mu_;
  double a_lt_ = 0.0, alpha_ = 0.0, beta_ = 0.0;
  Vec3 a_ = Vec3::Zero();
};

}  // namespace perilune::models
