#pragma once
// Shared vocabulary of the ODE engine: fixed-size state vectors and the system concept.
//
// A system is any type with
//   static constexpr int kDim;             // state dimension
//   static constexpr int kSecondOrderDim;  // y[0, k) has time derivative y[k, 2k) (0: none)
//   void derivative(double t, const Vec<kDim>& y, Vec<kDim>& dydt);
// kSecondOrderDim lets dense output use quintic Hermite interpolation on positions
// (value, first and second derivative at both ends) instead of cubic; nothing else in the
// engine depends on what the state means.
#include <Eigen/Dense>

#include <concepts>

namespace perilune::engine {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

template <class S>
concept OdeSystem = requires(S s, double t, const Vec<S::kDim>& y, Vec<S::kDim>& dy) {
  { S::kDim } -> std::convertible_to<int>;
  { S::kSecondOrderDim } -> std::convertible_to<int>;
  s.derivative(t, y, dy);
};

}  // namespace perilune::engine
