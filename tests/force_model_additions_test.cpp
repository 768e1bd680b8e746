// The force-model terms the impulsive station-keeping study adds (solar radiation pressure
// with the Moon and the Earth as occulters, the degree-2 solid tide) and the integrator's
// error relative to the state, each against a value computed another way.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/error_control.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "models/constants.hpp"
#include "models/shadow.hpp"
#include "models/solar_radiation_pressure.hpp"
#include "models/solid_tide.hpp"
#include "models/spherical_harmonic_gravity.hpp"

using namespace perilune;
using models::Vec3;

namespace {

constexpr double kAu = 149597870.7;  // km

// Lit fraction by brute force: the share of a fine polar grid over the Sun's disc whose rays
// from r miss every occulting sphere (centre, radius). Independent of the lens formula.
double lit_by_rays(const Vec3& r, const Vec3& sun, const std::vector<std::pair<Vec3, double>>& occulters) {
  const Vec3 w = (sun - r).normalized();
  const Vec3 u = w.unitOrthogonal(), v = w.cross(u);
  const int n_r = 300, n_t = 600;
  double lit = 0.0, total = 0.0;
  for (int i = 0; i < n_r; ++i) {
    const double rho = (i + 0.5) / n_r;  // fraction of the solar radius, area weight rho
    for (int j = 0; j < n_t; ++j) {
      const double th = 2 * M_PI * (j + 0.5) / n_t;
      const Vec3 p = sun + models::constants::kRadiusSun * rho * (std::cos(th) * u + std::sin(th) * v);
      const Vec3 ray = (p - r).normalized();
      bool blocked = false;
      for (const auto& [c, R] : occulters) {
        const double along = (c - r).dot(ray);
        if (along > 0 && ((c - r) - along * ray).norm() < R) blocked = true;
      }
      total += rho;
      if (!blocked) lit += rho;
    }
  }
  return lit / total;
}

}  // namespace

// The reference's luminosity gives its "about 1365 W/m^2 at 1 au" and, with A/m = 0.02 m^2/kg
// and Cr = 1, "about 9e-8 m/s^2"; the push points away from the Sun.
TEST(SolarRadiationPressure, FluxAtOneAuAndTheStudysAcceleration) {
  const double flux = models::kSolarLuminosityW / (4 * M_PI * std::pow(kAu * 1e3, 2));
  EXPECT_NEAR(flux, 1365.0, 1.0);
  EXPECT_NEAR(models::solar_radiation_pressure_npm2(kAu), flux / models::kSpeedOfLightMps, 1e-18);
  const Vec3 sun(kAu, 0, 0), earth(0, 384400.0, 0), r(0, 0, 1800.0);  // over the pole: lit
  const Vec3 a = models::srp_acceleration(r, sun, earth, 0.02) * 1e3;  // m/s^2
  EXPECT_NEAR(a.norm(), 0.02 * flux / models::kSpeedOfLightMps * std::pow(kAu / (r - sun).norm(), 2), 1e-20);
  EXPECT_NEAR(a.norm(), 9.1e-8, 0.1e-8);
  EXPECT_GT(a.normalized().dot((r - sun).normalized()), 1.0 - 1e-15);
}

// Umbra behind the Moon, umbra behind the Earth, and penumbrae of each (and of both at once)
// against the ray-traced share of the solar disc (grid error ~1e-3).
TEST(SolarRadiationPressure, MoonAndEarthShadowsMatchRayTracing) {
  using models::constants::kRadiusEarth;
  using models::constants::kRadiusMoon;
  const Vec3 sun(kAu, 0, 0);
  const Vec3 earth_far(0, 384400.0, 0);
  EXPECT_EQ(models::srp_lit_fraction(Vec3(-1800, 0, 0), sun, earth_far), 0.0);
  EXPECT_EQ(models::srp_lit_fraction(Vec3(1800, 0, 0), sun, earth_far), 1.0);
  // Earth between the Sun and the Moon (a lunar eclipse): a spacecraft on the Moon's day side
  // is in the Earth's umbra.
  const Vec3 earth_eclipse(384400.0, 0, 0);
  EXPECT_EQ(models::srp_lit_fraction(Vec3(1800, 0, 0), sun, earth_eclipse), 0.0);
  const auto moon = std::make_pair(Vec3(Vec3::Zero()), kRadiusMoon);
  // Penumbra of the Moon: the Sun's apparent radius is ~0.267 deg, the Moon's at 1800 km ~75 deg;
  // walk the spacecraft through the shadow edge on the night side.
  for (double off : {1736.0, 1737.0, 1738.0, 1739.0, 1740.0}) {  // lit fractions ~0.03 to ~0.97
    const Vec3 r(-std::sqrt(1800.0 * 1800.0 - off * off), off, 0);
    const double want = lit_by_rays(r, sun, {moon});
    EXPECT_NEAR(models::srp_lit_fraction(r, sun, earth_far), want, 2e-3) << "offset " << off;
  }
  // Penumbra of the Earth during a partial lunar eclipse: the Earth's penumbra at the Moon's
  // distance spans 4600 to 8200 km off the axis (lit fractions 0.13, 0.68, 0.99 here).
  for (double off : {5200.0, 6800.0, 8000.0}) {
    const Vec3 earth(384400.0, -off, 0);
    const Vec3 r(1800, 0, 0);
    const double want = lit_by_rays(r, sun, {moon, {earth, kRadiusEarth}});
    EXPECT_NEAR(models::srp_lit_fraction(r, sun, earth), want, 2e-3) << "offset " << off;
  }
}

