#pragma once
// Fixed-step Stormer-Cowell / Adams predictor-corrector (PECE) for second-order systems:
// the multistep family orbit determination has long used (Gauss-Jackson is its summed form)
// because it needs two force evaluations per step where a Runge-Kutta step needs 13.
//
//   positions  y[0, K):   y_{n+1} - 2 y_n + y_{n-1} = h^2 sum_j sigma_j  nabla^j a   (Stormer, Cowell)
//   the rest   y[K, N):   y_{n+1} - y_n            = h   sum_j gamma_j  nabla^j f   (Adams-Bashforth, -Moulton)
//
// with a = f[K, 2K) the accelerations and backward differences nabla^j over the last
// Order + 1 equally spaced points (predictor: at t_n; corrector: at t_{n+1} with the
// predicted derivative). The positions never pass through the velocity formula, so the
// velocity's truncation error does not feed the positions (the reason Stormer beats ABM on
// orbits). Coefficients are integrals of the Newton backward interpolant,
//   sigma_j = int_{-1}^{1} (1 - |s|) B_j(s) ds,  gamma_j = int_0^1 B_j(s) ds,
//   B_j(s) = s (s + 1) ... (s + j - 1) / j!  (predictor),  B_j(s - 1) (corrector),
// computed once by Gauss-Legendre quadrature (exact: polynomials of degree <= Order), and
// turned into weights on the stored derivatives.
//
// Fixed step: the accuracy of multistep steps is set by the step (the caller's initial step,
// see docs/performance.md), not by the tolerance. Start-up and every step whose size differs
// from the fixed one (the last step to t_end, the re-step to an event) are Runge-Kutta-
// Fehlberg 7(8) steps under the tolerance; reset() (start, after every event) drops the
// history, so no formula ever differences across a discontinuity of the right-hand side.
// Order + 1 start-up steps follow each reset. While the system reports a right-hand side
// that is not smooth (rhs_smooth() false: a steering law at work) every step is an adaptive
// RKF7(8) step, exactly as with the default method.
#include <array>
#include <cmath>
#include <concepts>
#include <limits>

#include "engine/embedded_rk.hpp"
#include "engine/gauss_legendre.hpp"
#include "engine/ode_types.hpp"
#include "engine/rk_tableaus.hpp"

namespace perilune::engine {

// Weights of the predictor and corrector in ordinate form (on f_n, f_{n-1}, ... or
// f_{n+1}, f_n, ...), for `order` backward differences.
struct StormerCowellWeights {
  static constexpr int kMaxOrder = 16;
  std::array<double, kMaxOrder + 1> stormer_p{}, stormer_c{}, adams_p{}, adams_c{};
  // The difference-form coefficients, exposed for the tests (sigma, sigma*, gamma, gamma*).
  std::array<double, kMaxOrder + 1> sigma{}, sigma_star{}, gamma{}, gamma_star{};
  explicit StormerCowellWeights(int order);
};

inline StormerCowellWeights::StormerCowellWeights(int order) {
  // 12-point Gauss-Legendre on [-1, 1] (exact to degree 23).
  constexpr int kQ = 12;
  const GaussLegendre<kQ> rule;
  const std::array<double, kQ>&x = rule.x, &w = rule.w;
  auto newton_basis = [](int j, double s) {  // s (s + 1) ... (s + j - 1) / j!
    double p = 1.0;
    for (int m = 1; m <= j; ++m) p *= (s + m - 1.0) / m;
    return p;
  };
  // int_lo^hi g(s) ds by the rule mapped onto [lo, hi].
  auto integrate = [&](double lo, double hi, auto g) {
    double sum = 0.0;
    for (int i = 0; i < kQ; ++i) sum += w[i] * g(0.5 * (hi - lo) * x[i] + 0.5 * (hi + lo));
    return 0.5 * (hi - lo) * sum;
  };
  for (int j = 0; j <= order; ++j) {
    auto tent = [&](double shift) {
      auto g = [&](double s) { return (1.0 - std::abs(s)) * newton_basis(j, s + shift); };
      return integrate(-1.0, 0.0, g) + integrate(0.0, 1.0, g);  // the kink at 0 between rules
    };
    sigma[j] = tent(0.0);
    sigma_star[j] = tent(-1.0);
    gamma[j] = integrate(0.0, 1.0, [&](double s) { return newton_basis(j, s); });
    gamma_star[j] = integrate(0.0, 1.0, [&](double s) { return newton_basis(j, s - 1.0); });
  }
  // nabla^j f_0 = sum_i (-1)^i C(j, i) f_i  ->  ordinate weight of f_i = sum_{j >= i} coef_j (-1)^i C(j, i).
  for (int i = 0; i <= order; ++i) {
    for (int j = i; j <= order; ++j) {
      double binom = 1.0;
      for (int m = 1; m <= i; ++m) binom *= static_cast<double>(j - m + 1) / m;
      const double sgn = (i % 2 == 0) ? binom : -binom;
      stormer_p[i] += sigma[j] * sgn;
      stormer_c[i] += sigma_star[j] * sgn;
      adams_p[i] += gamma[j] * sgn;
      adams_c[i] += gamma_star[j] * sgn;
    }
  }
}

template <OdeSystem System, int Order = 10, bool Correct = true>
class StormerCowell {
  static_assert(Order >= 1 && Order <= StormerCowellWeights::kMaxOrder, "order out of range");
  static_assert(System::kSecondOrderDim > 0, "Stormer-Cowell needs a second-order system");

