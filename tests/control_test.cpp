// The Liu 2022 control law, hysteresis switching, shadow events and thrust physics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "models/liu2022_strategy.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "models/constants.hpp"
#include "models/control_liu2022.hpp"
#include "models/lunar_events.hpp"
#include "test_support.hpp"

using namespace perilune;
using models::Vec3;

namespace {

constexpr double kMu = 4902.801056;

models::Liu2022Law random_law(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  models::Liu2022Law law;
  law.target = {1788.0 + 3 * U(rng), 0.001 + 0.0008 * U(rng), (3.0 + U(rng)) * models::constants::kDeg};
  return law;
}

models::OsculatingDetail random_state(std::mt19937_64& rng, Vec3& r, Vec3& v) {
  std::uniform_real_distribution<double> U(0, 1);
  const models::KeplerElements el{1786.0 + 4 * U(rng), 0.003 * U(rng), (2.0 + 2 * U(rng)) * models::constants::kDeg,
                                  6.28 * U(rng), 6.28 * U(rng), 6.28 * U(rng)};
  models::kepler_to_cartesian(el, kMu, r, v);
  return models::cartesian_to_osculating(r, v, kMu);
}

// A shared point-mass-only model set for the dynamics tests (degree 0, no third bodies).
struct PointMassWorld {
  models::GravityField field;
  std::unique_ptr<models::SphericalHarmonicGravity> kernel;
  models::ErfaEphemeris eph;
  std::unique_ptr<models::LunarEnvironment> env;
  double t0 = 946080000.0;  // 2030-01-01 TDB, s since J2000
  PointMassWorld() {
    field.mu_km3s2 = kMu;
    field.radius_km = 1738.0;
    field.resize(2);
    kernel = std::make_unique<models::SphericalHarmonicGravity>(field, 0, 0);
    env = std::make_unique<models::LunarEnvironment>(eph, models::OrientationModel::kIau2009, nullptr, t0 - 86400, t0 + 3 * 86400);
  }
};

}  // namespace

// The direction straight from the state (no angles: engine/split_stormer.hpp's quadrature
// nodes) equals the one through the osculating angles to rounding, also on a circular and an
// equatorial orbit (the conventions at e = 0 and i = 0) and on a polar and retrograde one.
TEST(Liu2022Law, DirectionFromStateEqualsDirectionThroughTheAngles) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 500; ++k) {
    const models::Liu2022Law law = random_law(rng);
    Vec3 r, v;
    const auto osc = random_state(rng, r, v);
    EXPECT_LT((law.direction_from_state(r, v, kMu) - law.direction(osc, r, v)).norm(), 1e-12);
  }
  const models::Liu2022Law law = random_law(rng);
  for (const models::KeplerElements& el : {models::KeplerElements{1788.0, 0.0, 0.05, 1.0, 0.0, 2.0},
                                           models::KeplerElements{1788.0, 0.002, 0.0, 0.0, 1.0, 2.0},
                                           models::KeplerElements{1788.0, 0.002, 1.5707963, 3.0, 1.0, 5.0},
                                           models::KeplerElements{1788.0, 0.001, 2.8, 4.0, 2.0, 0.5}}) {
    Vec3 r, v;
    models::kepler_to_cartesian(el, kMu, r, v);
    const auto osc = models::cartesian_to_osculating(r, v, kMu);
    EXPECT_LT((law.direction_from_state(r, v, kMu) - law.direction(osc, r, v)).norm(), 1e-12) << el.e << " " << el.i;
  }
}

// The shape's estimate route (sqrt on h instead of hypot on its unit vector) gives the same a,
// e, h and eccentricity vector to the bit and the inclination within 2 ulp of pi, on random
// maintained orbits and at i = 0, polar and retrograde. A route that lost the orientation of h
// (e.g. acos(h_z / |h|) near i = 0) fails the equatorial case by orders of magnitude.
TEST(OrbitalElements, ShapeEstimateRouteMatchesTheExactOne) {
  std::mt19937_64 rng(7);
  auto check = [](const Vec3& r, const Vec3& v) {
    const auto a = models::cartesian_to_shape_with_vectors(r, v, kMu);
    const auto b = models::cartesian_to_shape_with_vectors_estimate(r, v, kMu);
    EXPECT_EQ(a.shape.el.a, b.shape.el.a);
    EXPECT_EQ(a.shape.el.e, b.shape.el.e);
    EXPECT_EQ(a.shape.radius, b.shape.radius);
    EXPECT_EQ(a.h, b.h);
    EXPECT_EQ(a.evec, b.evec);
    EXPECT_LE(std::abs(a.shape.el.i - b.shape.el.i), 2 * std::numeric_limits<double>::epsilon() * M_PI) << a.shape.el.i;
  };
  for (int k = 0; k < 2000; ++k) {
    Vec3 r, v;
    random_state(rng, r, v);
    check(r, v);
  }
  for (const double i : {0.0, 1e-9, 0.05, 1.5707963, M_PI / 2, 2.8, M_PI - 1e-9}) {
    Vec3 r, v;
    models::kepler_to_cartesian(models::KeplerElements{1788.0, 0.002, i, 1.0, 0.5, 2.0}, kMu, r, v);
    check(r, v);
  }
}

