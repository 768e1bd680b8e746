// The gravity surrogate against the exact kernel it replaces: worst acceleration error in
// the shell (goal of the performance issue: < 1e-9 m/s^2), at the poles and across the
// longitude seam, exact fallback outside the shell, the disk cache (round trip, key
// mismatch), a 1-day propagation (< 1 m from the exact run), and the campaign keys.
// Degree 40 on a thin shell keeps the build to a few seconds; degree 165 and the default
// spacing are measured by bench/surrogate_bench (docs/performance.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "io/surrogate_cache.hpp"
#include "models/gravity_surrogate.hpp"
#include "models/lunar_dynamics.hpp"
#include "models/orbital_elements.hpp"
#include "test_support.hpp"

using namespace perilune;

namespace {

constexpr int kDegree = 40;
constexpr double kBound = 1e-12;  // km/s^2 = 1e-9 m/s^2, the accuracy goal

const models::SphericalHarmonicGravity& exact() {
  static const models::SphericalHarmonicGravity k(perilune::testing::lp165p(), kDegree, kDegree);
  return k;
}

const models::GravitySurrogate& surrogate() {
  // A spacing measured to suffice for degree 40 at 40-60 km (bench/surrogate_bench --quick).
  static const models::GravitySurrogate s(exact(), models::uniform_surrogate_spec(1738.0, 40.0, 60.0, 5.0, 420));
  return s;
}

}  // namespace

TEST(GravitySurrogate, WorstErrorInTheShellIsBelowTheGoal) {
  EXPECT_LT(surrogate().max_error(20000, 3), kBound);
  // And it is an approximation, not a copy of the exact kernel (the test can fail).
  EXPECT_GT(surrogate().max_error(2000, 4), 1e-18);
}

// The build runs the degree recursion once per latitude row (SphericalHarmonicGravity::
// order_sums) instead of at every point. The stored floats must be the floats of the
// point-by-point exact evaluation except where the two paths' last-bit differences (the
// rounding of |p|, multiply-adds contracted differently) move a float across a rounding
// boundary: then by one float ulp, or by at most 1e-17 km/s^2 for components that are small
// differences of ~1e-3 km/s^2 terms (a double ulp of those is 2e-19 km/s^2); in at most 1 of
// 10,000 floats (measured: 1 of 126,480 here, 1,978 of 50.6 million at degree 165).
TEST(GravitySurrogate, RowBuildEqualsThePointByPointExactKernel) {
  const models::GravitySurrogate& sg = surrogate();
  auto ws = exact().make_workspace();
  std::size_t values = 0, differ = 0;
  double worst = 0.0;
  const auto& levels = sg.levels();
  for (std::size_t i = 0; i < levels.size(); i += 3) {
    const auto& l = levels[i];
    const double r = sg.spec().r0_km() + static_cast<double>(i) * sg.spec().dr_km;
    for (int j = 0; j < l.nlat; j += 7) {  // ghost rows beyond both poles included
      const double lat = -0.5 * M_PI + (j - models::GravitySurrogate::kHalf + 0.5) * l.h;
      for (int k = 0; k < l.nlon; k += 5) {
        const double lon = (k - models::GravitySurrogate::kHalf) * l.h;
        const Eigen::Vector3d p = r * Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
        const double rr = p.squaredNorm();  // the central term as the surrogate subtracts it
        const Eigen::Vector3d d = exact().acceleration(p, ws) - (-exact().mu() / (rr * std::sqrt(rr))) * p;
        const float* stored = sg.values() + l.offset + (static_cast<std::size_t>(j) * l.nlon + k) * 3;
        for (int c = 0; c < 3; ++c, ++values) {
          const float want = static_cast<float>(d[c]);
          if (stored[c] == want) continue;
          ++differ;
          const bool one_ulp = stored[c] == std::nextafter(want, 1.0f) || stored[c] == std::nextafter(want, -1.0f);
          worst = std::max(worst, one_ulp ? 0.0 : std::abs(static_cast<double>(stored[c]) - d[c]));
        }
      }
    }
  }
  EXPECT_GT(values, 10000u);
  EXPECT_LE(differ, values / 10000) << differ << " of " << values << " stored floats differ";
  EXPECT_LT(worst, 1e-17) << "km/s^2 off, more than one float ulp";
}

