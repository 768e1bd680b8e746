#include "models/gravity_surrogate.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <sys/mman.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include "engine/parallel_region.hpp"

namespace perilune::models {
namespace {

constexpr int kS = GravitySurrogate::kStencil;
constexpr int kH = GravitySurrogate::kHalf;

// Stencil node offsets d_k = k - (kHalf - 1) and the Lagrange denominators
// 1 / prod_{j != k} (d_k - d_j), fixed at compile time.
constexpr std::array<double, kS> lagrange_denominators() {
  std::array<double, kS> c{};
  for (int k = 0; k < kS; ++k) {
    double p = 1.0;
    for (int j = 0; j < kS; ++j)
      if (j != k) p *= static_cast<double>(k - j);
    c[k] = 1.0 / p;
  }
  return c;
}
constexpr std::array<double, kS> kDenominators = lagrange_denominators();

// Weights of the kS nodes at offsets -(kHalf-1)..kHalf for a point at t in [0, 1] past node
// 0, as prefix x suffix products (no division, exact at the nodes).
inline void lagrange_weights(double t, double* w) {
  double left[kS], right[kS];
  left[0] = 1.0;
  for (int k = 1; k < kS; ++k) left[k] = left[k - 1] * (t - static_cast<double>(k - 1 - (kH - 1)));
  right[kS - 1] = 1.0;
  for (int k = kS - 2; k >= 0; --k) right[k] = right[k + 1] * (t - static_cast<double>(k + 1 - (kH - 1)));
  for (int k = 0; k < kS; ++k) w[k] = kDenominators[k] * left[k] * right[k];
}

// Index of the node just below x (in node units) and the fraction past it, kept inside
// [lo, hi] so that rounding at a boundary never reads outside the grid.
inline int split(double x, int lo, int hi, double& t) {
  double f = std::floor(x);
  int i = static_cast<int>(f);
  t = x - f;
  if (i < lo) {
    i = lo;
    t = x - lo;
  } else if (i > hi) {
    i = hi;
    t = x - hi;
  }
  return i;
}

Eigen::Vector3d central(const Eigen::Vector3d& r, double mu) {
  const double rr = r.squaredNorm();
  return (-mu / (rr * std::sqrt(rr))) * r;
}

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// sum_b wl[b] * row_b for the kS rows of a level's stencil, each kS nodes x 3 floats, into
// 3 kS doubles. The hot loop of an evaluation: with AVX2 + FMA (picked at run time, the
// default build stays portable) six 4-double registers accumulate, one FMA per 4 floats.
void accumulate_rows_generic(const float* base, std::size_t stride, const double* wl, double* out) {
  for (int e = 0; e < 3 * kS; ++e) out[e] = 0.0;
  for (int b = 0; b < kS; ++b) {
    const float* q = base + static_cast<std::size_t>(b) * stride;
    for (int e = 0; e < 3 * kS; ++e) out[e] += wl[b] * static_cast<double>(q[e]);
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(PERILUNE_NO_CLONES)
__attribute__((target("avx2,fma"))) void accumulate_rows_avx2(const float* base, std::size_t stride,
                                                                const double* wl, double* out) {
  static_assert(kS == 8, "unrolled for 8 nodes x 3 components = six 4-lane vectors");
  __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0;
  for (int b = 0; b < kS; ++b) {
    const float* q = base + static_cast<std::size_t>(b) * stride;
    const __m256d w = _mm256_set1_pd(wl[b]);
    a0 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q)), a0);
    a1 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 4)), a1);
    a2 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 8)), a2);
    a3 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 12)), a3);
    a4 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 16)), a4);
    a5 = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 20)), a5);
  }
  _mm256_storeu_pd(out, a0);
  _mm256_storeu_pd(out + 4, a1);
  _mm256_storeu_pd(out + 8, a2);
  _mm256_storeu_pd(out + 12, a3);
  _mm256_storeu_pd(out + 16, a4);
  _mm256_storeu_pd(out + 20, a5);
}
const bool kHaveAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
inline void accumulate_rows(const float* base, std::size_t stride, const double* wl, double* out) {
  if (kHaveAvx2) accumulate_rows_avx2(base, stride, wl, out);
  else accumulate_rows_generic(base, stride, wl, out);
}
#else
inline void accumulate_rows(const float* base, std::size_t stride, const double* wl, double* out) {
  accumulate_rows_generic(base, stride, wl, out);
}
#endif

