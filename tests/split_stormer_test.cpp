// The split multistep method (engine/split_stormer.hpp): its generalized weights against
// Stormer's and Adams' and against exact polynomial motion, a thrusted Kepler orbit whose
// engine is switched many times (against RKF7(8) at 1e-13, with no restart at the switches),
// a steering law that swings within a fraction of a step, an impulsive burn, an oscillator
// forced on the step's own scale (orders 6 and 10), and a maintained campaign flown with
// [integrator] method = "stormer_thrust" against RKF7(8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "campaigns/campaign.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "engine/split_stormer.hpp"
#include "engine/stormer_cowell.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "test_support.hpp"

using namespace perilune;
using engine::Vec;

namespace {

using State = Vec<7>;

// Kepler (mu = 1) plus a thrust of size eps while `on`, along the velocity (smooth) or along
// normalize(delta t + (x / r) z) (swinging: it turns by pi within ~delta of an orbit where x
// changes sign); the mass rate -k while on. State (r, v, m).
struct ThrustedKepler {
  static constexpr int kDim = 7;
  static constexpr int kSecondOrderDim = 3;
  bool on = false;
  bool swinging = false;
  double eps = 1e-4, delta = 0.02, k = 1e-3;
  long evals = 0;

  Eigen::Vector3d thrust(const State& y) const {
    const Eigen::Vector3d r = y.head<3>(), v = y.segment<3>(3);
    const Eigen::Vector3d d = swinging ? (delta * v.normalized() + (r.x() / r.norm()) * Eigen::Vector3d::UnitZ()).eval()
                                       : v.normalized().eval();
    return eps * d.normalized();
  }
  void switched_derivative(double, const State& y, State& fs) const {
    fs.setZero();
    if (!on) return;
    fs.segment<3>(3) = thrust(y);
    fs[6] = -k;
  }
  bool switched_active() const { return on; }
  void derivative(double t, const State& y, State& dy) {
    ++evals;
    const Eigen::Vector3d r = y.head<3>();
    const double r2 = r.squaredNorm();
    State fs;
    switched_derivative(t, y, fs);
    dy.head<3>() = y.segment<3>(3);
    dy.segment<3>(3) = -r / (r2 * std::sqrt(r2)) + fs.segment<3>(3);
    dy[6] = fs[6];
  }
};

// Toggles the engine at every zero of cos(w t + phase): switches at times off any grid.
struct Toggle final : engine::EventDetector<7> {
  ThrustedKepler& sys;
  double w, phase;
  Toggle(ThrustedKepler& s, double w_, double p) : sys(s), w(w_), phase(p) {}
  double g(double t, const State&) override { return std::cos(w * t + phase); }
  engine::EventAction on_event(double, const State&) override {
    sys.on = !sys.on;
    return engine::EventAction::kContinue;
  }
};

// One impulsive burn at t_burn along the velocity.
struct Impulse final : engine::EventDetector<7> {
  double t_burn, dv;
  Impulse(double t, double d) : t_burn(t), dv(d) {}
  double g(double t, const State&) override { return t - t_burn; }
  engine::EventAction on_event(double, const State&) override { return engine::EventAction::kResetState; }
  State reset_state(double, const State& y) override {
    State z = y;
    z.segment<3>(3) += dv * y.segment<3>(3).normalized();
    return z;
  }
};

State circular_inclined() {
  State y;
  const double c = std::cos(0.3), s = std::sin(0.3);
  y << 1.0, 0.0, 0.0, 0.0, c, s, 1.0;
  return y;
}

// x'' = -x + eps ramp(t) cos(w t), no switched part: a smooth motion plus forcing that varies on
// the step's own scale (the lunar field's top degrees against a 15-20 s step). The ramp (0 until
// t = 1, sin^2 up to 1 at t = 3) keeps the start-up's RKF7(8) steps on the unforced motion, so
// they take the fixed step and the multistep formulas fly the forcing.
struct ForcedOscillator {
  static constexpr int kDim = 2;
  static constexpr int kSecondOrderDim = 1;
  double eps = 0.0, w = 0.0;
  void switched_derivative(double, const Vec<2>&, Vec<2>& fs) const { fs.setZero(); }
  bool switched_active() const { return false; }
  void derivative(double t, const Vec<2>& y, Vec<2>& dy) const {
    const double u = std::clamp((t - 1.0) / 2.0, 0.0, 1.0), ramp = std::pow(std::sin(0.5 * M_PI * u), 2);
    dy[0] = y[1];
    dy[1] = -y[0] + eps * ramp * std::cos(w * t);
  }
};

// |x(t_end)| error of the order-Order split method at step h against RKF7(8) with steps of
// 1/20 of the forcing's period; the evaluations show that the fixed step flew it (one a step
// after the start-up).
template <int Order>
double forced_error(double eps, double w, double h, double t_end) {
  ForcedOscillator sys;
  sys.eps = eps;
  sys.w = w;
  Vec<2> y0;
  y0 << 1.0, 0.0;
  engine::PropagatorSettings fine;
  fine.tolerance = 1e-15;
  fine.initial_step = fine.max_step = w > 0.0 ? 0.1 * M_PI / w : 1e-3;
  engine::Propagator<engine::Rkf78Tableau, ForcedOscillator> ref(fine);
  const double x_ref = ref.run(sys, 0.0, y0, t_end, {}, {}).y[0];
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.initial_step = h;
  engine::Propagator<engine::Rkf78Tableau, ForcedOscillator, engine::SplitStormer<ForcedOscillator, Order>> prop(ps);
  const auto out = prop.run(sys, 0.0, y0, t_end, {}, {});
  EXPECT_LE(out.stats.n_evals, out.stats.n_steps + 13 * (Order + 2)) << "the fixed step did not fly it";
  return std::abs(out.y[0] - x_ref);
}

template <class Stepper>
engine::PropagationOutcome<7> fly(ThrustedKepler& sys, double t_end, double step, std::span<engine::EventDetector<7>* const> d) {
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.initial_step = step;
  ps.event_time_tol = 1e-12;
  engine::Propagator<engine::Rkf78Tableau, ThrustedKepler, Stepper> prop(ps);
  return prop.run(sys, 0.0, circular_inclined(), t_end, d, {});
}

using Split = engine::SplitStormer<ThrustedKepler, 10>;
using Rk = engine::EmbeddedRk<engine::Rkf78Tableau, ThrustedKepler>;
constexpr double kStep = 2.0 * M_PI / 300.0;  // 300 steps per orbit (~24 s on a 2 h lunar orbit)

}  // namespace