// order_sums + acceleration_from_sums is acceleration() split in two: given rho, u, s, t and
// 1/r formed as acceleration() forms them, the same value up to the last bit of a component
// (measured: at most 5e-19 relative to the acceleration's size).
TEST(GravitySurrogate, OrderSumsReproduceTheExactKernel) {
  auto ws = exact().make_workspace();
  models::SphericalHarmonicGravity::OrderSums sums;
  for (double lat_deg : {-90.0, -63.0, -1.0, 0.0, 27.0, 89.9, 90.0}) {
    for (double lon_deg : {0.0, 33.0, 180.0, 271.5}) {
      const double la = lat_deg * M_PI / 180, lo = lon_deg * M_PI / 180;
      const Eigen::Vector3d p = 1788.0 * Eigen::Vector3d(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
      const double inv_r = 1.0 / std::sqrt(p.squaredNorm());
      exact().order_sums(exact().radius() * inv_r, p.z() * inv_r, sums);
      const Eigen::Vector3d a = exact().acceleration_from_sums(sums, p.x() * inv_r, p.y() * inv_r, inv_r, ws);
      const Eigen::Vector3d b = exact().acceleration(p, ws);
      EXPECT_LT((a - b).norm(), 1e-17 * b.norm()) << lat_deg << " " << lon_deg;
    }
  }
}

// The surrogate build combines a row's points in SIMD lanes (row_from_sums); each must equal the
// per-point acceleration_from_sums to the bit, at both block widths, at full order and at orders
// that leave a partly filled block, for row lengths that leave a short last chunk of points.
TEST(GravitySurrogate, RowOfPointsEqualsThePointByPointCombination) {
  const auto& f = perilune::testing::lp165p();
  std::vector<int> widths = {4};
  if (models::SphericalHarmonicGravity::widest_lanes() == 8) widths.push_back(8);
  for (const int lanes : widths) {
    for (const auto& [n, m] : {std::pair{40, 40}, std::pair{165, 165}, std::pair{60, 37}}) {
      const models::SphericalHarmonicGravity k(f, n, m, lanes);
      auto ws = k.make_workspace();
      models::SphericalHarmonicGravity::OrderSums sums;
      int differing = 0, points = 0;
      for (double lat_deg : {-90.3, -63.0, 0.0, 27.0, 89.9}) {
        const double la = lat_deg * M_PI / 180, r = 1788.0, inv_r = 1.0 / r;
        k.order_sums(k.radius() * inv_r, std::sin(la), sums);
        for (const int count : {1, 7, 29}) {
          std::vector<double> s(count), t(count);
          std::vector<Eigen::Vector3d> row(count);
          for (int q = 0; q < count; ++q) {
            const double lo = (q - 3) * 0.217;
            s[q] = std::cos(la) * std::cos(lo);
            t[q] = std::cos(la) * std::sin(lo);
          }
          k.row_from_sums(sums, s.data(), t.data(), count, inv_r, row.data());
          for (int q = 0; q < count; ++q, ++points)
            differing += row[q] != k.acceleration_from_sums(sums, s[q], t[q], inv_r, ws);
        }
      }
      EXPECT_EQ(differing, 0) << lanes << " lanes, " << n << "x" << m << ": " << differing << " of " << points;
    }
  }
}

TEST(GravitySurrogate, PolesAndLongitudeSeam) {
  auto ws = exact().make_workspace();
  for (double r : {1778.0, 1790.0, 1797.9}) {
    for (double lat_deg : {-90.0, -89.99, -89.7, 0.0, 45.0, 89.8, 89.999, 90.0}) {
      for (double lon_deg : {-1e-9, 0.0, 1e-9, 0.05, 180.0, 359.97, 359.9999999}) {
        const double la = lat_deg * M_PI / 180, lo = lon_deg * M_PI / 180;
        const Eigen::Vector3d p = r * Eigen::Vector3d(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
        EXPECT_LT((surrogate().acceleration(p, ws) - exact().acceleration(p, ws)).norm(), kBound)
            << "r " << r << " lat " << lat_deg << " lon " << lon_deg;
      }
    }
  }
}

// The evaluation as the header states it, one scalar operation at a time in the stated order:
// each level's latitude sums (a fused multiply-add per term on a CPU with AVX2 + FMA, where
// the library takes its AVX2 path; a multiply and an add elsewhere), then its longitude sums,
// then the radial sum, every multiply and add rounded on its own. The library's vector code
// must give these bits exactly: it is the one path results are reproduced by, and the golden
// digests fly no surrogate. The arithmetic of the weights is restated as well (prefix times
// suffix products), since another form of the same polynomial would round differently.
namespace {
Eigen::Vector3d stated_evaluation(const models::GravitySurrogate& s, const Eigen::Vector3d& r) {
  constexpr int S = models::GravitySurrogate::kStencil, H = models::GravitySurrogate::kHalf;
  const bool fused = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const auto split = [](double x, int lo, int hi, double& t) {
    const double f = std::floor(x);
    int i = static_cast<int>(f);
    t = x - f;
    if (i < lo) i = lo, t = x - lo;
    else if (i > hi) i = hi, t = x - hi;
    return i;
  };
  const auto weights = [](double t, double* w) {
    double left[S], right[S], den[S];
    for (int k = 0; k < S; ++k) {
      double p = 1.0;
      for (int j = 0; j < S; ++j)
        if (j != k) p *= static_cast<double>(k - j);
      den[k] = 1.0 / p;
    }
    left[0] = 1.0;
    for (int k = 1; k < S; ++k) left[k] = left[k - 1] * (t - static_cast<double>(k - H));
    right[S - 1] = 1.0;
    for (int k = S - 2; k >= 0; --k) right[k] = right[k + 1] * (t - static_cast<double>(k + 2 - H));
    for (int k = 0; k < S; ++k) w[k] = den[k] * left[k] * right[k];
  };
  const double rho = r.norm();
  const double lat = std::atan2(r.z(), std::hypot(r.x(), r.y()));
  double lon = std::atan2(r.y(), r.x());
  if (lon < 0.0) lon += 2.0 * M_PI;
  double tr, wr[S];
  const int ir = split((rho - s.spec().r0_km()) * (1.0 / s.spec().dr_km), H - 1, s.spec().levels() - 1 - H, tr);
  weights(tr, wr);
  double sum[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < S; ++a) {
    const models::GravitySurrogate::Level& l = s.levels()[ir - (H - 1) + a];
    double tl, to, wl[S], wo[S];
    const int il = split((lat + 0.5 * M_PI) * l.inv_h - 0.5 + H, H - 1, l.nlat - 1 - H, tl);
    const int io = split(lon * l.inv_h + H, H - 1, l.nlon - 1 - H, to);
    weights(tl, wl);
    weights(to, wo);
    double node[3] = {0.0, 0.0, 0.0};
    for (int c = 0; c < S; ++c) {
      for (int k = 0; k < 3; ++k) {
        double row = 0.0;  // latitude sum of node c's component k
        for (int b = 0; b < S; ++b) {
          const float q = s.values()[l.offset + (static_cast<std::size_t>(il - (H - 1) + b) * l.nlon + (io - (H - 1) + c)) * 3 + k];
          if (fused) row = std::fma(wl[b], static_cast<double>(q), row);
          else row = row + wl[b] * static_cast<double>(q);
        }
        const double term = wo[c] * row;
        node[k] = node[k] + term;
      }
    }
    for (int k = 0; k < 3; ++k) {
      const double term = wr[a] * node[k];
      sum[k] = sum[k] + term;
    }
  }
  const double rr = r.squaredNorm();
  const Eigen::Vector3d central = (-exact().mu() / (rr * std::sqrt(rr))) * r;
  return central + Eigen::Vector3d(sum[0], sum[1], sum[2]);
}
}  // namespace

TEST(GravitySurrogate, EvaluationIsTheStatedSumToTheBit) {
  auto ws = exact().make_workspace();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(surrogate().spec().r_lo_km, surrogate().spec().r_hi_km);
  int differing = 0;
  for (int p = 0; p < 5000; ++p) {
    const Eigen::Vector3d x = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * u(rng);
    if (surrogate().acceleration(x, ws) != stated_evaluation(surrogate(), x)) ++differing;
  }
  EXPECT_EQ(differing, 0) << " of 5000 points";
}

// The evaluation that also prefetches the next one's rows returns the plain evaluation's bits,
// along an orbit that crosses the poles and the longitude seam, leaves the shell (exact kernel
// there, the track restarts) and comes back; and a point far from the extrapolated one (a
// trajectory that jumps) changes nothing either.
TEST(GravitySurrogate, PrefetchingEvaluationsEqualThePlainOnes) {
  auto ws = exact().make_workspace();
  models::GravitySurrogate::Track track;
  int evaluations = 0, inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const double u = 0.004 * k;  // ~0.5 deg of arc per evaluation, about a 20 s step at 50 km
    const double r = 1788.0 + 12.0 * std::sin(0.37 * u) + (k % 997 == 500 ? 30.0 : 0.0);  // 1776-1800 km, one jump out
    const Eigen::Vector3d p = r * Eigen::Vector3d(std::cos(u), 0.02 * std::sin(u), std::sin(u)).normalized();
    const Eigen::Vector3d plain = surrogate().acceleration(p, ws);
    EXPECT_EQ(surrogate().acceleration(p, ws, track), plain) << "evaluation " << k;
    ++evaluations;
    if (surrogate().covers(p.norm())) ++inside;
  }
  EXPECT_GT(inside, 1000);
  EXPECT_LT(inside, evaluations);  // the walk does leave the shell
}

TEST(GravitySurrogate, OutsideTheShellIsTheExactKernel) {
  auto ws = exact().make_workspace();
  for (double r : {1740.0, 1777.99, 1798.0, 2500.0}) {
    const Eigen::Vector3d p = r * Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    EXPECT_EQ(surrogate().acceleration(p, ws), exact().acceleration(p, ws)) << r;
  }
}

TEST(GravitySurrogate, CacheRoundTripAndKeyCheck) {
  const auto dir = perilune::testing::temp_dir("surrogate-cache");
  const models::SurrogateSpec spec = models::uniform_surrogate_spec(1738.0, 40.0, 60.0, 5.0, 120);
  const models::SphericalHarmonicGravity k12(perilune::testing::lp165p(), 12, 12);
  const io::SurrogateLoad first = io::load_or_build_surrogate(dir, perilune::testing::lp165p(), k12, spec);
  ASSERT_TRUE(first.built);
  ASSERT_TRUE(std::filesystem::exists(first.file));
  EXPECT_LT(first.max_error_kms2, kBound);
  const io::SurrogateLoad second = io::load_or_build_surrogate(dir, perilune::testing::lp165p(), k12, spec);
  EXPECT_FALSE(second.built);
  EXPECT_EQ(second.file, first.file);
  ASSERT_EQ(second.surrogate->value_count(), first.surrogate->value_count());
  EXPECT_TRUE(std::equal(first.surrogate->values(), first.surrogate->values() + first.surrogate->value_count(),
                         second.surrogate->values()));
  EXPECT_EQ(second.max_error_kms2, first.max_error_kms2);
  // Another spec gets another file; a foreign file under the expected name is rebuilt over.
  models::SurrogateSpec other = spec;
  other.lat_cells.back() += 2;
  EXPECT_NE(io::surrogate_cache_file(dir, perilune::testing::lp165p(), k12, other), first.file);
  std::filesystem::remove(first.file);
  std::ofstream(first.file) << "not an HDF5 file";
  const io::SurrogateLoad third = io::load_or_build_surrogate(dir, perilune::testing::lp165p(), k12, spec);
  EXPECT_TRUE(third.built);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  std::filesystem::remove_all(dir);
}

namespace {

// A small table (degree 12, thin shell): builds in well under a second.
struct SmallTable {
  models::SurrogateSpec spec = models::uniform_surrogate_spec(1738.0, 40.0, 60.0, 5.0, 120);
  models::SphericalHarmonicGravity k12{perilune::testing::lp165p(), 12, 12};
  io::SurrogateLoad load(const std::filesystem::path& dir) const {
    return io::load_or_build_surrogate(dir, perilune::testing::lp165p(), k12, spec);
  }
};

void flip_byte(const std::filesystem::path& f, std::uintmax_t at) {
  std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(at));
  char c = 0;
  io.get(c);
  io.seekp(static_cast<std::streamoff>(at));
  io.put(static_cast<char>(c ^ 0x10));
}

bool same_values(const io::SurrogateLoad& a, const io::SurrogateLoad& b) {
  return a.surrogate->value_count() == b.surrogate->value_count() &&
         std::equal(a.surrogate->values(), a.surrogate->values() + a.surrogate->value_count(), b.surrogate->values());
}

}  // namespace

