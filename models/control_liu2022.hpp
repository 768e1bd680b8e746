#pragma once
// Feedback control law of Liu, Xu, Li & Li (Aerospace 9(6):305, 2022) for keeping
// (a, e, i) near their targets with a low-thrust engine (reference section 2).
//
// With Delta_k = target_k - current_k, the thrust direction maximizes
//   F = W_a (da/dt) Delta_a + W_e (de/dt) Delta_e + W_i (di/dt) Delta_i
// over unit directions; Gauss's equations make F linear in the (U, N, W) components
// (velocity, in-plane normal, orbit normal), so the optimum is the unit vector along
//   c_U = W_a Da 2 sqrt(p)/(n sqrt(1-e^2)) + W_e De 2 sqrt(1-e^2)(cos f + e)/(n a sqrt(p))
//   c_N = -W_e De (1-e^2) sin E / (n a sqrt(p))
//   c_W = W_i Di r cos u / (n a^2 sqrt(1-e^2))
// with p = 1 + 2 e cos f + e^2 (the study's notation), u = argp + f.
// Units: a in km, i in radians, time in seconds; the weights carry the inverse units
// squared (default W_k = 1/delta_start_k^2 makes each term dimensionless per tolerance).
//
// Switching (Algorithm 1, component-wise hysteresis): the engine is commanded ON when any
// |Delta_k| > delta_start_k and OFF only when every |Delta_k| < delta_stop_k. The two
// switching functions are 1 - max_k |Delta_k|/delta_start_k (while OFF) and
// max_k |Delta_k|/delta_stop_k - 1 (while ON).
#include <Eigen/Dense>

#include "models/orbital_elements.hpp"

namespace perilune::models {

struct ElementTriple {
  double a_km = 0.0;
  double e = 0.0;
  double i_rad = 0.0;
};

struct Liu2022Law {
  ElementTriple target;
  ElementTriple start_tol{3.0, 0.0015, 0.5 * 3.14159265358979323846 / 180.0};
  ElementTriple stop_tol{1.0, 0.0005, 0.1 * 3.14159265358979323846 / 180.0};
  ElementTriple weights{1.0 / 9.0, 1.0 / (0.0015 * 0.0015),
                        1.0 / ((0.5 * 3.14159265358979323846 / 180.0) *
                               (0.5 * 3.14159265358979323846 / 180.0))};

  // Coefficients (c_U, c_N, c_W) of F; zero vector when all deviations vanish.
  Eigen::Vector3d gradient_unw(const OsculatingDetail& osc) const;

  // The same from the shape (a, e, i, n, radius of osc) and the three trigonometric values
  // the formulas use: cos f, sin E, cos u.
  Eigen::Vector3d gradient_unw(const OsculatingDetail& shape, double cos_f, double sin_E, double cos_u) const;

  // Unit thrust direction in the frame of (r, v); zero if F has no gradient.
  Eigen::Vector3d direction(const OsculatingDetail& osc, const Eigen::Vector3d& r,
                            const Eigen::Vector3d& v) const;

  // The direction straight from r, v (lunar equator of epoch, km, km/s) and mu, without the
  // angles: e cos f = e.r / r, e sin f = h.(e x r) / (h r), sin E = sqrt(1 - e^2) sin f /
  // (1 + e cos f), cos u = n.r / r with n the node vector (the conventions of
  // cartesian_to_osculating at e -> 0 and i -> 0). Equal to direction() to ~1e-15 but not to
  // the bit: the fixed-step methods use it (through direction_from_shape, on the shape the
  // dynamics keep), RKF7(8)'s force evaluations keep direction().
  Eigen::Vector3d direction_from_state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu) const;
  // The same from the shape of (r, v) already converted (cartesian_to_shape_with_vectors or its
  // estimate route).
  Eigen::Vector3d direction_from_shape(const ShapeWithVectors& sv, const Eigen::Vector3d& r, const Eigen::Vector3d& v) const;

  // The study's angle form: yaw alpha and pitch beta with
  // T = |T| (cos a cos b e_U + sin a cos b e_N + sin b e_W).
  void optimal_angles(const OsculatingDetail& osc, double& alpha, double& beta) const;

  // max_k |Delta_k| / tol_k for the given tolerance set.
  double deviation_ratio(const OsculatingDetail& osc, const ElementTriple& tol) const;

  // F for an arbitrary unit direction given in (U, N, W) components.
  double objective(const OsculatingDetail& osc, const Eigen::Vector3d& unw) const;
};

// (U, N, W) unit vectors for a state: e_U = v/|v|, e_W = r x v/|r x v|, e_N = e_W x e_U.
Eigen::Matrix3d unw_basis(const Eigen::Vector3d& r, const Eigen::Vector3d& v);

}  // namespace perilune::models
