// The fixed-step Stormer / Adams multistep method: its coefficients against the published
// rational values, Kepler motion against the analytic solution, events (exact re-step and
// restart), the adaptive fallback while a system is not smooth, and a maintained campaign
// flown with [integrator] method = "stormer" against RKF7(8).
#include <gtest/gtest.h>

#include <cmath>

#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "engine/stormer_cowell.hpp"
#include "models/orbital_elements.hpp"
#include "test_support.hpp"

using namespace perilune;
using engine::Vec;
using models::Vec3;

namespace {

struct KeplerSystem {  // mu = 1; smooth unless `rough` is set (to test the fallback)
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  long evals = 0;
  bool rough = false;
  bool rhs_smooth() const { return !rough; }
  void derivative(double, const Vec<6>& y, Vec<6>& dy) {
    ++evals;
    const Vec3 r = y.head<3>();
    const double r2 = r.squaredNorm();
    dy.head<3>() = y.tail<3>();
    dy.tail<3>() = -r / (r2 * std::sqrt(r2));
  }
};

using perilune::testing::state_of;

template <int Order, bool Correct>
engine::PropagationOutcome<6> fly(KeplerSystem& sys, const Vec<6>& y0, double t_end, double step,
                                  std::span<engine::EventDetector<6>* const> dets = {}) {
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.initial_step = step;
  ps.event_time_tol = 1e-10;
  engine::Propagator<engine::Rkf78Tableau, KeplerSystem, engine::StormerCowell<KeplerSystem, Order, Correct>> prop(ps);
  return prop.run(sys, 0.0, y0, t_end, dets, {});
}

}  // namespace

// Henrici, Discrete Variable Methods in ODEs (1962), and Hairer-Norsett-Wanner I, III.1/III.10.
TEST(StormerCowell, CoefficientsMatchThePublishedRationals) {
  const engine::StormerCowellWeights w(7);
  const double sigma[] = {1, 0, 1.0 / 12, 1.0 / 12, 19.0 / 240, 3.0 / 40, 863.0 / 12096, 275.0 / 4032};
  const double sigma_star[] = {1, -1, 1.0 / 12, 0, -1.0 / 240, -1.0 / 240, -221.0 / 60480, -19.0 / 6048};
  const double gamma[] = {1, 0.5, 5.0 / 12, 3.0 / 8, 251.0 / 720, 95.0 / 288, 19087.0 / 60480, 5257.0 / 17280};
  const double gamma_star[] = {1, -0.5, -1.0 / 12, -1.0 / 24, -19.0 / 720, -3.0 / 160, -863.0 / 60480, -275.0 / 24192};
  for (int j = 0; j < 8; ++j) {
    EXPECT_NEAR(w.sigma[j], sigma[j], 1e-15) << j;
    EXPECT_NEAR(w.sigma_star[j], sigma_star[j], 1e-15) << j;
    EXPECT_NEAR(w.gamma[j], gamma[j], 1e-15) << j;
    EXPECT_NEAR(w.gamma_star[j], gamma_star[j], 1e-15) << j;
  }
  // Ordinate weights of a consistent method sum to the j = 0 coefficient.
  double sp = 0, ap = 0;
  for (int i = 0; i <= 7; ++i) {
    sp += w.stormer_p[i];
    ap += w.adams_p[i];
  }
  EXPECT_NEAR(sp, 1.0, 1e-12);
  EXPECT_NEAR(ap, 1.0, 1e-12);
}