// A flipped bit in the stored values, a truncated file and a file of the wrong size are caught
// (the Fletcher-32 checksum of each chunk, the open, the element count) and rebuilt, never used.
TEST(GravitySurrogate, CorruptedCacheEntriesAreRebuiltNeverUsed) {
  const auto dir = perilune::testing::temp_dir("surrogate-corrupt");
  const SmallTable t;
  const io::SurrogateLoad first = t.load(dir);
  ASSERT_TRUE(first.built);
  EXPECT_TRUE(first.warning.empty()) << first.warning;
  const auto size = std::filesystem::file_size(first.file);
  ASSERT_GT(first.surrogate->bytes(), size / 2) << "the values are most of the file";

  // One bit in the middle of the values (the file is mostly values).
  flip_byte(first.file, size / 2);
  const io::SurrogateLoad flipped = t.load(dir);
  EXPECT_TRUE(flipped.built) << "a table with a flipped bit was used";
  EXPECT_TRUE(same_values(flipped, first));
  EXPECT_FALSE(t.load(dir).built) << "the rebuilt entry reads back";

  // Truncated (a build or copy cut short).
  std::filesystem::resize_file(first.file, size / 3);
  EXPECT_TRUE(t.load(dir).built);
  // A complete table of another size under this name (a wrong size) is rebuilt.
  {
    const SmallTable other;
    models::SurrogateSpec bigger = other.spec;
    bigger.lat_cells.back() += 2;
    const io::SurrogateLoad b = io::load_or_build_surrogate(dir, perilune::testing::lp165p(), other.k12, bigger);
    std::filesystem::copy_file(b.file, first.file, std::filesystem::copy_options::overwrite_existing);
  }
  EXPECT_TRUE(t.load(dir).built) << "a table with the wrong element count was used";
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  std::filesystem::remove_all(dir);
}