// The kS rows of a level's stencil, kS nodes x 3 floats (96 bytes: two or three cache lines,
// so the first float, the one a line further and the last; floats are 4-byte aligned, so these
// three land in every line a row touches).
inline void prefetch_rows(const float* base, std::size_t stride) {
  constexpr int kLineFloats = 64 / static_cast<int>(sizeof(float));
  static_assert(3 * kS <= 2 * kLineFloats, "a row must span at most three lines");
  for (int b = 0; b < kS; ++b) {
    const float* q = base + static_cast<std::size_t>(b) * stride;
    __builtin_prefetch(q);
    __builtin_prefetch(q + kLineFloats);
    __builtin_prefetch(q + 3 * kS - 1);
  }
}

}  // namespace

std::string SurrogateSpec::describe() const {
  std::ostringstream o;
  o.precision(17);
  o << "stencil " << GravitySurrogate::kStencil << "; r " << r_lo_km << ".." << r_hi_km
    << " dr " << dr_km << "; lat_cells";
  for (int c : lat_cells) o << ' ' << c;
  return o.str();
}

double SurrogateSpec::r0_km() const { return r_lo_km - (GravitySurrogate::kHalf - 1) * dr_km; }

SurrogateSpec default_surrogate_spec(double radius_km, double alt_lo_km, double alt_hi_km,
                                     int degree) {
  if (!(alt_hi_km > alt_lo_km))
    throw std::invalid_argument("surrogate shell: the upper altitude must exceed the lower");
  // Measured at degree 165 (bench/surrogate_bench.cpp): 720 cells give 1.03e-9 m/s^2 at
  // 45-55 km and the error falls like spacing^7.6, so 847 cells hold 3e-10 there (a margin
  // of 3 for the radial combination of eight levels). The degree-165 terms grow like
  // (R/r)^167 downwards, so the cells scale like ((R + 45) / r)^(167 / 7.6). Spacing in r:
  // below the angular spacing in km at every level (radial and angular wavelengths of the
  // top degree are alike: (R/r)^n e-folds in r/n, about 10.7 km here).
  constexpr double kCells45 = 847.0, kExponent = 167.0 / 7.6;
  // A truncation to a lower degree holds the same coefficients up to its degree, so the
  // spacing that resolves the full degree-165 field at an altitude resolves it too; no
  // coarser rule is offered for low degrees (below degree ~80 the exact kernel costs about
  // as much as the interpolation, so the surrogate has nothing to win there).
  (void)degree;
  SurrogateSpec s;
  s.r_lo_km = radius_km + alt_lo_km;
  s.r_hi_km = radius_km + alt_hi_km;
  const auto cells_at = [&](double r) {
    return std::max(24, static_cast<int>(std::ceil(kCells45 * std::pow((radius_km + 45.0) / r, kExponent))));
  };
  // dr: 0.7 of the finest angular spacing (at the lowest level), in km.
  s.dr_km = 0.7 * std::numbers::pi * s.r_lo_km / cells_at(s.r_lo_km);
  const int nr = static_cast<int>(std::ceil((s.r_hi_km - s.r_lo_km) / s.dr_km)) + 2 * GravitySurrogate::kHalf;
  for (int i = 0; i < nr; ++i) s.lat_cells.push_back(cells_at(s.r0_km() + i * s.dr_km));
  return s;
}

SurrogateSpec uniform_surrogate_spec(double radius_km, double alt_lo_km, double alt_hi_km, double dr_km,
                                     int lat_cells) {
  SurrogateSpec s;
  s.r_lo_km = radius_km + alt_lo_km;
  s.r_hi_km = radius_km + alt_hi_km;
  s.dr_km = dr_km;
  const int nr = static_cast<int>(std::ceil((s.r_hi_km - s.r_lo_km) / dr_km)) + 2 * GravitySurrogate::kHalf;
  s.lat_cells.assign(static_cast<std::size_t>(std::max(nr, 0)), lat_cells);
  return s;
}

void GravitySurrogate::FreeValues::operator()(float* p) const { std::free(p); }

std::vector<GravitySurrogate::Level> GravitySurrogate::layout(const SurrogateSpec& spec, std::size_t& value_count) {
  const int nr = static_cast<int>(std::ceil((spec.r_hi_km - spec.r_lo_km) / spec.dr_km)) + 2 * kHalf;
  if (!(spec.r_hi_km > spec.r_lo_km) || !(spec.dr_km > 0.0) || spec.levels() != nr)
    throw std::invalid_argument("surrogate spec: need r_hi > r_lo, dr > 0 and " + std::to_string(nr) +
                                " levels for that span (got " + std::to_string(spec.levels()) + ")");
  std::vector<Level> levels;
  std::size_t offset = 0;
  for (int c : spec.lat_cells) {
    if (c < 2) throw std::invalid_argument("surrogate spec: a level needs at least 2 latitude cells");
    Level l;
    l.h = std::numbers::pi / c;
    l.inv_h = c / std::numbers::pi;
    l.nlat = c + 2 * kHalf;
    l.nlon = 2 * c + 2 * kHalf;
    l.offset = offset;
    offset += static_cast<std::size_t>(l.nlat) * static_cast<std::size_t>(l.nlon) * 3;
    levels.push_back(l);
  }
  value_count = offset;
  return levels;
}

