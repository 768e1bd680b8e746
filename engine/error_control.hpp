#pragma once
// How an adaptive step's local error estimate e (one vector per attempt) is scaled into the
// norm that accepts (<= 1) or rejects the step.
//
// - kMixed (default): err = max_i |e_i| / (tol (1 + |y_i|)), Boost.Odeint's default with
//   equal absolute and relative tolerance, so step counts compare with its
//   runge_kutta_fehlberg78 at the same tolerance.
// - kStateRelative: the error of each block of the state relative to that block's magnitude,
//   err = max_i |e_i| / max(tol |y_block(i)|, atol), with the blocks y[0, K) and y[K, 2K) of a
//   second-order system (K = kSecondOrderDim: position and velocity vectors) and every later
//   component its own block. This is an integrator's "error relative to the state" (STK
//   Astrogator's setting, which the impulsive station-keeping study flies with tol = atol =
//   1e-13): the scale follows |r| and |v| rather than each coordinate, so a coordinate that
//   passes through zero is not held to an absolute error. atol is the floor of the scale,
//   in the system's (normalized) units; 0 means none.
#include <algorithm>
#include <cmath>

#include "engine/ode_types.hpp"

namespace perilune::engine {

enum class ErrorNorm { kMixed, kStateRelative };

struct ErrorControl {
  double tolerance = 1e-10;
  double absolute = 0.0;  // kStateRelative: floor of the scale
  ErrorNorm norm = ErrorNorm::kMixed;
};

// The norm of error estimate `e` for a step from state `y` (K: the second-order block size).
template <int N, int K>
double scaled_error_norm(const Vec<N>& e, const Vec<N>& y, const ErrorControl& ec) {
  double norm = 0.0;
  if (ec.norm == ErrorNorm::kMixed) {
    for (int i = 0; i < N; ++i) norm = std::max(norm, std::abs(e[i]) / (ec.tolerance * (1.0 + std::abs(y[i]))));
    return norm;
  }
  int i = 0;
  if constexpr (K > 0) {
    for (int b = 0; b < 2; ++b, i += K) {
      const double scale = std::max(ec.tolerance * y.template segment<K>(i).norm(), ec.absolute);
      norm = std::max(norm, e.template segment<K>(i).template lpNorm<Eigen::Infinity>() / scale);
    }
  }
  for (; i < N; ++i) norm = std::max(norm, std::abs(e[i]) / std::max(ec.tolerance * std::abs(y[i]), ec.absolute));
  return norm;
}

}  // namespace perilune::engine