// 100 revolutions of an e = 0.1 orbit at 400 steps per revolution: within 1e-8 of the
// analytic end point (relative to a) in both modes; about 2 evaluations per step (PECE) or
// 1 (PE) plus the start-up, far fewer than RKF7(8) needs for the same error.
TEST(StormerCowell, KeplerHundredRevolutionsMatchesAnalytic) {
  const models::KeplerElements el{1.03, 0.1, 0.5, 1.0, 2.0, 0.3};
  const double period = 2 * M_PI * std::pow(el.a, 1.5);
  const double step = period / 400;
  KeplerSystem a, b;
  const auto pece = fly<8, true>(a, state_of(el), 100 * period, step);
  const auto pe = fly<10, false>(b, state_of(el), 100 * period, step);
  const Vec<6> exact = state_of(el);
  EXPECT_LT((pece.y.head<3>() - exact.head<3>()).norm() / el.a, 1e-8);
  EXPECT_LT((pe.y.head<3>() - exact.head<3>()).norm() / el.a, 1e-8);
  EXPECT_LT(a.evals, 2 * 40000 + 400);
  EXPECT_LT(b.evals, 40000 + 400);
  // And the step matters (the test can fail): 12 steps per revolution is far worse.
  KeplerSystem c;
  const auto coarse = fly<10, false>(c, state_of(el), 100 * period, period / 12);
  EXPECT_GT((coarse.y.head<3>() - exact.head<3>()).norm(), 100.0 * (pe.y.head<3>() - exact.head<3>()).norm());
}

// An event inside a multistep step: located on the dense output, re-stepped exactly, and
// the integration continues from a fresh start-up (continue action) to the analytic end.
TEST(StormerCowell, EventsAreExactAndRestartTheHistory) {
  struct NodeCrossing final : engine::EventDetector<6> {
    std::vector<double> times;
    double g(double, const Vec<6>& y) override { return y[2]; }
    engine::EventAction on_event(double t, const Vec<6>&) override {
      times.push_back(t);
      return engine::EventAction::kContinue;
    }
  } det;
  const models::KeplerElements el{1.05, 0.0, 0.4, 0.0, 0.0, 0.5};
  const double n = std::pow(el.a, -1.5), period = 2 * M_PI / n;
  KeplerSystem sys;
  engine::EventDetector<6>* dets[] = {&det};
  const auto out = fly<10, false>(sys, state_of(el), 3 * period, period / 500, dets);
  ASSERT_EQ(det.times.size(), 6u);
  for (std::size_t k = 0; k < det.times.size(); ++k)
    EXPECT_NEAR(det.times[k], (M_PI - 0.5 + k * M_PI) / n, 1e-8) << k;
  models::KeplerElements end = el;
  EXPECT_LT((out.y.head<3>() - state_of(end).head<3>()).norm(), 1e-8);
}

// While rhs_smooth() is false every step is an adaptive RKF7(8) step: the same result as
// the default method, step for step.
TEST(StormerCowell, NonSmoothSystemFallsBackToAdaptiveSteps) {
  const models::KeplerElements el{1.03, 0.05, 0.5, 1.0, 2.0, 0.3};
  KeplerSystem rough;
  rough.rough = true;
  const auto ms = fly<10, false>(rough, state_of(el), 20.0, 0.01);
  KeplerSystem plain;
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.initial_step = 0.01;
  engine::Propagator<engine::Rkf78Tableau, KeplerSystem> prop(ps);
  const auto rk = prop.run(plain, 0.0, state_of(el), 20.0, {}, {});
  EXPECT_EQ(ms.stats.n_steps, rk.stats.n_steps);
  EXPECT_EQ(ms.y, rk.y);
}

// The maintained campaign (switching, shadow, fuel events; thrust arcs adaptive) flown with
// method "stormer" lands where RKF7(8) at a tight tolerance does: fuel within 0.1%, burns
// within one. RKF7(8) at 1e-10 vs 1e-12 differ by 0.02% here.
TEST(StormerCowell, MaintainedCampaignAgreesWithRkf78) {
  const auto rk = perilune::testing::fly_maintained_6_days("method = \"rkf78\"\ntolerance = 1e-12\n");
  const auto sc = perilune::testing::fly_maintained_6_days("method = \"stormer\"\ntolerance = 1e-12\nstep_s = 10.0\n");
  ASSERT_GT(rk.burn_count, 5);
  EXPECT_NEAR(sc.burn_count, rk.burn_count, 1);  // a switching time at the threshold's edge
  EXPECT_NEAR(sc.fuel_used_kg / rk.fuel_used_kg, 1.0, 1e-3);
  EXPECT_NEAR(sc.min_altitude_km, rk.min_altitude_km, 0.05);
}
