#pragma once
// One attempted step of an explicit embedded Runge-Kutta pair on an OdeSystem.
//
// The stepper knows the tableau and the state's size, nothing about the system's meaning
// (Boost.Odeint's split). The error norm is Odeint's default so step counts can be compared
// with runge_kutta_fehlberg78 at equal tolerance: err = max_i |e_i| / (tol (1 + |y_i|));
// error relative to the state is the other choice (engine/error_control.hpp).
#include <algorithm>
#include <array>
#include <cmath>

#include "engine/error_control.hpp"
#include "engine/ode_types.hpp"

namespace perilune::engine {

template <class Tableau, OdeSystem System>
class EmbeddedRk {
 public:
  static constexpr int N = System::kDim;
  static constexpr int kStages = Tableau::kStages;
  static constexpr int kOrder = Tableau::kOrder;
  using State = Vec<N>;

  // Force evaluations one attempt costs (the first stage is the caller's f0).
  static constexpr int kEvalsPerAttempt = kStages - 1;
  int last_evals() const { return kEvalsPerAttempt; }
  // One-step methods keep no history: the propagator's restart and acceptance hooks are no-ops.
  void reset() {}
  void on_accept(double /*t1*/, double /*h*/, const State& /*f0*/, const State& /*f1*/) {}

  // Attempts (t, y) -> (t + h, y1) given f0 = f(t, y). Returns the scaled error norm
  // (<= 1 accepts) and leaves y1. Allocation-free: the stage vectors live in the object.
  double attempt(System& sys, double t, const State& y, const State& f0, double h, const ErrorControl& ec,
                 State& y1) {
    k_[0] = f0;
    for (int s = 1; s < kStages; ++s) {
      tmp_ = y;
      for (int j = 0; j < s; ++j) {
        const double aij = Tableau::a[s][j];
        if (aij != 0.0) tmp_.noalias() += (h * aij) * k_[j];
      }
      sys.derivative(t + Tableau::c[s] * h, tmp_, k_[s]);
    }
    y1 = y;
    err_.setZero();
    for (int s = 0; s < kStages; ++s) {
      if (Tableau::b[s] != 0.0) y1.noalias() += (h * Tableau::b[s]) * k_[s];
      if (Tableau::e[s] != 0.0) err_.noalias() += (h * Tableau::e[s]) * k_[s];
    }
    const double norm = scaled_error_norm<N, System::kSecondOrderDim>(err_, y, ec);
    if (!std::isfinite(norm) || !y1.allFinite()) return std::numeric_limits<double>::infinity();
    return norm;
  }

  // Step-size factor after an attempt with error norm err: Odeint's default step adjuster
  // (shrink by max(0.9 err^(-1/(q-1)), 0.2) with q the embedded order; grow by
  // 0.9 err^(-1/p), at most 5x, only when err < 0.5), so step sequences match Odeint's.
  static double step_factor(double err) {
    if (!std::isfinite(err)) return 0.2;
    if (err > 1.0) return std::max(0.9 * std::pow(err, -1.0 / (Tableau::kErrorOrder - 1)), 0.2);
    if (err < 0.5) {
      const double floor = std::pow(5.0, -static_cast<double>(Tableau::kOrder));
      return 0.9 * std::pow(std::max(err, floor), -1.0 / Tableau::kOrder);
    }
    return 1.0;
  }

 private:
  std::array<State, kStages> k_;
  State tmp_, err_;
};

}  // namespace perilune::engine
