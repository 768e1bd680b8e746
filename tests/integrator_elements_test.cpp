// The RKF7(8) propagator against analytic Kepler motion, the analytic J2 node rate and
// Boost.Odeint's runge_kutta_fehlberg78; orbital elements round trips.
#include <gtest/gtest.h>

// Odeint's stepper copies trip GCC 12's -Wmaybe-uninitialized inside Boost's own headers.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "models/orbital_elements.hpp"
#include "test_support.hpp"

using namespace perilune;
using engine::Vec;
using models::Vec3;

namespace {

// Point mass (mu = 1) plus optional J2 about z, normalized units (R = 1).
struct J2System {
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  double j2 = 0.0;
  long evals = 0;
  void derivative(double, const Vec<6>& y, Vec<6>& dy) {
    ++evals;
    const Vec3 r = y.head<3>();
    const double r2 = r.squaredNorm(), rn = std::sqrt(r2);
    Vec3 a = -r / (r2 * rn);
    if (j2 != 0.0) {
      const double z2 = r.z() * r.z() / r2;
      const double f = -1.5 * j2 / (r2 * r2 * rn);
      a += f * Vec3(r.x() * (1 - 5 * z2), r.y() * (1 - 5 * z2), r.z() * (3 - 5 * z2));
    }
    dy.head<3>() = y.tail<3>();
    dy.tail<3>() = a;
  }
};

using perilune::testing::state_of;

engine::PropagationOutcome<6> propagate(J2System& sys, const Vec<6>& y0, double t_end, double tol,
                                        engine::StepHandler<6, 3>* handler = nullptr) {
  engine::PropagatorSettings ps;
  ps.tolerance = tol;
  engine::Propagator<engine::Rkf78Tableau, J2System> prop(ps);
  std::vector<engine::StepHandler<6, 3>*> hs;
  if (handler) hs.push_back(handler);
  return prop.run(sys, 0.0, y0, t_end, {}, hs);
}

}  // namespace

// 100 revolutions of an e = 0.1 orbit: end position within 1e-7 (relative to a) of the
// analytic one at tol 1e-12. ~5000 steps of local error <= 1e-12 accumulate, mostly along
// track; measured 3e-8.
TEST(Integrator, KeplerHundredRevolutionsMatchesAnalytic) {
  J2System sys;
  const models::KeplerElements el{1.03, 0.1, 0.5, 1.0, 2.0, 0.3};
  const double period = 2 * M_PI * std::pow(el.a, 1.5);
  const auto out = propagate(sys, state_of(el), 100 * period, 1e-12);
  ASSERT_EQ(out.status, engine::PropagationStatus::kReachedEnd);
  models::KeplerElements end = el;  // same mean anomaly after whole revolutions
  const Vec<6> exact = state_of(end);
  EXPECT_LT((out.y.head<3>() - exact.head<3>()).norm() / el.a, 1e-7);
}

// Secular node rate of J2: dOmega/dt = -1.5 n J2 (R/p)^2 cos i. The mean over 30 revolutions
// of the osculating node (short-period terms average out) must match within 1%.
TEST(Integrator, J2NodeRateMatchesAnalyticSecularRate) {
  J2System sys;
  sys.j2 = 2.0e-4;  // lunar J2
  const models::KeplerElements el{1.1, 0.0, 0.7, 0.0, 0.0, 0.0};
  const double n = std::pow(el.a, -1.5), period = 2 * M_PI / n;
  const double expected = -1.5 * n * sys.j2 * std::cos(el.i) / (el.a * el.a);
  // Node after exactly 0 and 30 revolutions (same phase, short-period terms cancel).
  const auto out = propagate(sys, state_of(el), 30 * period, 1e-12);
  const auto e1 = models::cartesian_to_kepler(out.y.head<3>(), out.y.tail<3>(), 1.0);
  const auto e0 = models::cartesian_to_kepler(state_of(el).head<3>(), state_of(el).tail<3>(), 1.0);
  const double measured = std::remainder(e1.raan - e0.raan, 2 * M_PI) / (30 * period);
  EXPECT_NEAR(measured / expected, 1.0, 0.01);
}

