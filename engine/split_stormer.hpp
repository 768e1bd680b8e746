#pragma once
// Fixed-step explicit Stormer / Adams on the smooth forces, with a switched term (a steered
// thrust) integrated by quadrature along each step: a multistep method that keeps its
// history across thrust switches and shadow crossings.
//
// Split the derivative f = S + F: S smooth in time along the trajectory (gravity, third
// bodies: functions of position and time only), F switched (the thrust and the mass rate:
// they jump at located events and can swing quickly between them). With s the time in steps
// from the last grid point t_n and theta in [0, 1] the position in the step,
//   y(t_n + theta h) = y_n + theta (y_n - y_{n-1})
//                      + h^2 [ theta int_{-1}^0 (1 + s) a ds + int_0^theta (theta - s) a ds ]
//   v(t_n + theta h) = v_n + h int_0^theta a ds                (also the mass, with its rate)
// (Taylor's theorem with the integral remainder; theta = 1 is Stormer's and Adams' step).
// The S part of a is the Newton backward interpolant through the last Order + 1 grid values
// S_n, ..., S_{n-Order} (explicit, order Order: engine/stormer_cowell.hpp with Correct =
// false); the F part is integrated by 3-point Gauss-Radau quadrature (the step's start and
// two interior nodes) of F evaluated at states predicted along the step, a step (or a part of one) split in halves while F turns
// by more than kMaxTurn between nodes or changes its size by more than kMaxGrowth (a
// steering law's fast swing, a penumbra), down to 1/64 of a step. F costs a fraction of a
// force evaluation (no field), so this adds no force evaluations.
//
// Why the history survives a thrust switch: S depends only on the position and time, and
// the position is C^1 across a switch (its second derivative jumps by the thrust, |F| ~
// 1e-4 of the central term), so S(t) is smooth to high order through the event; only F
// jumps, and F never enters the differenced history. An event inside a step is reached by
// a step to theta < 1 (the same formulas), the mode changes there, and the rest of the step
// continues from the same grid point with the new F (after_event). A state reset (an
// impulsive burn) makes S(t) non-smooth: the history is dropped and rebuilt by Order + 1
// Runge-Kutta-Fehlberg 7(8) start-up steps of the fixed size, as at the start.
//
// Accuracy: the S part's truncation error is that of the explicit order-Order method at the
// fixed step (bench/integrator_bench), while the step resolves S's fastest content; where it
// does so only coarsely (the lunar field's top degrees, a ~40 s scale, at 15-20 s steps) a
// lower order is the more accurate, the extrapolation amplifying what it cannot resolve by
// its Lebesgue constant, ~2^Order (docs/validation.md, "The order of stormer_thrust"); the F part's quadrature error is below 1e-7 of |F| h
// per step on smooth arcs (degree-4 rule, F turning ~5e-3 rad per node spacing); the
// predicted states at the nodes carry the S extrapolation's error and hold F constant over
// the partial step, which moves F by ~1e-9 of itself (it depends on osculating elements).
// Measured against RKF7(8) at 1e-10 on the maintained presets: docs/validation.md.
//
// System contract beyond OdeSystem:
//   void switched_derivative(double t, const Vec<N>& y, Vec<N>& fs);  // F alone, in f's units
//   bool switched_active() const;   // optional: false when F vanishes in the current mode
// and the modes that change F change only at events.
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <vector>

#include "engine/dense_output.hpp"
#include "engine/embedded_rk.hpp"
#include "engine/gauss_legendre.hpp"
#include "engine/ode_types.hpp"
#include "engine/rk_tableaus.hpp"

namespace perilune::engine {

template <class S>
concept SwitchedSystem = OdeSystem<S> && requires(S s, double t, const Vec<S::kDim>& y, Vec<S::kDim>& fs) {
  s.switched_derivative(t, y, fs);
};

// Ordinate weights of the generalized Stormer and Adams formulas at theta (the S part):
//   position: sum_i pos[i] S_{n-i}  =  theta int_{-1}^0 (1 + s) P(s) ds + int_0^theta (theta - s) P(s) ds
//   velocity: sum_i vel[i] S_{n-i}  =  int_0^theta P(s) ds
// with P the backward interpolant; pos(1) and vel(1) are StormerCowellWeights' stormer_p and
// adams_p (tested).
template <int Order>
struct GeneralizedStormerWeights {
  static constexpr int kHistory = Order + 1;
  std::array<double, kHistory> pos{}, vel{};