// The direct gradient against the IERS (2010) eq. 6.6 route: dC2m, dS2m from the tide-raising
// body's body-frame latitude and longitude, then the degree-2 field through the spherical-
// harmonic kernel (C00 = 0: the perturbation only).
TEST(SolidTide, DirectGradientEqualsTheIersCoefficientRoute) {
  const double mu = 4902.800066, R = 1738.0, k2 = 0.024116;
  for (const Vec3& body : {Vec3(-250000.0, 280000.0, 60000.0), Vec3(1.0e8, -1.1e8, 2.0e7)}) {
    const double mu_j = body.norm() < 1e6 ? models::constants::kMuEarth : models::constants::kMuSun;
    const double rj = body.norm(), sphi = body.z() / rj, cphi = std::sqrt(1 - sphi * sphi), lam = std::atan2(body.y(), body.x());
    const double K = k2 / 5.0 * (mu_j / mu) * std::pow(R / rj, 3);
    const double P[3] = {std::sqrt(5.0) * 0.5 * (3 * sphi * sphi - 1), std::sqrt(15.0) * sphi * cphi, std::sqrt(15.0) / 2 * cphi * cphi};
    models::GravityField f;
    f.mu_km3s2 = mu;
    f.radius_km = R;
    f.resize(2);
    f.C[0] = 0.0;
    for (int m = 0; m <= 2; ++m) {
      f.C[models::GravityField::index(2, m)] = K * P[m] * std::cos(m * lam);
      f.S[models::GravityField::index(2, m)] = K * P[m] * std::sin(m * lam);
    }
    if (mu_j == models::constants::kMuEarth) {
      EXPECT_GT(std::abs(f.c(2, 0)), 5e-9);  // "a few 1e-8 in C2m" (the reference)
      EXPECT_LT(std::abs(f.c(2, 0)), 1e-7);
    }
    const models::SphericalHarmonicGravity g(f, 2, 2);
    auto ws = g.make_workspace();
    for (const Vec3& r : {Vec3(1788, 0, 0), Vec3(300, -1200, 1250), Vec3(0, 0, -1760)}) {
      const Vec3 want = g.acceleration(r, ws);
      const Vec3 got = models::solid_tide_acceleration(r, body, mu_j, k2, R);
      EXPECT_LT((got - want).norm(), 1e-12 * want.norm()) << got.transpose() << " vs " << want.transpose();
    }
  }
}

// Error relative to the state: position and velocity blocks scaled by |r| and |v|, the rest
// by itself, the absolute floor where the state is small.
TEST(ErrorControl, StateRelativeNormScalesEachBlockByItsMagnitude) {
  engine::Vec<7> y, e;
  y << 3.0, 4.0, 0.0, 0.0, 0.6, 0.8, 0.5;
  e << 0, 0, 5e-13, 0, 0, 0, 0;  // the z error of a position of norm 5
  engine::ErrorControl ec{1e-13, 0.0, engine::ErrorNorm::kStateRelative};
  EXPECT_DOUBLE_EQ((engine::scaled_error_norm<7, 3>(e, y, ec)), 1.0);
  e << 0, 0, 0, 2e-13, 0, 0, 0;  // velocity of norm 1
  EXPECT_DOUBLE_EQ((engine::scaled_error_norm<7, 3>(e, y, ec)), 2.0);
  e << 0, 0, 0, 0, 0, 0, 1e-13;  // mass 0.5
  EXPECT_DOUBLE_EQ((engine::scaled_error_norm<7, 3>(e, y, ec)), 2.0);
  ec.absolute = 1e-12;  // the floor dominates every scale here
  EXPECT_DOUBLE_EQ((engine::scaled_error_norm<7, 3>(e, y, ec)), 0.1);
  // The mixed norm is the old one: tol (1 + |y_i|).
  ec = {1e-13, 0.0, engine::ErrorNorm::kMixed};
  EXPECT_DOUBLE_EQ((engine::scaled_error_norm<7, 3>(e, y, ec)), 1.0 / 1.5);
}

namespace {
struct Kepler {
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  void derivative(double, const engine::Vec<6>& y, engine::Vec<6>& dy) const {
    const double r = y.head<3>().norm();
    dy.head<3>() = y.tail<3>();
    dy.tail<3>() = -y.head<3>() / (r * r * r);
  }
};
}  // namespace

// The study's settings on a two-body orbit (e = 0.3, ten revolutions): relative 1e-13 with the
// 1e-13 floor returns to the start within 1e-10 of the orbit's size; no step exceeds the limit.
TEST(ErrorControl, StudySettingsFlyKeplerWithinTheirToleranceAndStepLimit) {
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.absolute_tolerance = 1e-13;
  ps.error_norm = engine::ErrorNorm::kStateRelative;
  ps.initial_step = 0.01;
  ps.max_step = 0.1;
  engine::Propagator<engine::Rkf78Tableau, Kepler> prop(ps);
  Kepler k;
  const double e = 0.3, a = 1.0;
  engine::Vec<6> y0;
  y0 << a * (1 - e), 0, 0, 0, std::sqrt((1 + e) / (a * (1 - e))), 0;
  const double T = 2 * M_PI;
  struct MaxStep final : engine::StepHandler<6, 3> {
    double longest = 0;
    void on_step(const engine::HermiteSegment<6, 3>& s) override { longest = std::max(longest, s.t1 - s.t0); }
  } h;
  engine::StepHandler<6, 3>* hs[] = {&h};
  const auto out = prop.run(k, 0.0, y0, 10 * T, std::span<engine::EventDetector<6>* const>{}, hs);
  ASSERT_EQ(out.status, engine::PropagationStatus::kReachedEnd);
  EXPECT_LT((out.y.template head<3>() - y0.template head<3>()).norm(), 1e-10);
  EXPECT_LE(h.longest, 0.1 * (1 + 1e-12));
  EXPECT_GE(out.stats.n_steps, static_cast<long>(10 * T / 0.1));
}
