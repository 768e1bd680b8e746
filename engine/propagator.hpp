#pragma once
// Adaptive propagation with exact event location and step handlers (Orekit's split of
// propagator / event detector / step handler, on an Odeint-style stepper).
//
// Loop: attempt a step; on acceptance evaluate f at the end (it is the next step's first
// stage, so it costs nothing extra), build the dense segment, and ask every detector
// whether its switching function changed sign. The earliest root is located on the dense
// output to `event_time_tol` (no force evaluations), then the step is re-taken from its
// start to exactly that time so the state at the discontinuity carries the stepper's full
// accuracy, never the interpolant's. The detector acts (stop, change the system's mode, or
// reset the state: an impulsive burn) and the integration restarts there with a fresh
// derivative and no multistep history: nothing is carried across a discontinuity (a stepper
// whose history is smooth through mode changes says so with after_event:
// engine/split_stormer.hpp). Output and statistics read the dense segments; they never shorten steps.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "engine/dense_output.hpp"
#include "engine/embedded_rk.hpp"
#include "engine/root_finding.hpp"

namespace perilune::engine {

// kResetState: the propagation continues from the state EventDetector::reset_state returns
// (an instantaneous delta-V, a mass change), with the restart rules of any event.
enum class EventAction { kContinue, kStop, kResetState };

template <int N>
class EventDetector {
 public:
  virtual ~EventDetector() = default;
  // Switching function; an event is a sign change along the trajectory.
  virtual double g(double t, const Vec<N>& y) = 0;
  // Called at the located event with the exact state; may change the system's mode.
  virtual EventAction on_event(double t, const Vec<N>& y) = 0;
  // After on_event returned kResetState: the state to continue from (default: unchanged).
  virtual Vec<N> reset_state(double /*t*/, const Vec<N>& y) { return y; }
  // Longest interval between two evaluations of g inside a step (Orekit's maxCheck): a sign
  // change and change back within a step shorter than this can be missed, a longer one cannot.
  virtual double max_check() const { return std::numeric_limits<double>::infinity(); }
  // A guard: g > 0 while the system's current mode holds, the event is g falling through
  // zero, and on_event switches to a mode whose g is positive again. A rise through zero is
  // then no event (only the stored sign follows it), and a guard found violated after another
  // detector's event (a dip between two step ends that the scan could not see) fires at once.
  // Without this, a missed dip would leave the stored sign opposite to the mode, and every
  // later crossing would switch the wrong way (seen: a hysteresis law chattering 10^5 times).
  virtual bool is_guard() const { return false; }
};

template <int N, int K>
class StepHandler {
 public:
  virtual ~StepHandler() = default;
  virtual void on_step(const HermiteSegment<N, K>& segment) = 0;
};

struct PropagatorSettings {
  double tolerance = 1e-10;
  ErrorNorm error_norm = ErrorNorm::kMixed;  // engine/error_control.hpp
  double absolute_tolerance = 0.0;           // kStateRelative: floor of the error scale
  double initial_step = 1e-2;
  double max_step = std::numeric_limits<double>::infinity();
  double event_time_tol = 1e-6;
  long max_steps = 50'000'000;
  // Checked every step: when it becomes true the run ends with kCancelled (for SIGINT).
  const std::atomic<bool>* cancel = nullptr;
};

enum class PropagationStatus { kReachedEnd, kStoppedByEvent, kFailed, kCancelled };

struct PropagationStats {
  long n_steps = 0;
  long n_rejected = 0;
  long n_evals = 0;
  long n_events = 0;
  long n_resets = 0;  // events that reset the state
};

template <int N>
struct PropagationOutcome {
  PropagationStatus status = PropagationStatus::kReachedEnd;
  int stopped_by = -1;  // index of the detector that stopped it (kStoppedByEvent)
  double t = 0.0;
  Vec<N> y;
  PropagationStats stats;
  std::string message;
};

// Stepper concept: attempt(sys, t, y, f0, h, error_control, y1) -> error norm (<= 1 accepts),
// step_factor(err), last_evals(), reset() (history invalid: start, after every event) and
// on_accept(t1, h, f0, f1). EmbeddedRk<Tableau> is one; AdamsStepper a multistep one.
template <class Tableau, OdeSystem System>
struct DefaultStepper {
  using type = EmbeddedRk<Tableau, System>;
};

template <class Tableau, OdeSystem System, class Stepper = typename DefaultStepper<Tableau, System>::type>
class Propagator {
 public:
  static constexpr int N = System::kDim;
  static constexpr int K = System::kSecondOrderDim;
  using State = Vec<N>;
  using Detector = EventDetector<N>;
  using Handler = StepHandler<N, K>;