  GeneralizedStormerWeights() = default;
  explicit GeneralizedStormerWeights(double theta) {
    const Basis& b = basis();
    std::array<double, kHistory> cp{}, cv{};
    // int_0^theta by the rule mapped onto [0, theta] (exact: degree <= Order + 1 < 2 kQ).
    for (int q = 0; q < Basis::kQ; ++q) {
      const double s = 0.5 * theta * (b.x[q] + 1.0), w = 0.5 * theta * b.w[q];
      double p = 1.0;  // B_j(s) = s (s + 1) ... (s + j - 1) / j!, built up in j
      for (int j = 0; j < kHistory; ++j) {
        if (j > 0) p *= (s + j - 1.0) / j;
        cp[j] += w * (theta - s) * p;
        cv[j] += w * p;
      }
    }
    for (int j = 0; j < kHistory; ++j) cp[j] += theta * b.past[j];
    // nabla^j S_n = sum_i (-1)^i C(j, i) S_{n-i}.
    for (int i = 0; i < kHistory; ++i) {
      for (int j = i; j < kHistory; ++j) {
        const double c = (i % 2 == 0 ? 1.0 : -1.0) * b.binom[j][i];
        pos[i] += cp[j] * c;
        vel[i] += cv[j] * c;
      }
    }
  }

 private:
  struct Basis {
    static constexpr int kQ = 12;  // Gauss-Legendre on [-1, 1]
    std::array<double, kQ> x{}, w{};
    std::array<double, kHistory> past{};  // int_{-1}^0 (1 + s) B_j(s) ds
    std::array<std::array<double, kHistory>, kHistory> binom{};
    Basis() {
      const GaussLegendre<kQ> rule;
      x = rule.x;
      w = rule.w;
      for (int q = 0; q < kQ; ++q) {
        const double s = 0.5 * (x[q] - 1.0);  // [-1, 0]
        double p = 1.0;
        for (int j = 0; j < kHistory; ++j) {
          if (j > 0) p *= (s + j - 1.0) / j;
          past[j] += 0.5 * w[q] * (1.0 + s) * p;
        }
      }
      for (int j = 0; j < kHistory; ++j) {
        binom[j][0] = 1.0;
        for (int i = 1; i <= j; ++i) binom[j][i] = binom[j][i - 1] * (j - i + 1) / i;
      }
    }
  };
  static const Basis& basis() {
    static const Basis b;
    return b;
  }
};

template <SwitchedSystem System, int Order = 10>
class SplitStormer {
  static_assert(System::kSecondOrderDim > 0, "Stormer needs a second-order system");

 public:
  static constexpr int N = System::kDim;
  static constexpr int K = System::kSecondOrderDim;
  static constexpr int kHistory = Order + 1;
  // rad between adjacent quadrature nodes. The rule's relative error on a direction turning at
  // a steady rate is 1.4e-7 (int F) and 3.6e-6 (int s F) at 0.2 rad, 1.1e-6 and 1.8e-5 at 0.3:
  // with |F| ~ 1e-4 of gravity, micrometres a swing. 0.3 halves the splits on the maintained
  // orbits (where the liu2022 direction swings, it turns by more than 0.2 rad between nodes 5-10 s
  // apart) and holds the steered-swing test (tests/split_stormer_test.cpp: 2.1e-9 against 1.8e-9
  // at 0.2, bound 5e-9).
  static constexpr double kMaxTurn = 0.3;
  static constexpr double kMaxGrowth = 0.05;   // relative change of |F| between nodes
  static constexpr int kMaxSplitDepth = 6;     // pieces down to 1/64 of a step
  using State = Vec<N>;
  using Weights = GeneralizedStormerWeights<Order>;