void GravitySurrogate::lay_out() {
  levels_ = layout(spec_, value_count_);
  r0_ = spec_.r0_km();
  inv_dr_ = 1.0 / spec_.dr_km;
  // Huge pages where the kernel grants them: a stencil touches 64 rows spread over 8
  // levels, which on 4 KiB pages is 64 TLB misses per evaluation at scattered points.
  const std::size_t bytes = (value_count_ * sizeof(float) + kHugePage - 1) / kHugePage * kHugePage;
  float* p = static_cast<float*>(std::aligned_alloc(kHugePage, bytes));
  if (p == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);
#endif
  values_.reset(p);
}

GravitySurrogate::GravitySurrogate(const SphericalHarmonicGravity& exact,
                                   const SurrogateSpec& spec, const SurrogateBuildMonitor& monitor)
    : exact_(exact), spec_(spec) {
  const auto t0 = std::chrono::steady_clock::now();
  lay_out();
  std::size_t rows = 0;
  for (const Level& l : levels_) rows += static_cast<std::size_t>(l.nlat);
  std::vector<std::pair<int, int>> row_of;  // (level, latitude row)
  row_of.reserve(rows);
  for (int i = 0; i < spec_.levels(); ++i)
    for (int j = 0; j < levels_[i].nlat; ++j) row_of.emplace_back(i, j);
  std::atomic<std::size_t> rows_done{0};
  auto cancelled = [&] { return monitor.cancel && monitor.cancel->load(); };
  const engine::ParallelRegion region;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, row_of.size()), region.body([&](const tbb::blocked_range<std::size_t>& rg) {
    SphericalHarmonicGravity::OrderSums sums;
    std::vector<double> ss, ts;
    std::vector<Eigen::Vector3d> acc;
    for (std::size_t q = rg.begin(); q != rg.end(); ++q) {
      if (cancelled()) return;  // the rest of the rows are abandoned; the constructor throws
      if (monitor.progress) monitor.progress(rows_done.fetch_add(1) + 1, row_of.size());
      const auto [i, j] = row_of[q];
      const Level& l = levels_[i];
      const double r = spec_.r0_km() + i * spec_.dr_km;
      const double lat = -0.5 * std::numbers::pi + (j - kHalf + 0.5) * l.h;
      float* out = values_.get() + l.offset + static_cast<std::size_t>(j) * static_cast<std::size_t>(l.nlon) * 3;
      // The degree recursion depends on rho = R/r and u = z/r only, which a latitude row's
      // points share (ghost rows beyond a pole too, cos(lat) < 0 there): one recursion per
      // row, then O(order) per point, ~1/100 of a point-by-point exact evaluation at degree
      // 165. The stored floats are the point-by-point ones except a few in 100,000 one float
      // ulp off (the rounding of |p| and of multiply-adds; tests/surrogate_test.cpp).
      // The row's points then go through row_from_sums, SIMD lanes of points at a time, which
      // equals the per-point acceleration_from_sums to the bit.
      const double u = std::sin(lat), cl = std::cos(lat), inv_r = 1.0 / r;
      exact.order_sums(exact.radius() * inv_r, u, sums);
      ss.resize(static_cast<std::size_t>(l.nlon));
      ts.resize(ss.size());
      acc.resize(ss.size());
      for (int k = 0; k < l.nlon; ++k) {
        const double lon = (k - kHalf) * l.h;
        ss[k] = cl * std::cos(lon);
        ts[k] = cl * std::sin(lon);
      }
      exact.row_from_sums(sums, ss.data(), ts.data(), l.nlon, inv_r, acc.data());
      for (int k = 0; k < l.nlon; ++k) {
        const Eigen::Vector3d p = r * Eigen::Vector3d(ss[k], ts[k], u);
        const Eigen::Vector3d d = acc[k] - central(p, exact.mu());
        for (int c = 0; c < 3; ++c) out[3 * k + c] = static_cast<float>(d[c]);
      }
    }
  }));
  region.joined();
  if (cancelled()) throw SurrogateBuildCancelled();
  build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