// Two builds of the same table at once (two processes on a cluster node, or here two threads)
// each write a temporary file of their own and rename it: both end with the correct table and
// the entry left behind is complete.
TEST(GravitySurrogate, ConcurrentBuildsOfOneTableBothEndCorrect) {
  const auto dir = perilune::testing::temp_dir("surrogate-race");
  const SmallTable t;
  io::SurrogateLoad a, b;
  std::thread ta([&] { a = t.load(dir); });
  std::thread tb([&] { b = t.load(dir); });
  ta.join();
  tb.join();
  ASSERT_TRUE(a.surrogate && b.surrogate);
  EXPECT_TRUE(same_values(a, b));
  const io::SurrogateLoad c = t.load(dir);
  EXPECT_FALSE(c.built);
  EXPECT_TRUE(same_values(c, a));
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  }
  EXPECT_EQ(entries, 1u);
  std::filesystem::remove_all(dir);
}

// A cache directory that cannot be created or written: the table is built and used from
// memory, with one warning that names the directory and the reason.
TEST(GravitySurrogate, UnwritableCacheFallsBackWithOneWarning) {
  const auto dir = perilune::testing::temp_dir("surrogate-unwritable");
  const std::filesystem::path blocker = dir / "not-a-directory";
  std::ofstream(blocker) << "a file where the cache directory should be";
  const SmallTable t;
  const io::SurrogateLoad got = t.load(blocker / "cache");
  ASSERT_TRUE(got.surrogate);
  EXPECT_TRUE(got.built);
  EXPECT_NE(got.warning.find("not cached"), std::string::npos) << got.warning;
  EXPECT_NE(got.warning.find((blocker / "cache").string()), std::string::npos) << got.warning;
  EXPECT_NE(got.warning.find("Not a directory"), std::string::npos) << got.warning;
  std::filesystem::remove_all(dir);
}