// The vector form (unit vector along (c_U, c_N, c_W)) equals the study's angle form, and no
// other direction gives a larger F.
TEST(Liu2022Law, VectorFormEqualsAngleFormAndMaximizesF) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> G(0, 1);
  for (int k = 0; k < 500; ++k) {
    const models::Liu2022Law law = random_law(rng);
    Vec3 r, v;
    const auto osc = random_state(rng, r, v);
    const Vec3 d = law.direction(osc, r, v);
    double alpha, beta;
    law.optimal_angles(osc, alpha, beta);
    const Eigen::Matrix3d B = models::unw_basis(r, v);
    const Vec3 from_angles = std::cos(alpha) * std::cos(beta) * B.col(0) + std::sin(alpha) * std::cos(beta) * B.col(1) +
                             std::sin(beta) * B.col(2);
    EXPECT_LT((d - from_angles).norm(), 1e-12);
    const double best = law.objective(osc, B.transpose() * d);
    for (int j = 0; j < 50; ++j) {
      const Vec3 other = Vec3(G(rng), G(rng), G(rng)).normalized();
      EXPECT_LE(law.objective(osc, other), best + 1e-12 * std::abs(best));
    }
  }
}

// Drive a through 5 oscillations of +-4 km around the target with 0.4 km jitter: with
// start 3 km / stop 1 km the hysteresis must give exactly 2 ON and 2 OFF per oscillation.
TEST(Switching, HysteresisDoesNotChatter) {
  PointMassWorld w;
  models::Liu2022Law law;
  law.target = {1788.0, 0.001, 3.0 * models::constants::kDeg};
  models::LunarDynamics dyn(*w.kernel, *w.env, {false, false, false}, w.t0, models::Spacecraft{},
                            models::ShadowModel::kNone, models::Mat3::Identity());
  models::EventLog log;
  models::SwitchingDetector det(dyn, law, log);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> J(-0.4, 0.4);
  auto state = [&](double a) {
    Vec3 r, v;
    models::kepler_to_cartesian({a, 0.001, 3.0 * models::constants::kDeg, 1.0, 0.0, 0.0}, kMu, r, v);
    return dyn.initial_state(r, v);
  };
  double g_prev = det.g(0, state(1788.0));
  for (int k = 1; k <= 5000; ++k) {
    const double a = 1788.0 + 4.0 * std::sin(2 * M_PI * 5 * k / 5000.0) + J(rng);
    const double g = det.g(0, state(a));
    if ((g > 0) != (g_prev > 0)) {
      det.on_event(0, state(a));
      g_prev = det.g(0, state(a));
    } else {
      g_prev = g;
    }
  }
  EXPECT_EQ(log.engine_on_switches, 10);
  EXPECT_EQ(log.engine_off_switches, 10);
}

// Circular 50 km orbit with the Sun in its plane: cylindrical shadow entry/exit events give
// the shadowed fraction asin(R/r)/pi per revolution (within 0.1%).
TEST(Shadow, CylindricalFractionPerRevolution) {
  PointMassWorld w;
  models::LunarDynamics dyn(*w.kernel, *w.env, {false, false, false}, w.t0, models::Spacecraft{},
                            models::ShadowModel::kCylindrical, models::Mat3::Identity());
  dyn.mode().fuel_left = false;
  const double rr = 1788.0;
  const Vec3 s = w.env->at(w.t0).sun_km.normalized();
  const Vec3 n = s.cross(Vec3::UnitZ()).normalized();
  const Vec3 r0 = rr * s, v0 = std::sqrt(kMu / rr) * n.cross(s);
  models::EventLog log;
  struct Recorder final : models::LunarDetector {
    models::CylindricalShadowDetector inner;
    std::vector<double> times;
    Recorder(models::LunarDynamics& d, models::EventLog& l) : inner(d, l) {}
    double g(double t, const models::LunarState& y) override { return inner.g(t, y); }
    engine::EventAction on_event(double t, const models::LunarState& y) override {
      times.push_back(t);
      return inner.on_event(t, y);
    }
  } rec(dyn, log);
  models::LunarDetector* dets[] = {&rec};
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;
  ps.event_time_tol = 1e-9;
  engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics> prop(ps);
  const double period = 2 * M_PI * std::sqrt(rr * rr * rr / kMu) / dyn.units().time_s;
  prop.run(dyn, 0.0, dyn.initial_state(r0, v0), 1.2 * period, dets, {});
  ASSERT_EQ(rec.times.size(), 2u);
  const double fraction = (rec.times[1] - rec.times[0]) / period;
  const double expected = std::asin(1738.0 / rr) / M_PI;
  EXPECT_NEAR(fraction / expected, 1.0, 1e-3);
}