  int last_evals() const { return last_evals_; }

  // Start, or a state reset: the history is rebuilt by start-up steps.
  void reset() { count_ = 0; }

  // In multistep mode every step ends on the next grid point.
  double preferred_step(double /*t*/, double h) const { return ready() ? (1.0 - theta_) * h_fixed_ : h; }

  double attempt(System& sys, double t, const State& y, const State& f0, double h, const ErrorControl& ec, State& y1) {
    sys_ = &sys;
    last_h_ = h;
    if (h_fixed_ == 0.0) h_fixed_ = h;
    const double theta_a = theta_, theta_b = theta_a + h / h_fixed_;
    const bool in_place = std::abs(t - (t_n_ + theta_a * h_fixed_)) <= 1e-9 * std::abs(h_fixed_);
    if (ready() && (!in_place || theta_b > 1.0 + 1e-9)) count_ = 0;  // off the grid: start again
    if (!ready()) {
      if (count_ == 0) {
        head_ = 0;
        sys.switched_derivative(t, y, fs_);
        hist_[0] = f0 - fs_;
        count_ = 1;
        have_previous_ = false;
      }
      mode_ = Mode::kStartup;
      t_try_ = t;
      y_try0_ = y;
      last_evals_ = rk_.last_evals();
      const double err = rk_.attempt(sys, t, y, f0, h, ec, y1);
      y_try1_ = y1;
      return err;
    }
    mode_ = Mode::kMultistep;
    last_evals_ = 0;
    theta_try_ = std::abs(theta_b - 1.0) <= 1e-9 ? 1.0 : theta_b;
    a0_try_ = a0_;
    a1_try_ = a1_;
    const Weights& w = theta_try_ == 1.0 ? unit_weights() : (partial_ = Weights(theta_try_));
    if (switched_active(sys)) {
      if (!fs_known_) {
        sys.switched_derivative(t, y, fs_);
        fs_known_ = true;
      }
      integrate_step(sys, theta_a, theta_try_, w, y1);
    } else {
      state_at(theta_try_, w, a0_try_, a1_try_, y1);
    }
    y_try1_ = y1;
    return y1.allFinite() ? 0.0 : std::numeric_limits<double>::infinity();
  }

  // Multistep and accepted start-up steps: back to the fixed step; a failed start-up step or
  // a non-finite multistep result: the Runge-Kutta controller (from a fresh start).
  double step_factor(double err) {
    if (!std::isfinite(err) || err > 1.0) {
      if (mode_ == Mode::kMultistep) count_ = 0;
      return rk_.step_factor(std::isfinite(err) ? err : std::numeric_limits<double>::infinity());
    }
    return h_fixed_ / last_h_;
  }

  void on_accept(double t1, double h, const State& f0, const State& f1) {
    if (mode_ == Mode::kStartup) {
      if (std::abs(h - h_fixed_) > 1e-9 * std::abs(h_fixed_)) {  // off the grid: nothing to continue from
        count_ = 0;
        return;
      }
      const HermiteSegment<N, K> seg{t_try_, t1, y_try0_, y_try1_, f0, f1};
      p1_ = State::Zero();
      if (switched_active(*sys_)) {  // int_0^1 s F ds over the start-up step, on its dense output
        State fs;
        for (int q = 1; q < 3; ++q) {  // the node at s = 0 carries no weight here
          const double s = kNode[q];
          sys_->switched_derivative(t_try_ + s * h, seg(t_try_ + s * h), fs);
          p1_ += (kNodeWeight[q] * s) * fs;
        }
      }
      push(t1, f1);
      y_prev_ = y_try0_;
      have_previous_ = true;
      return;
    }
    commit_try(t1, f1);
  }

  // After an event at (t, y) with derivative f (the new mode's): a mode change continues the
  // step from the same grid point; a state reset starts again.
  void after_event(double t, const State& y, const State& f, bool state_reset) {
    fs_known_ = false;
    if (state_reset || !ready() || mode_ != Mode::kMultistep) {
      count_ = 0;
      return;
    }
    const double theta_t = (t - t_n_) / h_fixed_;
    if (std::abs(theta_t - theta_) <= 1e-9) return;  // at the step's start: nothing flown
    if (std::abs(theta_t - theta_try_) > 1e-9 || (y - y_try1_).norm() > 0.0) {
      count_ = 0;
      return;
    }
    commit_try(t, f);
  }

