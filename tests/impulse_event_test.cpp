// Events that reset the state (engine::EventAction::kResetState): an impulsive burn at
// periapsis of a Kepler orbit. Vis-viva gives the burn that moves the apoapsis from r_a to
// r_a' (v_p' = sqrt(mu (2/r_p - 2/(r_p + r_a')))); after the burn the propagation must reach
// the new apoapsis, and the mass must drop by the rocket equation. Tolerance: 1e-9 relative
// on the apoapsis radius (RKF7(8) at 1e-13 over half an orbit; the event is located to 1e-12
// in time, where dr/dt = 0, so location error enters only at second order).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "engine/stormer_cowell.hpp"

using namespace perilune;
using engine::Vec;

namespace {

// Two-body problem, mu = 1, with a mass component that only impulses change.
struct KeplerWithMass {
  static constexpr int kDim = 7;
  static constexpr int kSecondOrderDim = 3;
  void derivative(double, const Vec<7>& y, Vec<7>& dy) {
    const Eigen::Vector3d r = y.head<3>();
    const double rn = r.norm();
    dy.head<3>() = y.segment<3>(3);
    dy.segment<3>(3) = -r / (rn * rn * rn);
    dy[6] = 0.0;
  }
  bool rhs_smooth() const { return true; }
};

// Radial velocity r.v: rises through zero at periapsis, falls through zero at apoapsis.
class ApsisBurn final : public engine::EventDetector<7> {
 public:
  ApsisBurn(double dv, double exhaust_speed) : dv_(dv), c_(exhaust_speed) {}
  double g(double, const Vec<7>& y) override { return y.head<3>().dot(y.segment<3>(3)); }
  // The first event is the periapsis (the run starts before it): burn. The next is the
  // apoapsis of the new orbit: record it and stop.
  engine::EventAction on_event(double t, const Vec<7>& y) override {
    if (burned_) {
      apoapsis_t = t;
      apoapsis_r = y.head<3>().norm();
      return engine::EventAction::kStop;
    }
    return engine::EventAction::kResetState;
  }
  Vec<7> reset_state(double, const Vec<7>& y) override {
    Vec<7> out = y;
    const Eigen::Vector3d v = y.segment<3>(3);
    out.segment<3>(3) = v + dv_ * v.normalized();    // along the velocity
    out[6] = y[6] * std::exp(-std::abs(dv_) / c_);  // rocket equation, m1 = m0 exp(-dv / c)
    burned_ = true;
    return out;
  }
  double apoapsis_t = NAN, apoapsis_r = NAN;

 private:
  double dv_, c_;
  bool burned_ = false;
};

template <class Stepper>
void fly(double& r_apo, double& mass, double& t_apo, double& dv_out, double r_p, double r_a, double r_a_new) {
  const double a = 0.5 * (r_p + r_a);
  const double v_p = std::sqrt(2.0 / r_p - 1.0 / a);
  const double v_p_new = std::sqrt(2.0 / r_p - 2.0 / (r_p + r_a_new));
  dv_out = v_p_new - v_p;
  // Start a quarter of an orbit before periapsis (true anomaly -90 deg), so the burn is
  // located by the engine, not placed at t = 0.
  const double e = (r_a - r_p) / (r_a + r_p), p = a * (1 - e * e);
  const double f = -M_PI / 2;
  const double r0 = p / (1 + e * std::cos(f));
  Vec<7> y0;
  y0 << r0 * std::cos(f), r0 * std::sin(f), 0.0, -std::sqrt(1 / p) * std::sin(f), std::sqrt(1 / p) * (e + std::cos(f)), 0.0, 1.0;
  ApsisBurn burn(dv_out, 0.05);
  engine::EventDetector<7>* dets[] = {&burn};
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.event_time_tol = 1e-12;
  ps.initial_step = 1e-3;
  engine::Propagator<engine::Rkf78Tableau, KeplerWithMass, Stepper> prop(ps);
  KeplerWithMass sys;
  const auto out = prop.run(sys, 0.0, y0, 100.0, dets, {});
  ASSERT_EQ(out.status, engine::PropagationStatus::kStoppedByEvent);
  EXPECT_EQ(out.stats.n_resets, 1);
  r_apo = burn.apoapsis_r;
  mass = out.y[6];
  t_apo = burn.apoapsis_t;
}

}  // namespace

TEST(ImpulseEvent, PeriapsisBurnRaisesApoapsisAsVisVivaPredicts) {
  const double r_p = 1.0, r_a = 1.2, r_a_new = 1.5;
  double r, m, t, dv;
  fly<engine::EmbeddedRk<engine::Rkf78Tableau, KeplerWithMass>>(r, m, t, dv, r_p, r_a, r_a_new);
  EXPECT_NEAR(r / r_a_new, 1.0, 1e-9);
  EXPECT_NEAR(m, std::exp(-dv / 0.05), 1e-15);
  // The coast from the burn to apoapsis is half the new orbit's period. Times agree to 1e-7:
  // each event time is the root of r.v on the step's quintic Hermite interpolant, whose
  // error (~1e-9 in r.v over these steps; slope of r.v about 0.1) sets it.
  const double a_new = 0.5 * (r_p + r_a_new), a_old = 0.5 * (r_p + r_a);
  const double e_old = (r_a - r_p) / (r_a + r_p);
  // Time from true anomaly -90 deg to periapsis on the old orbit (Kepler's equation).
  const double E = -2 * std::atan(std::sqrt((1 - e_old) / (1 + e_old)));
  const double t_peri = -(E - e_old * std::sin(E)) * std::sqrt(a_old * a_old * a_old);
  EXPECT_NEAR(t, t_peri + M_PI * std::sqrt(a_new * a_new * a_new), 1e-7);
}

// The multistep method restarts after the reset (its history dropped): same apoapsis.
TEST(ImpulseEvent, MultistepRestartsAcrossTheBurn) {
  double r, m, t, dv;
  fly<engine::StormerCowell<KeplerWithMass, 10, false>>(r, m, t, dv, 1.0, 1.2, 1.5);
  EXPECT_NEAR(r / 1.5, 1.0, 1e-6);
}