GravitySurrogate::GravitySurrogate(const SphericalHarmonicGravity& exact,
                                   const SurrogateSpec& spec, std::vector<float> values)
    : exact_(exact), spec_(spec) {
  lay_out();
  if (values.size() != value_count_)
    throw std::invalid_argument("surrogate: " + std::to_string(values.size()) + " values for a spec that needs " +
                                std::to_string(value_count_));
  std::copy(values.begin(), values.end(), values_.get());
}

// One level's 8 x 8 latitude-longitude rows each hold 8 nodes x 3 components contiguously:
// the latitude weight multiplies a whole row into 24 independent accumulators
// (accumulate_rows), and the longitude weights are applied once at the end.
[[gnu::always_inline]] inline const float* GravitySurrogate::level_stencil(int i, double lat, double lon, double* wl,
                                                                           double* wo) const {
  const Level& l = levels_[i];
  double tl, to;
  const int il = split((lat + 0.5 * std::numbers::pi) * l.inv_h - 0.5 + kHalf, kHalf - 1, l.nlat - 1 - kHalf, tl);
  const int io = split(lon * l.inv_h + kHalf, kHalf - 1, l.nlon - 1 - kHalf, to);
  lagrange_weights(tl, wl);
  lagrange_weights(to, wo);
  return values_.get() + l.offset + static_cast<std::size_t>(il - (kHalf - 1)) * static_cast<std::size_t>(l.nlon) * 3 +
         static_cast<std::size_t>(io - (kHalf - 1)) * 3;
}

Eigen::Vector3d GravitySurrogate::acceleration(const Eigen::Vector3d& r,
                                               SphericalHarmonicGravity::Workspace& ws) const {
  const double rho = r.norm();
  if (!covers(rho)) return exact_.acceleration(r, ws);
  return interpolate(r, rho);
}

Eigen::Vector3d GravitySurrogate::interpolate(const Eigen::Vector3d& r, double rho) const {
  const double lat = std::atan2(r.z(), std::hypot(r.x(), r.y()));
  double lon = std::atan2(r.y(), r.x());
  if (lon < 0.0) lon += 2.0 * std::numbers::pi;
  double tr;
  const int ir = split((rho - r0_) * inv_dr_, kHalf - 1, spec_.levels() - 1 - kHalf, tr);
  double wr[kS];
  lagrange_weights(tr, wr);
  // Where every level's stencil lies, and a prefetch of all 64 rows before any is summed:
  // the loads, not the arithmetic, are the cost (each row is one or two cache lines of a
  // grid far larger than the caches), so they should all be in flight at once.
  double wl[kS][kS], wo[kS][kS];
  const float* base[kS];
  for (int a = 0; a < kS; ++a) {
    base[a] = level_stencil(ir - (kHalf - 1) + a, lat, lon, wl[a], wo[a]);
    const std::size_t stride = static_cast<std::size_t>(levels_[ir - (kHalf - 1) + a].nlon) * 3;
    prefetch_rows(base[a], stride);
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int a = 0; a < kS; ++a) {
    const std::size_t stride = static_cast<std::size_t>(levels_[ir - (kHalf - 1) + a].nlon) * 3;
    double row[3 * kS];
    accumulate_rows(base[a], stride, wl[a], row);
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (int c = 0; c < kS; ++c) {
      sx += wo[a][c] * row[3 * c];
      sy += wo[a][c] * row[3 * c + 1];
      sz += wo[a][c] * row[3 * c + 2];
    }
    sum += wr[a] * Eigen::Vector3d(sx, sy, sz);
  }
  return central(r, exact_.mu()) + sum;
}

double GravitySurrogate::max_error(std::size_t points, unsigned long long seed) const {
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (points + kChunk - 1) / kChunk;
  const engine::ParallelRegion region;
  const double worst = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, chunks), 0.0,
      region.body([&](const tbb::blocked_range<std::size_t>& rg, double acc) {
        auto ws = exact_.make_workspace();
        for (std::size_t ch = rg.begin(); ch != rg.end(); ++ch) {
          std::mt19937_64 rng(seed * 1000003ull + ch);
          std::normal_distribution<double> n(0.0, 1.0);
          std::uniform_real_distribution<double> u(spec_.r_lo_km, spec_.r_hi_km);
          const std::size_t end = std::min(points, (ch + 1) * kChunk);
          for (std::size_t p = ch * kChunk; p < end; ++p) {
            const Eigen::Vector3d x = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * u(rng);
            acc = std::max(acc, (acceleration(x, ws) - exact_.acceleration(x, ws)).norm());
          }
        }
        return acc;
      }),
      [&](double a, double b) {
        region.joined();
        return std::max(a, b);
      });
  region.joined();
  return worst;
}

}  // namespace perilune::models