TEST(GravitySurrogate, OneDayPropagationStaysWithinOneMetre) {
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(
      "[campaign]\nmax_days = 1.1\n[orbit]\na_km = 1788.0\ne = 0.001\ni_deg = 27.0\nraan_deg = 240.0\n[gravity]\ndegree = 40\n",
      "surrogate-test.toml");
  const lunar::LunarModels m(c, io::DataPath());
  const auto& kernel = m.kernel(kDegree, kDegree);
  models::LunarDynamics dyn(kernel, m.environment(), {true, true, true}, m.epoch().tdb_seconds_since_j2000(),
                            models::Spacecraft{}, models::ShadowModel::kNone, m.equator_to_icrf());
  models::Vec3 r0, v0;
  models::kepler_to_cartesian({1788.0, 0.001, 27.0 * M_PI / 180, 240.0 * M_PI / 180, 0.0, 0.0}, kernel.mu(), r0, v0);
  const auto y0 = dyn.initial_state(m.equator_to_icrf() * r0, m.equator_to_icrf() * v0);
  const double t_end = 86400.0 / dyn.units().time_s;
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;  // integration error well below the metre being tested
  engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics> prop(ps);
  const auto exact_run = prop.run(dyn, 0.0, y0, t_end, {}, {});
  dyn.use_surrogate(&surrogate());
  const auto sur_run = prop.run(dyn, 0.0, y0, t_end, {}, {});
  const double diff_m = (exact_run.y.head<3>() - sur_run.y.head<3>()).norm() * dyn.units().length_km * 1e3;
  EXPECT_LT(diff_m, 1.0);
  EXPECT_GT(diff_m, 0.0);  // the surrogate was used
}