// Why "stormer_thrust" defaults to order 6 (docs/validation.md, "The order of stormer_thrust"):
// forcing at 2-5 steps a period (w h = 1.2-3.0, the band a 15-20 s step puts the lunar field's
// top degrees in) is amplified less by the order-6 extrapolation than by the order-10 one; on
// the smooth motion alone order 10 is the better. Single frequencies scatter with the phase at
// t_end (measured: order 6 1.4-370x smaller across the band, order 10 smaller below w h ~ 1.1),
// so the band's summed error is compared, with a margin of 3 (measured: ~10).
TEST(SplitStormer, ForcingAtTheStepsScaleFavoursTheLowerOrder) {
  const double h = kStep, t_end = 10.0 * M_PI;
  const double smooth6 = forced_error<6>(0.0, 0.0, h, t_end), smooth10 = forced_error<10>(0.0, 0.0, h, t_end);
  EXPECT_LT(smooth10, smooth6);
  double band6 = 0.0, band10 = 0.0;
  for (int k = 0; k <= 9; ++k) {
    const double w = (1.2 + 0.2 * k) / h, eps = 1e-7 * w * w;  // forced amplitude ~1e-7
    band6 += forced_error<6>(eps, w, h, t_end);
    band10 += forced_error<10>(eps, w, h, t_end);
  }
  std::printf("smooth: order 6 %.3e, order 10 %.3e; forced band (sum): order 6 %.3e, order 10 %.3e\n", smooth6, smooth10,
              band6, band10);
  EXPECT_LT(3.0 * band6, band10);
}