// Same problem, same tolerance, same error norm: the end states agree to 1e-9 relative and
// the step counts are comparable (within a factor 1.5).
TEST(Integrator, AgreesWithOdeintFehlberg78) {
  namespace odeint = boost::numeric::odeint;
  J2System sys;
  sys.j2 = 2.0e-4;
  const models::KeplerElements el{1.03, 0.01, 0.3, 0.5, 0.0, 0.0};
  const double t_end = 20 * 2 * M_PI * std::pow(el.a, 1.5);
  const double tol = 1e-10;
  const auto ours = propagate(sys, state_of(el), t_end, tol);

  using S = std::array<double, 6>;
  S x;
  const Vec<6> y0 = state_of(el);
  for (int k = 0; k < 6; ++k) x[k] = y0[k];
  J2System sys2 = sys;
  auto rhs = [&](const S& in, S& out, double t) {
    Vec<6> y, dy;
    for (int k = 0; k < 6; ++k) y[k] = in[k];
    sys2.derivative(t, y, dy);
    for (int k = 0; k < 6; ++k) out[k] = dy[k];
  };
  // Error norm |e_i| / (tol (1 + |x_i|)), as Perilune's (a_dxdt = 0).
  using Stepper = odeint::runge_kutta_fehlberg78<S>;
  odeint::controlled_runge_kutta<Stepper> stepper(odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations>(tol, tol, 1.0, 0.0));
  const std::size_t steps = odeint::integrate_adaptive(stepper, rhs, x, 0.0, t_end, 1e-2);
  Vec<6> theirs;
  for (int k = 0; k < 6; ++k) theirs[k] = x[k];
  EXPECT_LT((ours.y - theirs).norm() / ours.y.norm(), 1e-9);
  const double ratio = static_cast<double>(ours.stats.n_steps) / static_cast<double>(steps);
  RecordProperty("step_ratio", std::to_string(ratio));
  EXPECT_GT(ratio, 1.0 / 1.5);
  EXPECT_LT(ratio, 1.5);
}

// Events: the root of z = 0 (node crossing) is located to the requested 1e-9 time tolerance.
TEST(Integrator, EventLocatedOnDenseOutputToTolerance) {
  struct NodeCrossing final : engine::EventDetector<6> {
    double t_hit = -1;
    double g(double, const Vec<6>& y) override { return y[2]; }
    engine::EventAction on_event(double t, const Vec<6>&) override {
      t_hit = t;
      return engine::EventAction::kStop;
    }
  } det;
  J2System sys;
  const models::KeplerElements el{1.05, 0.0, 0.4, 0.0, 0.0, 0.5};  // starts above the node
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;
  ps.event_time_tol = 1e-9;
  engine::Propagator<engine::Rkf78Tableau, J2System> prop(ps);
  engine::EventDetector<6>* dets[] = {&det};
  const auto out = prop.run(sys, 0.0, state_of(el), 100.0, dets, {});
  ASSERT_EQ(out.status, engine::PropagationStatus::kStoppedByEvent);
  const double n = std::pow(el.a, -1.5);
  EXPECT_NEAR(det.t_hit, (M_PI - 0.5) / n, 1e-8);  // circular: u goes 0.5 -> pi
  EXPECT_NEAR(out.y[2], 0.0, 1e-9);
}

TEST(Elements, RoundTripsAtSingularCorners) {
  for (double e : {0.0, 1e-6, 0.5}) {
    for (double i_deg : {0.0, 90.0, 180.0, 3.0}) {
      const models::KeplerElements el{1788.0, e, i_deg * M_PI / 180, 4.18, 1.0, 2.5};
      Vec3 r, v;
      models::kepler_to_cartesian(el, 4902.8, r, v);
      const auto back = models::cartesian_to_kepler(r, v, 4902.8);
      Vec3 r2, v2;
      models::kepler_to_cartesian(back, 4902.8, r2, v2);
      EXPECT_LT((r2 - r).norm() / r.norm(), 1e-13) << "e=" << e << " i=" << i_deg;
      EXPECT_LT((v2 - v).norm() / v.norm(), 1e-13) << "e=" << e << " i=" << i_deg;
      EXPECT_NEAR(back.a, el.a, 1e-9);
      EXPECT_NEAR(back.e, e, 1e-12);
      EXPECT_NEAR(back.i, el.i, 1e-12);
      if (e > 0.1 && i_deg > 1 && i_deg < 179) {
        EXPECT_NEAR(back.raan, el.raan, 1e-12);
        EXPECT_NEAR(back.argp, el.argp, 1e-10);
        EXPECT_NEAR(back.mean_anomaly, el.mean_anomaly, 1e-10);
      }
    }
  }
}

