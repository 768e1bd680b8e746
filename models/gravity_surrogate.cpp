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

// The contraction of an evaluation's stencil: on each level a, the kS rows b (kS nodes x 3
// floats each, `stride` floats apart) are summed with the latitude weights wl[a][b], node by
// node, then the nodes with the longitude weights wo[a][c], then the levels with the radial
// weights wr[a]:
//   sum = sum_a wr[a] (sum_c wo[a][c] (sum_b wl[a][b] q_ab[3c .. 3c+2]))
// in that order, every sum from zero, one term at a time. In both versions below the
// latitude sums are fused multiply-adds where the CPU has AVX2 + FMA (picked at run time, the
// default build stays portable) and a multiply then an add elsewhere; the longitude and
// radial sums are a multiply then an add in both. The AVX2 version keeps a level's 24 row
// sums in six registers and takes each node's three components out of them with a blend and
// a permute, the same operations per element as three scalar sums: where the row sums went
// through memory and came back as 3-component pieces, the store-to-load forwarding of the
// pieces that straddle two stores stalled (the longitude sums were a third of a warm lookup).
struct Stencil {
  const float* base[kS];
  std::size_t stride[kS];
  double wl[kS][kS], wo[kS][kS];  // [node][level]: level a's weight of its node k is wl[k][a]
  double wr[kS];
};

// Where each of an evaluation's kS levels puts the point: level a's grid coordinates
//   x_lat = ((lat + pi/2) / h_a - 1/2) + kHalf,  x_lon = lon / h_a + kHalf
// (node units; the first kHalf nodes of each axis are ghosts) split into the node below and
// the fraction past it (split), and the fractions' Lagrange weights (lagrange_weights), stored
// by node then level. The AVX2 version does the same operations on four levels at a time (the
// floor is exact, the rest a multiply, an add or a subtract per lane, never fused), so it
// gives the same bits; the weights of sixteen axes were the largest part of a lookup whose
// rows are in cache.
struct LevelAxes {
  double inv_h[kS];                 // 1 / h_a
  double lat_hi[kS], lon_hi[kS];    // the highest node split may return on each axis
  int il[kS], io[kS];               // out: the node below the point on each axis
};