TEST(GravitySurrogate, CampaignKeysAndErrors) {
  const auto c = lunar::parse_lunar_campaign(
      "[gravity]\ndegree = 20\nsurrogate = \"grid\"\nsurrogate_altitude_km = [30.0, 70.0]\nsurrogate_cache = \"/tmp/x\"\n", "k.toml");
  EXPECT_EQ(c.settings().surrogate, "grid");
  ASSERT_TRUE(c.settings().surrogate_altitude_km.has_value());
  EXPECT_EQ((*c.settings().surrogate_altitude_km)[1], 70.0);
  EXPECT_EQ(c.settings().surrogate_cache, "/tmp/x");
  try {
    kinds::parse_campaign("[gravity]\nsurrogate = \"chebyshev\"\n", "bad.toml");
    FAIL();
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:2: key 'gravity.surrogate'"), std::string::npos) << e.what();
  }
  try {
    kinds::parse_campaign("[gravity]\nsurrogate_altitude_km = [70.0, 30.0]\n", "bad2.toml");
    FAIL();
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("bad2.toml:2: key 'gravity.surrogate_altitude_km'"), std::string::npos) << e.what();
  }
}

TEST(GravitySurrogate, ValidateDescribesTheBuildWithoutBuilding) {
  const auto dir = perilune::testing::temp_dir("surrogate-plan");
  const auto c = lunar::parse_lunar_campaign(
      "[gravity]\ndegree = 165\nsurrogate = \"grid\"\nsurrogate_cache = \"" + dir.string() + "\"\n", "plan.toml");
  const lunar::LunarModels m(c, io::DataPath(), /*build_surrogates=*/false);
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_NE(m.notes[0].find("altitude 20-81.8 km"), std::string::npos) << m.notes[0];  // 20 .. apoapsis + 30
  EXPECT_NE(m.notes[0].find("to be built"), std::string::npos) << m.notes[0];
  EXPECT_EQ(m.surrogate(165, 165), nullptr);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

// A build reports every latitude row once and stops when its cancel flag is set (perilune run
// maps SIGINT/SIGTERM to it): the constructor throws instead of returning a partial table.
TEST(GravitySurrogate, BuildReportsProgressAndCanBeCancelled) {
  const models::SurrogateSpec spec = models::uniform_surrogate_spec(1738.0, 40.0, 50.0, 5.0, 60);
  std::atomic<std::size_t> calls{0}, last_total{0};
  models::SurrogateBuildMonitor monitor;
  monitor.progress = [&](std::size_t, std::size_t total) {
    ++calls;
    last_total = total;
  };
  const models::GravitySurrogate s(exact(), spec, monitor);
  std::size_t rows = 0, floats = 0;
  for (const auto& l : models::GravitySurrogate::layout(spec, floats)) rows += static_cast<std::size_t>(l.nlat);
  EXPECT_EQ(calls.load(), rows);
  EXPECT_EQ(last_total.load(), rows);
  std::atomic<bool> stop{true};
  monitor.cancel = &stop;
  EXPECT_THROW(models::GravitySurrogate(exact(), spec, monitor), models::SurrogateBuildCancelled);
}