  explicit Propagator(PropagatorSettings s) : settings_(s) {}

  // The loop: attempt a step, scan the detectors over its Hermite segment, accept it or re-take
  // it to the earliest event, act on the event (stop, reset, mode change) and go on. One
  // member function per part below; all state between them is in the members (signs_, g_*).
  PropagationOutcome<N> run(System& sys, double t0, const State& y0, double t_end,
                            std::span<Detector* const> detectors,
                            std::span<Handler* const> handlers) {
    PropagationOutcome<N> out;
    PropagationStats& st = out.stats;
    double t = t0;
    State y = y0, f0, y1, f1;
    auto eval = [&](double tt, const State& yy, State& ff) {
      sys.derivative(tt, yy, ff);
      ++st.n_evals;
    };
    eval(t, y, f0);
    stepper_.reset();
    start_detectors(detectors, t, y);

    double h = std::min(settings_.initial_step, settings_.max_step);
    const double dir = t_end >= t0 ? 1.0 : -1.0;
    h *= dir;
    HermiteSegment<N, K> seg;
    while (dir * (t_end - t) > 0.0) {
      if (settings_.cancel && settings_.cancel->load(std::memory_order_relaxed)) {
        out.status = PropagationStatus::kCancelled;
        out.t = t;
        out.y = y;
        return out;
      }
      if (st.n_steps >= settings_.max_steps) {
        return fail(out, t, y, "step limit reached (" + std::to_string(settings_.max_steps) +
                                   " steps) at t = " + std::to_string(t));
      }
      // A multistep stepper may keep its steps on its grid (engine/split_stormer.hpp).
      if constexpr (requires { stepper_.preferred_step(t, h); }) h = stepper_.preferred_step(t, h);
      bool last = false;
      if (dir * (t + h - t_end) >= 0.0) {
        h = t_end - t;
        last = true;
      }
      const double err = stepper_.attempt(sys, t, y, f0, h, error_control(), y1);
      st.n_evals += stepper_.last_evals();
      if (!(err <= 1.0)) {
        ++st.n_rejected;
        h *= stepper_.step_factor(err);
        if (std::abs(h) < kMinRelStep * std::max(1.0, std::abs(t))) {
          return fail(out, t, y,
                      std::isfinite(err) ? "step size underflow at t = " + std::to_string(t)
                                         : "non-finite state (NaN/Inf) at t = " +
                                               std::to_string(t));
        }
        continue;
      }
      const double t1 = last ? t_end : t + h;
      eval(t1, y1, f1);
      ++st.n_steps;
      seg = {t, t1, y, y1, f0, f1};

      double t_hit = t1;
      const int hit = earliest_event(detectors, seg, dir, t_hit);
      if (hit < 0) {
        // Accepted only now: a step cut short by an event is re-taken to the event first.
        stepper_.on_accept(t1, t1 - t, f0, f1);
        for (Handler* hd : handlers) hd->on_step(seg);
        advance_detectors(detectors, t1, y1);
        t = t1;
        y = y1;
        f0 = f1;
        h *= stepper_.step_factor(err);
        if (std::abs(h) > settings_.max_step) h = dir * settings_.max_step;
        continue;
      }

      // Re-take the step exactly to the event time.
      const double h_event = t_hit - t;
      State y_event = y1;
      if (t_hit != t1) {
        if (h_event != 0.0) {
          stepper_.attempt(sys, t, y, f0, h_event, error_control(), y_event);
          st.n_evals += stepper_.last_evals();
        } else {
          y_event = y;
        }
        seg.t1 = t_hit;
        seg.y1 = y_event;
        eval(t_hit, y_event, seg.f1);
      }
      if (seg.t1 != seg.t0) for (Handler* hd : handlers) hd->on_step(seg);
      ++st.n_events;
      const EventAction action = detectors[hit]->on_event(t_hit, y_event);
      if (!detectors[hit]->is_guard()) signs_[hit] = -signs_[hit];  // a guard's sign is re-read below
      t = t_hit;
      y = action == EventAction::kResetState ? detectors[hit]->reset_state(t_hit, y_event) : y_event;
      bool state_reset = action == EventAction::kResetState;
      if (state_reset) ++st.n_resets;
      if (action == EventAction::kStop) return stopped(out, hit, t, y);
      // A guard already violated here (its dip fell between two step ends) fires now.
      if (const int stop = fire_violated_guards(detectors, hit, t, y, st, state_reset); stop >= 0) return stopped(out, stop, t, y);
      // The mode may have changed: fresh derivative, fresh signs for the other detectors, and
      // no history across the discontinuity.
      eval(t, y, f0);
      // A stepper whose history survives a mode change (engine/split_stormer.hpp) continues;
      // the others start afresh.
      if constexpr (requires { stepper_.after_event(t, y, f0, state_reset); }) {
        stepper_.after_event(t, y, f0, state_reset);
      } else {
        stepper_.reset();
      }
      resign_after_event(detectors, hit, t, y);
      // h stays: the step that was working is still the right scale after an interruption.
    }
    out.status = PropagationStatus::kReachedEnd;
    out.t = t;
    out.y = y;
    return out;
  }

