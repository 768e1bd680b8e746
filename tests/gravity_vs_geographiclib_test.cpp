// The Pines kernel against GeographicLib's SphericalHarmonic (Clenshaw summation, an
// independent implementation of the same fully normalized series).
//
// Tolerance 1e-12 relative on the acceleration at degree 165: both sum ~14,000 terms of
// magnitude <= 1e-4 of the central term in double precision, so their round-off differs
// by ~1e-15..1e-14; 1e-12 leaves room for the poles and the surface while still catching
// any wrong normalization factor (which shows up at 1e-6 or worse).
#include <GeographicLib/SphericalHarmonic.hpp>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "models/spherical_harmonic_gravity.hpp"
#include "test_support.hpp"

namespace {

using perilune::models::GravityField;
using perilune::models::SphericalHarmonicGravity;

struct Reference {
  std::vector<double> C, S;
  GeographicLib::SphericalHarmonic sh;
  double mu, a;
  Reference(const GravityField& f, int N) : mu(f.mu_km3s2), a(f.radius_km) {
    f.column_major(N, C, S);
    sh = GeographicLib::SphericalHarmonic(C, S, N, a, GeographicLib::SphericalHarmonic::FULL);
  }
  Eigen::Vector3d accel(const Eigen::Vector3d& r, double* pot) const {
    double gx, gy, gz;
    const double v = sh(r.x(), r.y(), r.z(), gx, gy, gz);
    // GeographicLib's sum is V = sum q^(n+1) ...; the potential is (mu/a) V.
    const double k = mu / a;
    if (pot) *pot = k * v;
    return {k * gx, k * gy, k * gz};
  }
};

std::vector<Eigen::Vector3d> random_points(int count, double radius, double h_min, double h_max,
                                           unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), H(h_min, h_max);
  std::vector<Eigen::Vector3d> pts;
  // Both poles and points 1e-9 rad from them first.
  for (double h : {h_min, h_max}) {
    pts.emplace_back(0, 0, radius + h);
    pts.emplace_back(0, 0, -(radius + h));
    pts.emplace_back(1e-9 * (radius + h), 0, radius + h);
  }
  while (static_cast<int>(pts.size()) < count) {
    Eigen::Vector3d d(U(rng), U(rng), U(rng));
    if (d.norm() > 1.0 || d.norm() < 1e-3) continue;
    pts.push_back(d.normalized() * (radius + H(rng)));
  }
  return pts;
}

double max_rel_error(const GravityField& f, int N, int count, double* pot_err = nullptr) {
  Reference ref(f, N);
  SphericalHarmonicGravity kernel(f, N, N);
  auto ws = kernel.make_workspace();
  double worst = 0.0, worst_pot = 0.0;
  for (const auto& p : random_points(count, f.radius_km, 0.0, 200.0, 42 + N)) {
    double u_ref = 0.0, u = 0.0;
    const Eigen::Vector3d g_ref = ref.accel(p, &u_ref);
    const Eigen::Vector3d g = kernel.acceleration(p, ws, &u);
    worst = std::max(worst, (g - g_ref).norm() / g_ref.norm());
    worst_pot = std::max(worst_pot, std::abs(u - u_ref) / std::abs(u_ref));
  }
  if (pot_err) *pot_err = worst_pot;
  return worst;
}

TEST(GravityVsGeographicLib, Lp165pDegree165AtThousandPointsIncludingPoles) {
  double pot_err = 0.0;
  const double err = max_rel_error(perilune::testing::lp165p(), 165, 1200, &pot_err);
  RecordProperty("max_rel_accel_error", std::to_string(err));
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(pot_err, 1e-12);
}

TEST(GravityVsGeographicLib, LowDegreesAgreeToo) {
  for (int N : {2, 3, 8, 20, 50}) {
    EXPECT_LT(max_rel_error(perilune::testing::lp165p(), N, 300), 1e-12) << "degree " << N;
  }
}

// A synthetic field at degree 1200 (GRGM1200A's size) with Kaula-rule random coefficients:
// the recursion must stay finite and accurate there too.
TEST(GravityVsGeographicLib, SyntheticDegree1200StaysAccurate) {
  GravityField f;
  f.name = "synthetic1200";
  f.mu_km3s2 = 4902.8;
  f.radius_km = 1738.0;
  const int N = 1200;
  f.resize(N);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> G(0.0, 1.0);
  for (int n = 2; n <= N; ++n)
    for (int m = 0; m <= n; ++m) {
      const double kaula = 2.5e-4 / (static_cast<double>(n) * n);
      f.C[GravityField::index(n, m)] = kaula * G(rng);
      f.S[GravityField::index(n, m)] = m ? kaula * G(rng) : 0.0;
    }
  Reference ref(f, N);
  SphericalHarmonicGravity kernel(f, N, N);
  auto ws = kernel.make_workspace();
  double worst = 0.0;
  for (const auto& p : random_points(40, f.radius_km, 0.0, 200.0, 99)) {
    const Eigen::Vector3d g_ref = ref.accel(p, nullptr);
    const Eigen::Vector3d g = kernel.acceleration(p, ws);
    ASSERT_TRUE(g.allFinite());
    worst = std::max(worst, (g - g_ref).norm() / g_ref.norm());
  }
  EXPECT_LT(worst, 1e-11);
}