void level_axes_generic(double lat, double lon, LevelAxes& ax, Stencil& st) {
  for (int a = 0; a < kS; ++a) {
    double tl, to, wl[kS], wo[kS];
    ax.il[a] = split((lat + 0.5 * std::numbers::pi) * ax.inv_h[a] - 0.5 + kH, kH - 1, static_cast<int>(ax.lat_hi[a]), tl);
    ax.io[a] = split(lon * ax.inv_h[a] + kH, kH - 1, static_cast<int>(ax.lon_hi[a]), to);
    lagrange_weights(tl, wl);
    lagrange_weights(to, wo);
    for (int k = 0; k < kS; ++k) {
      st.wl[k][a] = wl[k];
      st.wo[k][a] = wo[k];
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(PERILUNE_NO_CLONES)
const bool kHaveAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
// split and lagrange_weights on four lanes, operation for operation.
__attribute__((target("avx2,fma"), always_inline)) inline __m256d split4(__m256d x, __m256d hi, __m128i& node) {
  const __m256d lo = _mm256_set1_pd(static_cast<double>(kH - 1));
  __m256d f = _mm256_floor_pd(x);
  __m256d t = _mm256_sub_pd(x, f);
  const __m256d below = _mm256_cmp_pd(f, lo, _CMP_LT_OQ), above = _mm256_cmp_pd(f, hi, _CMP_GT_OQ);
  t = _mm256_blendv_pd(t, _mm256_sub_pd(x, lo), below);
  t = _mm256_blendv_pd(t, _mm256_sub_pd(x, hi), above);
  f = _mm256_blendv_pd(_mm256_blendv_pd(f, lo, below), hi, above);
  node = _mm256_cvttpd_epi32(f);
  return t;
}
__attribute__((target("avx2,fma"), always_inline)) inline void lagrange_weights4(__m256d t, double (*w)[kS], int lane0) {
  __m256d left[kS], right[kS];
  left[0] = _mm256_set1_pd(1.0);
  for (int k = 1; k < kS; ++k)
    left[k] = _mm256_mul_pd(left[k - 1], _mm256_sub_pd(t, _mm256_set1_pd(static_cast<double>(k - 1 - (kH - 1)))));
  right[kS - 1] = _mm256_set1_pd(1.0);
  for (int k = kS - 2; k >= 0; --k)
    right[k] = _mm256_mul_pd(right[k + 1], _mm256_sub_pd(t, _mm256_set1_pd(static_cast<double>(k + 1 - (kH - 1)))));
  for (int k = 0; k < kS; ++k)
    _mm256_storeu_pd(&w[k][lane0], _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(kDenominators[k]), left[k]), right[k]));
}
__attribute__((target("avx2,fma"))) void level_axes_avx2(double lat, double lon, LevelAxes& ax, Stencil& st) {
  static_assert(kS % 4 == 0, "levels in groups of four lanes");
  const __m256d lat_pi2 = _mm256_set1_pd(lat + 0.5 * std::numbers::pi), lon4 = _mm256_set1_pd(lon);
  const __m256d half = _mm256_set1_pd(0.5), ghosts = _mm256_set1_pd(static_cast<double>(kH));
  for (int g = 0; g < kS; g += 4) {
    const __m256d inv_h = _mm256_loadu_pd(&ax.inv_h[g]);
    const __m256d x_lat = _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(lat_pi2, inv_h), half), ghosts);
    const __m256d x_lon = _mm256_add_pd(_mm256_mul_pd(lon4, inv_h), ghosts);
    __m128i il, io;
    const __m256d tl = split4(x_lat, _mm256_loadu_pd(&ax.lat_hi[g]), il);
    const __m256d to = split4(x_lon, _mm256_loadu_pd(&ax.lon_hi[g]), io);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&ax.il[g]), il);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&ax.io[g]), io);
    lagrange_weights4(tl, st.wl, g);
    lagrange_weights4(to, st.wo, g);
  }
}
inline void level_axes(double lat, double lon, LevelAxes& ax, Stencil& st) {
  if (kHaveAvx2) level_axes_avx2(lat, lon, ax, st);
  else level_axes_generic(lat, lon, ax, st);
}
#else
inline void level_axes(double lat, double lon, LevelAxes& ax, Stencil& st) { level_axes_generic(lat, lon, ax, st); }
#endif


