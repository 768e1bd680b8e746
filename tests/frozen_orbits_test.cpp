// The averaged zonal + Hill theory of frozen lunar orbits (models/frozen/) against closed
// forms, a brute-force average, a numerically averaged propagation, and the study's figures
// (../shared/reference/frozen-orbits.md, section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "models/frozen/averaged_zonal_hill.hpp"
#include "models/frozen/hill_zonal_dynamics.hpp"
#include "models/orbital_elements.hpp"

using namespace perilune;
using models::AveragedZonalHill;

namespace {

constexpr double kMu = 4902.801076, kRho = 1738.0;
const double kNu = 2 * M_PI / (27.321661 * 86400.0);

std::vector<double> lp150q_cn(int degree) {
  const models::GravityField f = io::load_gravity_model("LP150Q-zonals50.cof", io::DataPath());
  return f.unnormalized_zonals(degree);
}

}  // namespace

// Q_2 = (3 s^2 - 2)/4 and Q_3 = 3 e s (5 s^2 - 4) sin w / 8 (the classical J2, J3 means): the
// equal-step true-anomaly quadrature is exact, so agreement is to rounding (1e-14).
TEST(FrozenOrbits, QuadratureMatchesClosedForms) {
  const AveragedZonalHill m(kMu, kRho, std::vector<double>(11, 1.0), 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> E(0.0, 0.5), S(-1.0, 1.0), W(0.0, 2 * M_PI);
  for (int t = 0; t < 50; ++t) {
    const double e = E(rng), s = S(rng), w = W(rng);
    EXPECT_NEAR(m.q_n(2, e, s, w), (3 * s * s - 2) / 4, 1e-14);
    EXPECT_NEAR(m.q_n(3, e, s, w), 3 * e * s * (5 * s * s - 4) * std::sin(w) / 8, 1e-14);
  }
}

// J2 alone: g' = (3/4) n J2 (rho/a)^2 (4 - 5 s^2)/eta^4 and Omega' = -(3/2) n J2 (rho/a)^2 cos I/eta^4.
TEST(FrozenOrbits, J2RatesAreTheClassicalOnes) {
  const double j2 = 2.0e-4;
  std::vector<double> cn = {0, 0, -j2};
  const AveragedZonalHill m(kMu, kRho, cn, 0.0);
  for (double a : {1788.0, 1861.0, 2500.0})
    for (double e : {0.001, 0.05, 0.3})
      for (double i_deg : {10.0, 45.0, 89.0, 120.0}) {
        const double i = i_deg * M_PI / 180, s = std::sin(i), eta = std::sqrt(1 - e * e), n = std::sqrt(kMu / (a * a * a));
        const double f = n * j2 * (kRho / a) * (kRho / a) / std::pow(eta, 4);
        EXPECT_NEAR(m.argp_rate(a, e, i, 1.0) / (0.75 * f * (4 - 5 * s * s)), 1.0, 1e-12) << a << " " << e << " " << i_deg;
        EXPECT_NEAR(m.node_rate(a, e, i, 1.0) / (-1.5 * f * std::cos(i)), 1.0, 1e-12);
      }
}

// The analytic partials equal central differences of Pt (relative 1e-7: the differences'
// truncation error).
TEST(FrozenOrbits, AnalyticPartialsMatchDifferences) {
  const AveragedZonalHill m(kMu, kRho, lp150q_cn(50), kNu);
  const double a = 1861.0, e = 0.03, s = 0.7, w = 1.1, h = 1e-6;
  const auto p = m.pt(a, e, s, w);
  EXPECT_NEAR(p.de, (m.pt(a, e + h, s, w).value - m.pt(a, e - h, s, w).value) / (2 * h), 1e-7 * std::abs(p.de) + 1e-12);
  EXPECT_NEAR(p.ds, (m.pt(a, e, s + h, w).value - m.pt(a, e, s - h, w).value) / (2 * h), 1e-7 * std::abs(p.ds) + 1e-12);
  EXPECT_NEAR(p.dw, (m.pt(a, e, s, w + h).value - m.pt(a, e, s, w - h).value) / (2 * h), 1e-7 * std::abs(p.dw) + 1e-14);
}

// Brute force: the zonal potential averaged over 20,000 equal steps in mean anomaly (Kepler's
// equation solved at each) equals the true-anomaly quadrature to 1e-9 relative.
TEST(FrozenOrbits, QuadratureEqualsMeanAnomalyAverage) {
  const int N = 20;
  const std::vector<double> cn = lp150q_cn(N);
  const AveragedZonalHill m(kMu, kRho, cn, 0.0);
  const double a = 1861.0, e = 0.2, i = 0.9, w = 0.7;
  double sum = 0;
  const int K = 20000;
  for (int k = 0; k < K; ++k) {
    const double M = 2 * M_PI * k / K;
    double E = M;
    for (int it = 0; it < 50; ++it) E -= (E - e * std::sin(E) - M) / (1 - e * std::cos(E));
    const double f = 2 * std::atan2(std::sqrt(1 + e) * std::sin(E / 2), std::sqrt(1 - e) * std::cos(E / 2));
    const double r = a * (1 - e * std::cos(E)), u = std::sin(i) * std::sin(f + w);
    double p0 = 1, p1 = u, z = 0;
    for (int n = 1; n < N; ++n) {
      const double p2 = ((2 * n + 1) * u * p1 - n * p0) / (n + 1);
      p0 = p1;
      p1 = p2;
      z += kMu / r * cn[static_cast<std::size_t>(n + 1)] * std::pow(kRho / r, n + 1) * p1;
    }
    sum += z;
  }
  const double brute = sum / K;
  EXPECT_NEAR(m.pt(a, e, std::sin(i), w).value / brute, 1.0, 1e-9);
}

namespace {

// Kepler plus zonals J2..JN in an inertial frame (z along the Moon's pole): the full model
// whose numerically averaged element rates the theory predicts (Earth off).
struct ZonalSystem {
  static constexpr int kDim = 6;
  static constexpr int kSecondOrderDim = 3;
  std::vector<double> cn;
  void derivative(double, const engine::Vec<6>& y, engine::Vec<6>& dy) const {
    const models::ZonalField f{kMu, kRho, cn};
    dy.head<3>() = y.segment<3>(3);
    dy.segment<3>(3) = f.acceleration(y.head<3>());
  }
};

}  // namespace

// A 60-day propagation of the full zonal model (LP150Q 2..9, about 700 revolutions) against
// the averaged flow integrated over the same time (RK4 on e, w, I, Omega at fixed a, with
// de/dt = -(eta/(L e)) dPt/dw, dI/dt = cos I/(G sin I) dPt/dw): the osculating elements
// averaged over the last day (12 revolutions) agree with the averaged ones at that time to 2%
// of their change over the run (short-period terms and the mean-osculating offset remain).
TEST(FrozenOrbits, AveragedFlowMatchesAPropagatedOrbit) {
  ZonalSystem sys{lp150q_cn(9)};
  const AveragedZonalHill m(kMu, kRho, sys.cn, 0.0);
  const double a = 1861.0, e0 = 0.04, i0 = 0.6, w0 = 1.0, h0 = 0.3, day = 86400.0, T = 60 * day;
  Eigen::Vector3d r, v;
  models::kepler_to_cartesian({a, e0, i0, h0, w0, 0.0}, kMu, r, v);
  engine::Vec<6> y;
  y << r, v;
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-11;
  ps.initial_step = 10.0;
  engine::Propagator<engine::Rkf78Tableau, ZonalSystem> prop(ps);
  const double t_avg = T - day;
  y = prop.run(sys, 0.0, y, t_avg, {}, {}).y;
  double e_sum = 0, w_sum = 0, i_sum = 0, h_sum = 0;
  const int K = 500;
  double w_ref = std::nan(""), h_ref = std::nan("");
  for (int k = 0; k < K; ++k) {
    y = prop.run(sys, t_avg + k * day / K, y, t_avg + (k + 1) * day / K, {}, {}).y;
    const auto o = models::cartesian_to_osculating(y.head<3>(), y.segment<3>(3), kMu).el;
    if (std::isnan(w_ref)) w_ref = o.argp, h_ref = o.raan;
    e_sum += o.e, i_sum += o.i, h_sum += h_ref + std::remainder(o.raan - h_ref, 2 * M_PI);
    w_sum += w_ref + std::remainder(o.argp - w_ref, 2 * M_PI);
  }
  // The averaged flow, RK4 with 0.01-day steps, to the middle of the last day.
  const double L = std::sqrt(kMu * a);
  auto rates = [&](const std::array<double, 4>& x) {  // e, w, I, Omega
    const double e = x[0], w = x[1], i = x[2], eta = std::sqrt(1 - e * e), G = L * eta;
    const double gdot = m.g_momentum_rate(a, e, i, w);
    return std::array<double, 4>{-eta / (L * e) * gdot, m.argp_rate(a, e, i, w), std::cos(i) / (G * std::sin(i)) * gdot,
                                 m.node_rate(a, e, i, w)};
  };
  std::array<double, 4> x = {e0, w0, i0, h0};
  const double h = 0.01 * day;
  for (double t = 0; t < T - 0.5 * day - 1e-6; t += h) {
    auto add = [&](const std::array<double, 4>& b, const std::array<double, 4>& d, double f) {
      std::array<double, 4> o;
      for (int k = 0; k < 4; ++k) o[k] = b[k] + f * d[k];
      return o;
    };
    const auto k1 = rates(x), k2 = rates(add(x, k1, h / 2)), k3 = rates(add(x, k2, h / 2)), k4 = rates(add(x, k3, h));
    for (int k = 0; k < 4; ++k) x[k] += h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
  }
  EXPECT_NEAR(e_sum / K, x[0], 0.02 * std::abs(x[0] - e0)) << "e: propagated " << e_sum / K << ", averaged " << x[0];
  EXPECT_NEAR(std::remainder(w_sum / K - x[1], 2 * M_PI), 0.0, 0.02 * std::abs(x[1] - w0)) << "w";
  EXPECT_NEAR(std::remainder(h_sum / K - x[3], 2 * M_PI), 0.0, 0.02 * std::abs(x[3] - h0)) << "Omega";
  EXPECT_NEAR(i_sum / K, x[2], 0.02 * std::abs(x[2] - i0) + 1e-4) << "I";
}

// The study's case, a = 1861 km, LP150Q 50x0 + Hill: the frozen orbit at I = 84 deg (e 0.0036,
// w 90, stable), the circular frozen orbits at 84.5 and 49.6 deg (within 0.05 deg, as an
// independent implementation found), and Table 1's argument of periapsis and stability exactly
// with e within 0.008 (the reference treats Table 1's e as loose).
TEST(FrozenOrbits, StudyCaseAt1861Km) {
  const AveragedZonalHill m(kMu, kRho, lp150q_cn(50), kNu);
  const double a = 1861.0, e_imp = 1 - kRho / a;
  auto non_impact = [&](double i_deg) {
    std::vector<models::FrozenOrbit> out;
    for (const auto& o : models::frozen_orbits(m, a, i_deg, 1.25 * e_imp, 300))
      if (!o.impact) out.push_back(o);
    return out;
  };
  const auto at84 = non_impact(84.0);
  ASSERT_EQ(at84.size(), 1u);
  EXPECT_NEAR(at84[0].e, 0.0036, 1e-4);
  EXPECT_EQ(at84[0].argp_deg, 90.0);
  EXPECT_TRUE(at84[0].stable);
  auto A = [&](double i_deg) { return m.frozen_function(a, 0.0, i_deg * M_PI / 180); };
  for (double c : {84.5, 49.6}) EXPECT_LT(A(c - 0.05) * A(c + 0.05), 0.0) << "no circular frozen orbit within 0.05 deg of " << c;
  struct Row {
    double i, e, w;
    bool stable;
  };
  for (const Row& t : {Row{10, 0.0388, 90, true}, Row{59, 0.0504, 270, false}, Row{80, 0.0177, 90, true}}) {
    const auto f = non_impact(t.i);
    ASSERT_EQ(f.size(), 1u) << t.i;
    EXPECT_NEAR(f[0].e, t.e, 0.008) << t.i;
    EXPECT_EQ(f[0].argp_deg, t.w) << t.i;
    EXPECT_EQ(f[0].stable, t.stable) << t.i;
  }
}

// The rotating Hill + zonal model conserves its Jacobi integral: a 30-day run at a = 1861 km,
// I = 84 deg (LP150Q 50x0 + Hill, RKF7(8) at 1e-13 in km and s, about 360 revolutions) keeps
// C to 1e-9 relative (at 1e-12 the drift was 5.4e-9: integration error, it falls with the
// tolerance).
TEST(FrozenOrbits, HillZonalModelConservesItsJacobiIntegral) {
  const models::HillZonalDynamics d(models::ZonalField{kMu, kRho, lp150q_cn(50)}, kNu);
  Eigen::Vector3d r, v;
  models::kepler_to_cartesian({1861.0, 0.0036, 84.0 * M_PI / 180, 0.0, M_PI / 2, 0.0}, kMu, r, v);
  const auto y0 = d.from_inertial(r, v);
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-13;
  ps.initial_step = 10.0;
  engine::Propagator<engine::Rkf78Tableau, models::HillZonalDynamics> prop(ps);
  models::HillZonalDynamics sys = d;
  const auto out = prop.run(sys, 0.0, y0, 30 * 86400.0, {}, {});
  RecordProperty("jacobi_relative_drift", std::to_string(d.jacobi(out.y) / d.jacobi(y0) - 1.0));
  EXPECT_NEAR(d.jacobi(out.y) / d.jacobi(y0), 1.0, 1e-9);
}