 private:
  // Each detector's sign at the start; g at the step ends not known yet.
  void start_detectors(std::span<Detector* const> detectors, double t, const State& y) {
    signs_.assign(detectors.size(), 0);
    // g at the current step's start and end, so each is evaluated once per step (a switching
    // function may cost an orbital-element conversion).
    g_start_.assign(detectors.size(), 0.0);
    g_end_.assign(detectors.size(), 0.0);
    start_known_.assign(detectors.size(), 0);
    end_known_.assign(detectors.size(), 0);
    for (std::size_t k = 0; k < detectors.size(); ++k) {
      const double g = detectors[k]->g(t, y);
      signs_[k] = detectors[k]->is_guard() ? (g < 0.0 ? -1 : 1) : sign_of(g);
    }
  }

  // The earliest sign change among the detectors over the step `seg` (its index, the time in
  // t_hit), or -1. g at the step's end is kept for advance_detectors.
  int earliest_event(std::span<Detector* const> detectors, const HermiteSegment<N, K>& seg, double dir, double& t_hit) {
    const double t = seg.t0, t1 = seg.t1;
    int hit = -1;
    for (std::size_t k = 0; k < detectors.size(); ++k) {
      end_known_[k] = 0;
      if (signs_[k] == 0) continue;
      auto gk = [&](double tt) { return detectors[k]->g(tt, seg(tt)); };
      // Scan the step at most max_check apart for the first sign change (the end point
      // always counts), so a double crossing inside a long step is not missed.
      const double span = t1 - t;
      const double mc = detectors[k]->max_check();
      const int pieces = std::isfinite(mc) && mc > 0 ? std::max(1, static_cast<int>(std::ceil(std::abs(span) / mc))) : 1;
      double ta = t, ga = start_known_[k] ? g_start_[k] : detectors[k]->g(t, seg.y0);
      // g at the start may carry the wrong sign by round-off just after this detector's
      // last event; the stored sign is authoritative, so bracket from it.
      if (sign_of(ga) != signs_[k]) ga = signs_[k] * 1e-300;
      for (int p = 1; p <= pieces; ++p) {
        const double tb = p == pieces ? t1 : t + span * p / pieces;
        const double gb = p == pieces ? detectors[k]->g(t1, seg.y1) : gk(tb);
        if (p == pieces) {
          g_end_[k] = gb;
          end_known_[k] = 1;
        }
        const int sb = sign_of(gb);
        if (sb != 0 && sb != signs_[k] && !(detectors[k]->is_guard() && sb > 0)) {
          const double root = locate_root(gk, ta, tb, ga, gb, settings_.event_time_tol);
          if (hit < 0 || dir * (root - t_hit) < 0.0) {
            hit = static_cast<int>(k);
            t_hit = root;
          }
          break;
        }
        ta = tb;
        ga = gb;
      }
    }
    return hit;
  }