// A brief excursion inside one step (g > 0 only near the orbit's highest point) is found when
// the detector's max_check is shorter than the excursion, as the impact detector's is.
TEST(Integrator, MaxCheckFindsDoubleCrossingInsideOneStep) {
  struct TopCrossing final : engine::EventDetector<6> {
    double level, check, t_hit = -1;
    TopCrossing(double l, double c) : level(l), check(c) {}
    double g(double, const Vec<6>& y) override { return y[2] - level; }
    engine::EventAction on_event(double t, const Vec<6>&) override {
      t_hit = t;
      return engine::EventAction::kStop;
    }
    double max_check() const override { return check; }
  };
  const models::KeplerElements el{1.05, 0.0, 0.5, 0.0, 0.0, 0.0};
  const double zmax = el.a * std::sin(el.i), n = std::pow(el.a, -1.5);
  const double level = zmax * (1.0 - 1e-4);  // above it for ~0.9% of a revolution
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-6;  // long steps (~5% of a revolution)
  ps.event_time_tol = 1e-9;
  for (double check : {std::numeric_limits<double>::infinity(), 0.02}) {
    J2System sys;
    TopCrossing det(level, check);
    engine::Propagator<engine::Rkf78Tableau, J2System> prop(ps);
    engine::EventDetector<6>* dets[] = {&det};
    const auto out = prop.run(sys, 0.0, state_of(el), 0.9 * 2 * M_PI / n, dets, {});
    if (std::isfinite(check)) {
      ASSERT_EQ(out.status, engine::PropagationStatus::kStoppedByEvent);
      // u = pi/2 - acos(level/zmax) at the crossing (circular orbit).
      // Position error ~1e-7 at tol 1e-6 moves this shallow crossing (dz/dt ~ 0.007) by ~1e-5.
      EXPECT_NEAR(det.t_hit, (M_PI / 2 - std::acos(level / zmax)) / n, 1e-4);
    } else {
      RecordProperty("missed_without_max_check", out.status == engine::PropagationStatus::kReachedEnd ? "yes" : "no");
    }
  }
}

// A guard (EventDetector::is_guard) whose violation dips between two step ends is missed by
// the scan; when another detector's event lands inside the dip, the guard must fire there, once,
// and never switch the wrong way afterwards (a hysteresis law chattered 10^5 times before).
struct Line {  // x'' = 0, x(0) = 0, x'(0) = 1: x = t
  static constexpr int kDim = 2;
  static constexpr int kSecondOrderDim = 1;
  void derivative(double, const Vec<2>& y, Vec<2>& dy) {
    dy[0] = y[1];
    dy[1] = 0.0;
  }
};

TEST(Integrator, GuardViolatedInsideAMissedDipFiresAtTheNextEvent) {
  Line sys;
  struct Guard final : engine::EventDetector<2> {
    bool on = true;
    std::vector<double> fired;
    // ON holds outside the dip 0.9 < x < 1.1; OFF holds for ever after.
    double g(double, const Vec<2>& y) override { return on ? (y[0] - 1.0) * (y[0] - 1.0) - 0.01 : 1.0; }
    engine::EventAction on_event(double t, const Vec<2>&) override {
      on = !on;
      fired.push_back(t);
      return engine::EventAction::kContinue;
    }
    bool is_guard() const override { return true; }
  } guard;
  struct Marker final : engine::EventDetector<2> {
    double g(double, const Vec<2>& y) override { return y[0] - 1.0; }
    engine::EventAction on_event(double, const Vec<2>&) override { return engine::EventAction::kContinue; }
  } marker;
  engine::PropagatorSettings ps;
  ps.initial_step = 0.75;
  ps.max_step = 0.75;  // step ends at 0.75 and 1.5: g = 0.0525 and 0.24, the dip is not seen
  engine::Propagator<engine::Rkf78Tableau, Line> prop(ps);
  engine::EventDetector<2>* dets[] = {&guard, &marker};
  const auto out = prop.run(sys, 0.0, Vec<2>(0.0, 1.0), 5.0, dets, {});
  ASSERT_EQ(out.status, engine::PropagationStatus::kReachedEnd);
  ASSERT_EQ(guard.fired.size(), 1u);
  EXPECT_NEAR(guard.fired[0], 1.0, 1e-9);
  EXPECT_FALSE(guard.on);
}