TEST(SplitStormer, WeightsAtAWholeStepAreStormerAndAdams) {
  const engine::GeneralizedStormerWeights<10> g(1.0);
  const engine::StormerCowellWeights w(10);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(g.pos[i], w.stormer_p[i], 1e-11 * std::max(1.0, std::abs(w.stormer_p[i]))) << i;
    EXPECT_NEAR(g.vel[i], w.adams_p[i], 1e-11 * std::max(1.0, std::abs(w.adams_p[i]))) << i;
  }
}

// A motion y(t) whose acceleration is a polynomial of degree 10 is reproduced exactly at any
// theta in the step (and inside the previous one) from 11 back values and y_n, y_{n-1}.
TEST(SplitStormer, GeneralizedFormulasAreExactOnPolynomialMotion) {
  auto y = [](double t) {
    double s = 0.0, p = 1.0;
    for (int k = 0; k <= 12; ++k, p *= t) s += p / (k + 1.0);
    return s;
  };
  auto acc = [](double t) {  // y''
    double s = 0.0;
    for (int k = 2; k <= 12; ++k) s += k * (k - 1.0) * std::pow(t, k - 2) / (k + 1.0);
    return s;
  };
  auto vel = [](double t) {
    double s = 0.0;
    for (int k = 1; k <= 12; ++k) s += k * std::pow(t, k - 1) / (k + 1.0);
    return s;
  };
  const double h = 0.05, tn = 0.3;
  for (double theta : {-0.5, 0.0, 0.25, 0.61, 1.0}) {
    const engine::GeneralizedStormerWeights<10> w(theta);
    double pos = y(tn) + theta * (y(tn) - y(tn - h)), v = vel(tn);
    for (int i = 0; i <= 10; ++i) {
      pos += h * h * w.pos[i] * acc(tn - i * h);
      v += h * w.vel[i] * acc(tn - i * h);
    }
    EXPECT_NEAR(pos, y(tn + theta * h), 1e-13) << theta;
    EXPECT_NEAR(v, vel(tn + theta * h), 1e-12) << theta;
  }
}

// Twenty engine switches at times off the step grid over ten orbits: the end state within
// 1e-9 of RKF7(8) at 1e-13 (the unthrusted order-10 method at this step is ~1e-10), with one
// force evaluation per step and the history kept: no start-up after the first.
TEST(SplitStormer, ThrustSwitchesKeepTheHistoryAndTheAccuracy) {
  const double t_end = 20.0 * M_PI;
  ThrustedKepler a, b;
  Toggle ta(a, 2.0 * M_PI / 6.1, 0.3), tb(b, 2.0 * M_PI / 6.1, 0.3);
  engine::EventDetector<7>* da[] = {&ta};
  engine::EventDetector<7>* db[] = {&tb};
  const auto ref = fly<Rk>(a, t_end, 1e-3, da);
  const auto ms = fly<Split>(b, t_end, kStep, db);
  ASSERT_EQ(ref.status, engine::PropagationStatus::kReachedEnd);
  ASSERT_EQ(ms.status, engine::PropagationStatus::kReachedEnd);
  EXPECT_GE(ms.stats.n_events, 20);
  EXPECT_EQ(ms.stats.n_events, ref.stats.n_events);
  EXPECT_LT((ms.y.head<3>() - ref.y.head<3>()).norm(), 1e-9);
  EXPECT_LT((ms.y.segment<3>(3) - ref.y.segment<3>(3)).norm(), 1e-9);
  EXPECT_NEAR(ms.y[6], ref.y[6], 1e-12);  // the mass: piecewise linear, integrated exactly
  // One start-up (11 RKF7(8) steps of 12 evaluations) plus one evaluation per step and one
  // per event (its re-step's end): a restart at every switch would add 132 per event.
  EXPECT_LE(ms.stats.n_evals, ms.stats.n_steps + 2 * ms.stats.n_events + 11 * 13 + 2);
  // The thrust matters at this tolerance: without it the orbit ends elsewhere.
  ThrustedKepler c;
  const auto coast = fly<Split>(c, t_end, kStep, {});
  EXPECT_GT((coast.y.head<3>() - ref.y.head<3>()).norm(), 1e-4);
}