 public:
  static constexpr int N = System::kDim;
  static constexpr int K = System::kSecondOrderDim;
  static constexpr int kHistory = Order + 1;
  using State = Vec<N>;

  int last_evals() const { return last_evals_; }
  void reset() { count_ = 0; }

  double attempt(System& sys, double t, const State& y, const State& f0, double h, const ErrorControl& ec, State& y1) {
    last_h_ = h;
    if (!rhs_smooth(sys)) {  // adaptive one-step steps until the system is smooth again
      count_ = 0;
      mode_ = Mode::kAdaptive;
      return one_step(sys, t, y, f0, h, ec, y1);
    }
    if (h_fixed_ == 0.0) h_fixed_ = h;  // the caller's initial step is the fixed step
    // Exactly the fixed step: the propagator passes its step unchanged, while a re-step to an
    // event (which comes after on_accept has already advanced the history) differs in its
    // last bits and must not reuse that history.
    const bool on_grid = h == h_fixed_;
    if (count_ > 0 && !on_grid) count_ = 0;  // another step size: the history no longer fits
    if (count_ == 0) {
      head_ = 0;
      f_[0] = f0;
      count_ = 1;
      have_previous_ = false;
    }
    y_n_ = y;
    if (count_ < kHistory || !have_previous_ || !on_grid) {
      mode_ = Mode::kStartup;
      return one_step(sys, t, y, f0, h, ec, y1);
    }
    mode_ = Mode::kMultistep;
    // Predict.
    const double h2 = h * h;
    State yp;
    yp.template head<K>() = 2.0 * y.template head<K>() - y_prev_.template head<K>();
    yp.template tail<N - K>() = y.template tail<N - K>();
    for (int i = 0; i < kHistory; ++i) {
      yp.template head<K>().noalias() += (h2 * w_.stormer_p[i]) * f_[idx(i)].template segment<K>(K);
      yp.template tail<N - K>().noalias() += (h * w_.adams_p[i]) * f_[idx(i)].template tail<N - K>();
    }
    if constexpr (!Correct) {  // PE: the caller's evaluation at the prediction is the next f
      y1 = yp;
      last_evals_ = 0;
      return y1.allFinite() ? 0.0 : std::numeric_limits<double>::infinity();
    }
    // Evaluate, correct.
    sys.derivative(t + h, yp, fp_);
    last_evals_ = 1;
    y1.template head<K>() = 2.0 * y.template head<K>() - y_prev_.template head<K>() +
                            (h2 * w_.stormer_c[0]) * fp_.template segment<K>(K);
    y1.template tail<N - K>() = y.template tail<N - K>() + (h * w_.adams_c[0]) * fp_.template tail<N - K>();
    for (int i = 1; i < kHistory; ++i) {
      y1.template head<K>().noalias() += (h2 * w_.stormer_c[i]) * f_[idx(i - 1)].template segment<K>(K);
      y1.template tail<N - K>().noalias() += (h * w_.adams_c[i]) * f_[idx(i - 1)].template tail<N - K>();
    }
    if (!y1.allFinite()) return std::numeric_limits<double>::infinity();
    return 0.0;
  }

  // Multistep and start-up steps: back to the fixed step (1 when already on it); adaptive
  // steps and failed start-up steps: the Runge-Kutta controller.
  double step_factor(double err) const {
    if (!std::isfinite(err)) return 0.2;
    if (mode_ == Mode::kAdaptive || err > 1.0) return rk_.step_factor(err);
    return h_fixed_ / last_h_;
  }

  void on_accept(double /*t1*/, double h, const State& /*f0*/, const State& f1) {
    if (mode_ == Mode::kAdaptive) return;
    // h arrives as t1 - t, which differs from the step in its last bits.
    if (std::abs(h - h_fixed_) > 1e-9 * std::abs(h_fixed_)) {  // off the grid: nothing to continue from
      count_ = 0;
      return;
    }
    head_ = (head_ + kHistory - 1) % kHistory;
    f_[head_] = f1;
    count_ = std::min(count_ + 1, kHistory);
    y_prev_ = y_n_;
    have_previous_ = true;
  }

 private:
  enum class Mode { kStartup, kMultistep, kAdaptive };

  // History slot of f_{n-i} (i = 0: the newest).
  int idx(int i) const { return (head_ + i) % kHistory; }

  // A system may declare its right-hand side unfit for differencing in its current mode
  // (bool rhs_smooth() const); the lunar dynamics do while a feedback law steers the
  // thrust, whose direction can swing within seconds.
  static bool rhs_smooth(const System& sys) {
    if constexpr (requires { { sys.rhs_smooth() } -> std::convertible_to<bool>; }) {
      return sys.rhs_smooth();
    } else {
      return true;
    }
  }

  double one_step(System& sys, double t, const State& y, const State& f0, double h, const ErrorControl& ec, State& y1) {
    last_evals_ = rk_.last_evals();
    return rk_.attempt(sys, t, y, f0, h, ec, y1);
  }

  inline static const StormerCowellWeights w_{Order};
  EmbeddedRk<Rkf78Tableau, System> rk_;
  std::array<State, kHistory> f_{};
  int head_ = 0;
  int count_ = 0;
  double h_fixed_ = 0.0, last_h_ = 1.0;
  State y_n_, y_prev_, fp_;
  bool have_previous_ = false;
  Mode mode_ = Mode::kStartup;
  int last_evals_ = 0;
};

}  // namespace perilune::engine