// Tangential thrust on a circular orbit raises a at the Gauss rate 2 sqrt(a^3/mu) T/m.
TEST(Thrust, TangentialThrustFollowsGaussRate) {
  PointMassWorld w;
  models::Liu2022Law law;
  law.target = {1900.0, 0.0, 0.0};
  law.weights = {1.0, 0.0, 0.0};
  models::Spacecraft craft{100.0, 10.0, 20.0, 1000.0};
  models::LunarDynamics dyn(*w.kernel, *w.env, {false, false, false}, w.t0, craft, models::ShadowModel::kNone,
                            models::Mat3::Identity());
  const double a0 = 1788.0;
  Vec3 r0, v0;
  models::kepler_to_cartesian({a0, 0.0, 0.3, 0.0, 0.0, 0.0}, kMu, r0, v0);
  // The law as its strategy flies it: the strategy attaches its thrust direction.
  models::Liu2022Strategy strategy(law, craft.fuel_kg, craft.thrust_mN);
  models::EventLog strategy_log;
  std::vector<std::unique_ptr<models::LunarDetector>> unused;
  strategy.attach(dyn, dyn.initial_state(r0, v0), strategy_log, unused);
  dyn.mode().engine_commanded = true;
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;
  engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics> prop(ps);
  const double period_s = 2 * M_PI * std::sqrt(a0 * a0 * a0 / kMu);
  const auto out = prop.run(dyn, 0.0, dyn.initial_state(r0, v0), period_s / dyn.units().time_s, {}, {});
  const double a1 = dyn.osculating_equatorial(out.y).el.a;
  const double m_mean = 0.5 * (100.0 + dyn.mass_kg(out.y));
  const double a_mid = 0.5 * (a0 + a1);
  const double expected = 2 * std::sqrt(a_mid * a_mid * a_mid / kMu) * (0.02 / m_mean * 1e-3) * period_s;
  EXPECT_NEAR((a1 - a0) / expected, 1.0, 1e-3);
}

// Fuel used equals |T| / (Isp g0) integrated over the thrusting time; control "none" gives
// bit-for-bit the uncontrolled propagation.
TEST(Thrust, FuelBookkeepingAndControlNoneIsUncontrolled) {
  const auto preset = perilune::testing::source_root() / "campaigns/presets/liu2022-maintained-quick.toml";
  const lunar::LunarCampaign c = lunar::load_lunar_campaign(preset);
  const lunar::LunarModels m(c, io::DataPath());
  const auto r = lunar::fly_sample(c, m, 0);
  EXPECT_EQ(r.stop_event, "max_days");
  ASSERT_GT(r.thrust_time_days, 0.1);
  const double expected = r.thrust_time_days * 86400.0 * 0.020 / (1000.0 * models::constants::kG0);
  EXPECT_NEAR(r.fuel_used_kg / expected, 1.0, 1e-6);
  EXPECT_GT(r.burn_count, 0);

  std::string text = c.text;
  text.replace(text.find("law = \"liu2022\""), 15, "law = \"none\"   ");
  const lunar::LunarCampaign none = lunar::parse_lunar_campaign(text, "none.toml");
  std::string bare = text.substr(0, text.find("[spacecraft]")) + text.substr(text.find("[output]"));
  const lunar::LunarCampaign unc = lunar::parse_lunar_campaign(bare, "bare.toml");
  const lunar::LunarModels m2(none, io::DataPath());
  const auto a = lunar::fly_sample(none, m2, 0);
  const auto b = lunar::fly_sample(unc, m2, 0);
  EXPECT_EQ(a.n_steps, b.n_steps);
  EXPECT_EQ(a.lifetime_days, b.lifetime_days);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.fuel_used_kg, 0.0);
}