// A law that turns the thrust by pi within ~1/100 of an orbit (delta = 0.01: half a step)
// twice per orbit: the quadrature splits those steps and stays within 5e-9 of RKF7(8) with
// steps held at 2e-4 (1.2 million evaluations: the swing resolved by brute force). Adaptive
// RKF7(8) at 1e-13 does worse here (~2e-8): its error estimate does not see the swing.
TEST(SplitStormer, FastSwingsAreResolvedBySplitting) {
  const double t_end = 6.0 * M_PI;
  ThrustedKepler a, b, c;
  for (ThrustedKepler* s : {&a, &b, &c}) {
    s->on = true;
    s->swinging = true;
    s->delta = 0.01;
  }
  engine::PropagatorSettings fine;
  fine.tolerance = 1e-15;
  fine.initial_step = 1e-4;
  fine.max_step = 2e-4;
  engine::Propagator<engine::Rkf78Tableau, ThrustedKepler, Rk> brute(fine);
  const auto ref = brute.run(a, 0.0, circular_inclined(), t_end, {}, {});
  const auto ms = fly<Split>(b, t_end, kStep, {});
  const auto rk = fly<Rk>(c, t_end, 1e-3, {});
  ASSERT_EQ(ms.status, engine::PropagationStatus::kReachedEnd);
  const double err = (ms.y.head<3>() - ref.y.head<3>()).norm();
  EXPECT_LT(err, 5e-9);
  EXPECT_LT((ms.y.segment<3>(3) - ref.y.segment<3>(3)).norm(), 5e-9);
  EXPECT_GT((rk.y.head<3>() - ref.y.head<3>()).norm(), err);
}

// An impulsive burn resets the state: the history restarts and the result still agrees.
TEST(SplitStormer, ImpulseRestartsTheHistory) {
  const double t_end = 8.0 * M_PI;
  ThrustedKepler a, b;
  a.on = b.on = true;
  Impulse ia(7.777, 0.01), ib(7.777, 0.01);
  engine::EventDetector<7>* da[] = {&ia};
  engine::EventDetector<7>* db[] = {&ib};
  const auto ref = fly<Rk>(a, t_end, 1e-3, da);
  const auto ms = fly<Split>(b, t_end, kStep, db);
  ASSERT_EQ(ms.stats.n_resets, 1);
  EXPECT_LT((ms.y.head<3>() - ref.y.head<3>()).norm(), 1e-9);
  EXPECT_GE(ms.stats.n_evals, ms.stats.n_steps + 2 * 10 * 12);  // two start-ups of 10 RKF7(8) steps
}

// The maintained campaign (switching, shadow, fuel events; every thrust arc at the fixed
// step) lands where RKF7(8) at a tight tolerance does: fuel within 0.1 %, burns within one
// (a switching time at the threshold's edge), with under half the force evaluations.
TEST(SplitStormer, MaintainedCampaignAgreesWithRkf78) {
  const auto rk = perilune::testing::fly_maintained_6_days("method = \"rkf78\"\ntolerance = 1e-12\n");
  const auto st = perilune::testing::fly_maintained_6_days("method = \"stormer_thrust\"\nstep_s = 12.0\n");
  ASSERT_GT(rk.burn_count, 5);
  EXPECT_NEAR(st.burn_count, rk.burn_count, 1);
  EXPECT_NEAR(st.fuel_used_kg / rk.fuel_used_kg, 1.0, 1e-3);
  EXPECT_NEAR(st.min_altitude_km, rk.min_altitude_km, 0.05);
  EXPECT_LT(2 * st.n_force_evals, rk.n_force_evals);
}