  // An accepted step without event: g at its end becomes g at the next step's start.
  void advance_detectors(std::span<Detector* const> detectors, double t1, const State& y1) {
    for (std::size_t k = 0; k < detectors.size(); ++k) {
      if (!end_known_[k]) {
        g_end_[k] = detectors[k]->g(t1, y1);
        end_known_[k] = 1;
      }
      g_start_[k] = g_end_[k];
      start_known_[k] = 1;
      const int s1 = sign_of(g_end_[k]);
      if (s1 != 0) signs_[k] = s1;
    }
  }

  // Guards (other than `hit`) already violated at (t, y) fire now; each firing may change the
  // mode, so the sweep repeats, at most once per detector. The index of a guard that stopped
  // the propagation, or -1.
  int fire_violated_guards(std::span<Detector* const> detectors, int hit, double t, State& y, PropagationStats& st,
                           bool& state_reset) {
    for (std::size_t pass = 0; pass < detectors.size(); ++pass) {
      bool fired = false;
      for (std::size_t k = 0; k < detectors.size(); ++k) {
        if (static_cast<int>(k) == hit || !detectors[k]->is_guard()) continue;
        if (detectors[k]->g(t, y) < 0.0) {
          ++st.n_events;
          const EventAction a = detectors[k]->on_event(t, y);
          if (a == EventAction::kStop) return static_cast<int>(k);
          if (a == EventAction::kResetState) {
            y = detectors[k]->reset_state(t, y);
            ++st.n_resets;
            state_reset = true;
          }
          fired = true;
        }
      }
      if (!fired) break;
    }
    return -1;
  }

  // After an event: fresh signs for every detector but the one that fired (a guard's is re-read).
  void resign_after_event(std::span<Detector* const> detectors, int hit, double t, const State& y) {
    std::fill(start_known_.begin(), start_known_.end(), 0);
    for (std::size_t k = 0; k < detectors.size(); ++k) {
      if (static_cast<int>(k) == hit && !detectors[k]->is_guard()) continue;
      const double g = detectors[k]->g(t, y);
      const int s = detectors[k]->is_guard() ? (g < 0.0 ? -1 : 1) : sign_of(g);
      if (s != 0) signs_[k] = s;
    }
  }

  static PropagationOutcome<N>& stopped(PropagationOutcome<N>& out, int by, double t, const State& y) {
    out.status = PropagationStatus::kStoppedByEvent;
    out.stopped_by = by;
    out.t = t;
    out.y = y;
    return out;
  }

  static constexpr double kMinRelStep = 1e-13;
  static int sign_of(double g) { return g > 0.0 ? 1 : (g < 0.0 ? -1 : 0); }
  ErrorControl error_control() const {
    return {settings_.tolerance, settings_.absolute_tolerance, settings_.error_norm};
  }

  static PropagationOutcome<N>& fail(PropagationOutcome<N>& out, double t, const State& y,
                                     std::string msg) {
    out.status = PropagationStatus::kFailed;
    out.t = t;
    out.y = y;
    out.message = std::move(msg);
    return out;
  }

  PropagatorSettings settings_;
  Stepper stepper_;
  std::vector<int> signs_;
  std::vector<double> g_start_, g_end_;
  std::vector<char> start_known_, end_known_;
};

}  // namespace perilune::engine
