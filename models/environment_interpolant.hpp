#pragma once
// The environment (Earth, Sun, Earth's pole, the Moon's orientation) between exact lookups of
// LunarEnvironment on a fixed time grid, for the maintained fixed-step method (stormer_thrust:
// LunarDynamics::set_environment_interpolation), whose single force evaluation a step made the
// table lookup ~8 % of a step. RKF7(8), the reference, keeps the table at every stage.
//
// Formula: on t in [t_k, t_k+1), t_k = k kSpacing (TDB seconds since J2000), u = (t - t_k) /
// kSpacing, cubic Lagrange through the exact states at t_k-1 .. t_k+2 of every component
// (Earth and Sun positions, the pole, the nine elements of the ICRF-to-body matrix):
//   w_-1 = -u (u - 1) (u - 2) / 6,  w_0 = (u + 1)(u - 1)(u - 2) / 2,
//   w_1 = -(u + 1) u (u - 2) / 2,   w_2 = (u + 1) u (u - 1) / 6.
// At a node the weights are 0, 1, 0, 0 exactly, so the lookup's own bits. The value at t
// depends on t alone (the grid is absolute), never on which times were asked before: runs stay
// bit-identical across threads, MPI and resume.
//
// Accuracy: the cubic's error is at most (3/128) kSpacing^4 max |d4f/dt4| on the middle
// interval. The motions alone would give 4e-9 km (Earth relative to the Moon, 384,400 km turning
// at 2.66e-6 rad/s) and 1e-14 rad (the Moon's rotation); the Chebyshev table's own high-order
// terms (14 coefficients a half-day segment, fitted to 1e-3 km) set it instead. Measured
// against the lookup (tests/time_frames_ephemeris_test.cpp, EnvironmentInterpolantMatchesLookup):
// 3.3e-6 km (the Sun, 1e-17 of its distance; the Earth 7e-8 km) and 7.8e-12 rad. In the force
// model: third-body accelerations off by < 1e-17 km/s^2; the rotation moves a body-fixed point
// at 1,788 km by 14 um, the field by ~1e-14 km/s^2, 1/100 of the gravity surrogate's error.
#include <array>
#include <climits>

#include <Eigen/Dense>

#include "models/lunar_environment.hpp"

namespace perilune::models {

class EnvironmentInterpolant {
 public:
  static constexpr double kSpacing = 300.0;  // seconds between exact lookups

  explicit EnvironmentInterpolant(const LunarEnvironment& env) : env_(&env) {}

  // The interpolated state at TDB seconds t. Keeps the four nodes around the last interval
  // asked for (a forward step reuses three of them).
  EnvironmentState at(double t);

 private:
  using Packed = Eigen::Matrix<double, 18, 1>;  // Earth, Sun, pole, matrix (column-major)
  Packed node(long k) const;

  const LunarEnvironment* env_;
  long first_ = LONG_MIN;  // node_[j] holds t_(first_ + j)
  std::array<Packed, 4> node_{};
};

}  // namespace perilune::models