 private:
  enum class Mode { kStartup, kMultistep };
  // 3-point Gauss-Radau on [0, 1] with the left end a node (exact to degree 4): F there is
  // the previous step's end value, so a step costs two evaluations of F at the interior nodes
  // and one at its end (integrate_step), which the force evaluation there reuses.
  static constexpr double kNode[3] = {0.0, (6.0 - 2.449489742783178) / 10.0, (6.0 + 2.449489742783178) / 10.0};
  static constexpr double kNodeWeight[3] = {1.0 / 9.0, (16.0 + 2.449489742783178) / 36.0, (16.0 - 2.449489742783178) / 36.0};

  bool ready() const { return count_ >= kHistory && have_previous_; }
  int idx(int i) const { return (head_ + i) % kHistory; }

  static bool switched_active(const System& sys) {
    if constexpr (requires { { sys.switched_active() } -> std::convertible_to<bool>; }) {
      return sys.switched_active();
    } else {
      return true;
    }
  }

  // Commits the multistep attempt in flight, which ended at t with derivative f: a whole step
  // moves the grid on; a partial one (to an event, to t_end) advances theta within the step.
  void commit_try(double t, const State& f) {
    if (theta_try_ == 1.0) {
      p1_ = a1_try_;
      y_prev_ = y_n_;
      push(t, f);
      return;
    }
    theta_ = theta_try_;
    a0_ = a0_try_;
    a1_ = a1_try_;
    fs_known_ = false;
  }

  // A new grid point t1 with full derivative f1 (the state is y_try1_): S_{n+1} = f1 - F.
  void push(double t1, const State& f1) {
    sys_->switched_derivative(t1, y_try1_, fs_);
    fs_known_ = true;
    head_ = (head_ + kHistory - 1) % kHistory;
    hist_[head_] = f1 - fs_;
    count_ = std::min(count_ + 1, kHistory);
    y_n_ = y_try1_;
    t_n_ = t1;
    theta_ = 0.0;
    a0_ = State::Zero();
    a1_ = State::Zero();
  }

  // The state at theta from the history, the previous step's int s F and the accumulated
  // integrals A0 = int_0^theta F ds, A1 = int_0^theta s F ds.
  void state_at(double theta, const Weights& w, const State& a0, const State& a1, State& y) const {
    const double h = h_fixed_, h2 = h * h;
    y.template head<K>() = y_n_.template head<K>() + theta * (y_n_.template head<K>() - y_prev_.template head<K>()) +
                           h2 * (theta * p1_.template segment<K>(K) + theta * a0.template segment<K>(K) -
                                 a1.template segment<K>(K));
    y.template tail<N - K>() = y_n_.template tail<N - K>() + h * a0.template tail<N - K>();
    for (int i = 0; i < kHistory; ++i) {
      const State& s = hist_[idx(i)];
      y.template head<K>().noalias() += (h2 * w.pos[i]) * s.template segment<K>(K);
      y.template tail<N - K>().noalias() += (h * w.vel[i]) * s.template tail<N - K>();
    }
  }