void sum_levels_generic(const Stencil& st, double* out) {
  double sum[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < kS; ++a) {
    double row[3 * kS];
    for (int e = 0; e < 3 * kS; ++e) row[e] = 0.0;
    for (int b = 0; b < kS; ++b) {
      const float* q = st.base[a] + static_cast<std::size_t>(b) * st.stride[a];
      for (int e = 0; e < 3 * kS; ++e) row[e] += st.wl[b][a] * static_cast<double>(q[e]);
    }
    double node_sum[3] = {0.0, 0.0, 0.0};
    for (int c = 0; c < kS; ++c)
      for (int k = 0; k < 3; ++k) node_sum[k] += st.wo[c][a] * row[3 * c + k];
    for (int k = 0; k < 3; ++k) sum[k] += st.wr[a] * node_sum[k];
  }
  for (int k = 0; k < 3; ++k) out[k] = sum[k];
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(PERILUNE_NO_CLONES)
// Node c's (x, y, z) in lanes 0-2 (lane 3 whatever) from the row registers, where element
// e = 3c + k sits in register e / 4, lane e % 4: the nodes of three registers repeat the
// pattern 0-2 | 3, 4-5 | 6-7, 8 | 9-11.
__attribute__((target("avx2,fma"), always_inline)) inline __m256d node_of(const __m256d* v, int c) {
  const int g = 3 * (c / 4);  // the three registers holding nodes 4 (c / 4) .. 4 (c / 4) + 3
  switch (c % 4) {
    case 0: return v[g];
    case 1: return _mm256_permute4x64_pd(_mm256_blend_pd(v[g], v[g + 1], 0b0011), 0b00010011);
    case 2: return _mm256_permute4x64_pd(_mm256_blend_pd(v[g + 1], v[g + 2], 0b0001), 0b00001110);
    default: return _mm256_permute4x64_pd(v[g + 2], 0b00111001);
  }
}

__attribute__((target("avx2,fma"))) void sum_levels_avx2(const Stencil& st, double* out) {
  static_assert(kS == 8, "unrolled for 8 nodes x 3 components = six 4-lane vectors");
  __m256d sum = _mm256_setzero_pd();
  for (int a = 0; a < kS; ++a) {
    __m256d v[6];
    for (__m256d& x : v) x = _mm256_setzero_pd();
    for (int b = 0; b < kS; ++b) {
      const float* q = st.base[a] + static_cast<std::size_t>(b) * st.stride[a];
      const __m256d w = _mm256_set1_pd(st.wl[b][a]);
      for (int r = 0; r < 6; ++r) v[r] = _mm256_fmadd_pd(w, _mm256_cvtps_pd(_mm_loadu_ps(q + 4 * r)), v[r]);
    }
    __m256d node_sum = _mm256_setzero_pd();
    for (int c = 0; c < kS; ++c)
      node_sum = _mm256_add_pd(node_sum, _mm256_mul_pd(_mm256_set1_pd(st.wo[c][a]), node_of(v, c)));
    sum = _mm256_add_pd(sum, _mm256_mul_pd(_mm256_set1_pd(st.wr[a]), node_sum));
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, sum);
  for (int k = 0; k < 3; ++k) out[k] = lanes[k];
}
inline void sum_levels(const Stencil& st, double* out) {
  if (kHaveAvx2) sum_levels_avx2(st, out);
  else sum_levels_generic(st, out);
}
#else
inline void sum_levels(const Stencil& st, double* out) { sum_levels_generic(st, out); }
#endif

// The kS rows of a level's stencil, kS nodes x 3 floats (96 bytes: two or three cache lines,
// so the first float, the one a line further and the last; floats are 4-byte aligned, so these
// three land in every line a row touches).
// A prefetch the optimizer keeps. __builtin_prefetch has no effect a compiler must preserve,
// so a function made of nothing else (GravitySurrogate::prefetch) counts as side-effect free
// to GCC's interprocedural analysis, and under LTO its calls were deleted; a volatile asm is
// never removed.
inline void prefetch_line(const float* p) {
#if defined(__x86_64__) && defined(__GNUC__)
  asm volatile("prefetcht0 %0" : : "m"(*p));
#else
  __builtin_prefetch(p);
#endif
}
inline void prefetch_rows(const float* base, std::size_t stride) {
  constexpr int kLineFloats = 64 / static_cast<int>(sizeof(float));
  static_assert(3 * kS <= 2 * kLineFloats, "a row must span at most three lines");
  for (int b = 0; b < kS; ++b) {
    const float* q = base + static_cast<std::size_t>(b) * stride;
    prefetch_line(q);
    prefetch_line(q + kLineFloats);
    prefetch_line(q + 3 * kS - 1);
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

GravitySurrogate::Coordinates GravitySurrogate::coordinates_of(const Eigen::Vector3d& r, double rho) {
  Coordinates c{rho, std::atan2(r.z(), std::hypot(r.x(), r.y())), std::atan2(r.y(), r.x())};
  if (c.lon < 0.0) c.lon += 2.0 * std::numbers::pi;
  return c;
}

Eigen::Vector3d GravitySurrogate::acceleration(const Eigen::Vector3d& r,
                                               SphericalHarmonicGravity::Workspace& ws) const {
  const double rho = r.norm();
  if (!covers(rho)) return exact_.acceleration(r, ws);
  return interpolate(r, coordinates_of(r, rho));
}

Eigen::Vector3d GravitySurrogate::acceleration(const Eigen::Vector3d& r, SphericalHarmonicGravity::Workspace& ws,
                                               Track& track) const {
  const double rho = r.norm();
  if (!covers(rho)) {
    track.points = 0;
    return exact_.acceleration(r, ws);
  }
  const Coordinates c = coordinates_of(r, rho);
  const Eigen::Vector3d a = interpolate(r, c);
  if (track.points == 2) {
    // x_k+1 = 3 (x_k - x_k-1) + x_k-2 in each coordinate, the longitude's differences taken
    // across the 0 / 2 pi seam the short way.
    const auto wrapped = [](double d) {
      return d > std::numbers::pi ? d - 2.0 * std::numbers::pi : d < -std::numbers::pi ? d + 2.0 * std::numbers::pi : d;
    };
    Coordinates next{3.0 * (c.rho - track.c[0].rho) + track.c[1].rho, 3.0 * (c.lat - track.c[0].lat) + track.c[1].lat,
                     c.lon + 2.0 * wrapped(c.lon - track.c[0].lon) - wrapped(track.c[0].lon - track.c[1].lon)};
    next.lat = std::clamp(next.lat, -0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
    if (next.lon < 0.0) next.lon += 2.0 * std::numbers::pi;
    if (next.lon >= 2.0 * std::numbers::pi) next.lon -= 2.0 * std::numbers::pi;
    if (covers(next.rho)) prefetch(next);
  }
  track.c[1] = track.c[0];
  track.c[0] = c;
  track.points = std::min(track.points + 1, 2);
  return a;
}

Eigen::Vector3d GravitySurrogate::interpolate(const Eigen::Vector3d& r, const Coordinates& c) const {
  double tr;
  const int ir = split((c.rho - r0_) * inv_dr_, kHalf - 1, spec_.levels() - 1 - kHalf, tr);
  Stencil st;
  lagrange_weights(tr, st.wr);
  const Level* level = &levels_[static_cast<std::size_t>(ir - (kHalf - 1))];
  LevelAxes ax;
  for (int a = 0; a < kS; ++a) {
    ax.inv_h[a] = level[a].inv_h;
    ax.lat_hi[a] = level[a].nlat - 1 - kHalf;
    ax.lon_hi[a] = level[a].nlon - 1 - kHalf;
  }
  level_axes(c.lat, c.lon, ax, st);
  // Where every level's stencil lies (one level's kS x kS rows of kS nodes x 3 components,
  // each row contiguous), and a prefetch of all 64 rows before any is summed: the loads, not
  // the arithmetic, are the cost when the rows are not in cache (each row is one or two cache
  // lines of a grid far larger than the caches), so they should all be in flight at once.
  for (int a = 0; a < kS; ++a) {
    st.stride[a] = static_cast<std::size_t>(level[a].nlon) * 3;
    st.base[a] = stencil_rows(level[a], ax.il[a], ax.io[a]);
    prefetch_rows(st.base[a], st.stride[a]);
  }
  double sum[3];
  sum_levels(st, sum);
  return central(r, exact_.mu()) + Eigen::Vector3d(sum[0], sum[1], sum[2]);
}

const float* GravitySurrogate::stencil_rows(const Level& l, int il, int io) const {
  return values_.get() + l.offset + static_cast<std::size_t>(il - (kHalf - 1)) * static_cast<std::size_t>(l.nlon) * 3 +
         static_cast<std::size_t>(io - (kHalf - 1)) * 3;
}

void GravitySurrogate::prefetch(const Coordinates& c) const {
  // The nodes as interpolate finds them, to within a node: the coordinates are positive (the
  // ghost nodes come first), so truncation is the floor, and a hint needs no more.
  const auto node = [](double x, int lo, int hi) { return std::clamp(static_cast<int>(x), lo, hi); };
  const int ir = node((c.rho - r0_) * inv_dr_, kHalf - 1, spec_.levels() - 1 - kHalf);
  for (int a = 0; a < kS; ++a) {
    const Level& l = levels_[static_cast<std::size_t>(ir - (kHalf - 1) + a)];
    const int il = node((c.lat + 0.5 * std::numbers::pi) * l.inv_h - 0.5 + kHalf, kHalf - 1, l.nlat - 1 - kHalf);
    const int io = node(c.lon * l.inv_h + kHalf, kHalf - 1, l.nlon - 1 - kHalf);
    prefetch_rows(stencil_rows(l, il, io), static_cast<std::size_t>(l.nlon) * 3);
  }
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