// The acceleration is the gradient of the potential: central differences of U with step
// 1 m (error ~ h^2 U''' ~ 1e-13 relative) must match to 1e-8 (round-off of U/h dominates).
TEST(GravityKernel, AccelerationIsGradientOfPotential) {
  const auto& f = perilune::testing::lp165p();
  SphericalHarmonicGravity kernel(f, 165, 165);
  auto ws = kernel.make_workspace();
  const double h = 1e-3;  // km
  for (const auto& p : random_points(60, f.radius_km, 10.0, 100.0, 5)) {
    const Eigen::Vector3d g = kernel.acceleration(p, ws);
    Eigen::Vector3d fd;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[k] = h;
      double up = 0, um = 0;
      kernel.acceleration(p + dp, ws, &up);
      kernel.acceleration(p - dp, ws, &um);
      fd[k] = (up - um) / (2 * h);
    }
    EXPECT_LT((fd - g).norm() / g.norm(), 1e-8);
  }
}

// The block width (8 orders per AVX-512 vector, 4 per AVX2 one) changes which orders share a
// register, never the operations of one order or the order of the final sum: acceleration,
// potential and the per-order sums the surrogate build uses are equal to the bit, at full
// degree and at orders that leave a partly filled last block (165x100: 101 orders).
TEST(GravityKernel, LaneWidthDoesNotChangeABit) {
  if (SphericalHarmonicGravity::widest_lanes() < 8) GTEST_SKIP() << "this CPU runs 4 lanes only (no AVX-512)";
  const auto& f = perilune::testing::lp165p();
  for (const auto& [n, m] : {std::pair{165, 165}, std::pair{165, 100}, std::pair{20, 20}, std::pair{7, 2}}) {
    const SphericalHarmonicGravity k4(f, n, m, 4), k8(f, n, m, 8);
    ASSERT_EQ(k4.lanes(), 4);
    ASSERT_EQ(k8.lanes(), 8);
    auto w4 = k4.make_workspace(), w8 = k8.make_workspace();
    int differing = 0;
    for (const auto& p : random_points(400, f.radius_km, 0.0, 200.0, 11)) {
      double u4 = 0, u8 = 0;
      const Eigen::Vector3d a4 = k4.acceleration(p, w4, &u4), a8 = k8.acceleration(p, w8, &u8);
      differing += a4 != a8 || u4 != u8;
      SphericalHarmonicGravity::OrderSums s4, s8;
      const double inv_r = 1.0 / p.norm();
      k4.order_sums(f.radius_km * inv_r, p.z() * inv_r, s4);
      k8.order_sums(f.radius_km * inv_r, p.z() * inv_r, s8);
      const Eigen::Vector3d b4 = k4.acceleration_from_sums(s4, p.x() * inv_r, p.y() * inv_r, inv_r, w4);
      const Eigen::Vector3d b8 = k8.acceleration_from_sums(s8, p.x() * inv_r, p.y() * inv_r, inv_r, w8);
      differing += b4 != b8;
    }
    EXPECT_EQ(differing, 0) << n << "x" << m;
  }
}

TEST(GravityKernel, EightLanesAreRefusedWhereTheCpuLacksThem) {
  const auto& f = perilune::testing::lp165p();
  EXPECT_THROW(SphericalHarmonicGravity(f, 20, 20, 5), std::invalid_argument);
  if (SphericalHarmonicGravity::widest_lanes() == 8) GTEST_SKIP() << "this CPU has AVX-512";
  EXPECT_THROW(SphericalHarmonicGravity(f, 20, 20, 8), std::invalid_argument);
}

TEST(GravityKernel, RejectsDegreeAboveTheFile) {
  const auto& f = perilune::testing::lp165p();
  EXPECT_THROW(SphericalHarmonicGravity(f, 166, 166), std::invalid_argument);
  EXPECT_THROW(SphericalHarmonicGravity(f, 50, 60), std::invalid_argument);
}

}  // namespace