  // The switched part of the step [lo, hi] (from fs_) and the state y1 at hi (weights w_hi).
  // The unsplit rule first: F at its end, needed for the turn check after the last node, is
  // then taken at the step's end state itself, which the propagator's derivative there reuses
  // (the system keeps it), so a step without a split costs two evaluations of F besides that
  // one. A turn anywhere: the integrals start again, split (the end's F, from the unsplit end or
  // a prediction, only decides further splits).
  void integrate_step(System& sys, double lo, double hi, const Weights& w_hi, State& y1) {
    const int piece = lo == 0.0 && hi == 1.0 ? 0 : -1;
    const State a0_lo = a0_try_, a1_lo = a1_try_;
    Nodes n;
    nodes(sys, lo, hi, fs_, 0, piece, n);
    State f_hi;
    if (!turns(n.f[0], n.f[1]) && !turns(n.f[1], n.f[2])) {
      accumulate(lo, hi, n);
      state_at(hi, w_hi, a0_try_, a1_try_, y1);
      sys.switched_derivative(t_n_ + hi * h_fixed_, y1, f_hi);
      if (!turns(n.f[2], f_hi)) return;
      a0_try_ = a0_lo;
      a1_try_ = a1_lo;
    } else {
      State yq, a0, a1;
      predict(hi, lo, fs_, w_hi, yq, a0, a1);
      sys.switched_derivative(t_n_ + hi * h_fixed_, yq, f_hi);
    }
    integrate_switched(sys, lo, hi, fs_, f_hi, 0, piece, &n);
    state_at(hi, w_hi, a0_try_, a1_try_, y1);
  }

  // F at a piece's interior nodes, predicted from the integrals up to its start with F held at
  // f_lo (the start's) across the rest.
  struct Nodes {
    std::array<State, 3> f;
    std::array<double, 3> s;
  };
  void nodes(System& sys, double lo, double hi, const State& f_lo, int depth, int piece, Nodes& n) const {
    const double len = hi - lo;
    State yq, a0, a1;
    const DyadicWeights* table = piece >= 0 ? &dyadic_weights()[dyadic_index(depth, piece)] : nullptr;
    n.s[0] = lo;
    n.f[0] = f_lo;
    for (int q = 1; q < 3; ++q) {
      n.s[q] = lo + len * kNode[q];
      predict(n.s[q], lo, f_lo, table ? table->node[q - 1] : Weights(n.s[q]), yq, a0, a1);
      sys.switched_derivative(t_n_ + n.s[q] * h_fixed_, yq, n.f[q]);
    }
  }
  void accumulate(double lo, double hi, const Nodes& n) {
    const double len = hi - lo;
    for (int q = 0; q < 3; ++q) {
      a0_try_.noalias() += (len * kNodeWeight[q]) * n.f[q];
      a1_try_.noalias() += (len * kNodeWeight[q] * n.s[q]) * n.f[q];
    }
  }

  // Adds int F ds and int s F ds over [lo, hi] to a0_try_, a1_try_, F(lo) = f_lo known and
  // F(hi) ~ f_hi predicted (only to see a turn after the last node); `known`: the nodes, when
  // integrate_step has them already. Pieces are integrated left to right, so the prediction at
  // a node uses the integrals up to the piece's start and holds F at f_lo across the rest. A
  // piece of a whole step (piece >= 0: [piece, piece + 1] / 2^depth) takes its nodes' weights
  // from the dyadic table; a piece of a partial step (piece < 0) builds them.
  void integrate_switched(System& sys, double lo, double hi, const State& f_lo, const State& f_hi, int depth,
                          int piece, const Nodes* known = nullptr) {
    const double len = hi - lo;
    Nodes computed;
    if (!known) nodes(sys, lo, hi, f_lo, depth, piece, computed);
    const Nodes& n = known ? *known : computed;
    const std::array<State, 3>& fq = n.f;
    State yq, a0, a1;
    const DyadicWeights* table = piece >= 0 ? &dyadic_weights()[dyadic_index(depth, piece)] : nullptr;
    if (depth < kMaxSplitDepth &&
        (turns(fq[0], fq[1]) || turns(fq[1], fq[2]) || turns(fq[2], f_hi))) {
      const double mid = lo + 0.5 * len;
      const Weights built = table ? Weights() : Weights(mid);
      const Weights& w_mid = table ? table->mid : built;
      State f_mid;
      predict(mid, lo, f_lo, w_mid, yq, a0, a1);
      sys.switched_derivative(t_n_ + mid * h_fixed_, yq, f_mid);
      integrate_switched(sys, lo, mid, f_lo, f_mid, depth + 1, piece >= 0 ? 2 * piece : -1);
      // F at mid again, from the better prediction the left half now allows.
      predict(mid, mid, f_mid, w_mid, yq, a0, a1);
      sys.switched_derivative(t_n_ + mid * h_fixed_, yq, f_mid);
      integrate_switched(sys, mid, hi, f_mid, f_hi, depth + 1, piece >= 0 ? 2 * piece + 1 : -1);
      return;
    }
    accumulate(lo, hi, n);
  }

  // The state at theta predicted from a0_try_, a1_try_ (integrated up to lo) with F held at
  // f_lo on [lo, theta].
  void predict(double theta, double lo, const State& f_lo, const Weights& w, State& y, State& a0, State& a1) const {
    a0 = a0_try_ + (theta - lo) * f_lo;
    a1 = a1_try_ + (0.5 * (theta * theta - lo * lo)) * f_lo;
    state_at(theta, w, a0, a1, y);
  }

  // Whether F turns or changes its size too much between two nodes for the rule.
  static bool turns(const State& a, const State& b) {
    const auto fa = a.template segment<K>(K), fb = b.template segment<K>(K);
    const double na = fa.norm(), nb = fb.norm();
    if (na == 0.0 && nb == 0.0) return false;
    if (std::abs(na - nb) > kMaxGrowth * std::max(na, nb)) return true;
    return fa.dot(fb) < std::cos(kMaxTurn) * na * nb;
  }

  static const Weights& unit_weights() {
    static const Weights w(1.0);
    return w;
  }
  // The weights at the two interior nodes and the midpoint of every piece a whole step can be
  // split into, [k, k + 1] / 2^d for d <= kMaxSplitDepth: built once (127 pieces, ~0.2 ms)
  // by the same expressions integrate_switched would evaluate (lo = k 2^-d and len = 2^-d are
  // exact), so the same bits. A split piece otherwise rebuilt three sets of weights (~0.4 us
  // each: 12 quadrature points x Order + 1 terms), most of a split's cost; at 20 s steps a
  // maintained orbit splits about one thrusting step in five (docs/performance.md).
  struct DyadicWeights {
    std::array<Weights, 2> node;  // at lo + len kNode[1], lo + len kNode[2]
    Weights mid;                  // at lo + len / 2
  };
  static constexpr int dyadic_index(int depth, int piece) { return (1 << depth) - 1 + piece; }
  static const std::vector<DyadicWeights>& dyadic_weights() {
    static const std::vector<DyadicWeights> table = [] {
      std::vector<DyadicWeights> t(static_cast<std::size_t>(dyadic_index(kMaxSplitDepth + 1, 0)));
      for (int d = 0; d <= kMaxSplitDepth; ++d) {
        for (int k = 0; k < (1 << d); ++k) {
          const double len = std::ldexp(1.0, -d), lo = k * len;
          DyadicWeights& w = t[static_cast<std::size_t>(dyadic_index(d, k))];
          for (int q = 1; q < 3; ++q) w.node[q - 1] = Weights(lo + len * kNode[q]);
          w.mid = Weights(lo + 0.5 * len);
        }
      }
      return t;
    }();
    return table;
  }

  EmbeddedRk<Rkf78Tableau, System> rk_;
  System* sys_ = nullptr;
  std::array<State, kHistory> hist_{};  // S_{n-i} at idx(i)
  int head_ = 0, count_ = 0;
  bool have_previous_ = false, fs_known_ = false;
  double h_fixed_ = 0.0, last_h_ = 1.0;
  double t_n_ = 0.0, theta_ = 0.0;  // the last grid point and how far into its step the state is
  State y_n_, y_prev_;              // grid states at t_n and t_n - h
  State p1_ = State::Zero();        // int_0^1 s F ds over the previous step
  State a0_ = State::Zero(), a1_ = State::Zero();  // int F ds, int s F ds over [0, theta_]
  State fs_;                        // F at the current state
  // The attempt in flight.
  Mode mode_ = Mode::kStartup;
  double t_try_ = 0.0, theta_try_ = 0.0;
  State y_try0_, y_try1_, a0_try_, a1_try_;
  Weights partial_;
  int last_evals_ = 0;
};

}  // namespace perilune::engine
