#include "models/spherical_harmonic_gravity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace perilune::models {
namespace {

// Normalized column recursion factors: Abar_nm = a u Abar_{n-1,m} - b Abar_{n-2,m}.
double rec_a(int n, int m) {
  if (n <= m) return 0.0;
  return std::sqrt((2.0 * n + 1.0) * (2.0 * n - 1.0) / ((n - m) * static_cast<double>(n + m)));
}
double rec_b(int n, int m) {
  if (n <= m + 1) return 0.0;
  return std::sqrt((2.0 * n + 1.0) * (n + m - 1.0) * (n - m - 1.0) /
                   ((n - m) * static_cast<double>(n + m) * (2.0 * n - 3.0)));
}
double k3_factor(int n, int m) {
  const double f = m == 0 ? 0.5 : 1.0;
  return std::sqrt(f * (n - m) * static_cast<double>(n + m + 1));
}

}  // namespace

// Compiled for x86-64-v3 (AVX2 + FMA) and the baseline; the loader picks the best the CPU
// runs, so the portable build still uses FMA where it exists (GCC function multiversioning).
// The 8-lane entry points are compiled for x86-64-v4 (AVX-512) alone and only called on a CPU
// that has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(PERILUNE_NO_CLONES)
#define PERILUNE_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PERILUNE_KERNEL_CLONES
#endif
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PERILUNE_KERNEL_V4 __attribute__((target("arch=x86-64-v4")))
#define PERILUNE_HAS_V4_KERNEL 1
#else
#define PERILUNE_KERNEL_V4
#define PERILUNE_HAS_V4_KERNEL 0
#endif

int SphericalHarmonicGravity::widest_lanes() {
  static const int lanes = [] {
    int widest = 4;
#if PERILUNE_HAS_V4_KERNEL
    if (__builtin_cpu_supports("x86-64-v4")) widest = 8;
#endif
    if (const char* cap = std::getenv("PERILUNE_KERNEL_LANES"); cap && std::string(cap) == "4") widest = 4;
    return widest;
  }();
  return lanes;
}

SphericalHarmonicGravity::SphericalHarmonicGravity(const GravityField& field, int degree,
                                                   int order, int lanes)
    : degree_(degree), order_(order), mu_(field.mu_km3s2),
      radius_(field.radius_km) {
  if (degree < 0 || order < 0 || order > degree || degree > field.degree ||
      order > field.order) {
    throw std::invalid_argument("gravity field '" + field.name + "' holds degree " +
                                std::to_string(field.degree) + " and order " +
                                std::to_string(field.order) + "; requested " +
                                std::to_string(degree) + "x" + std::to_string(order));
  }
  const int width = lanes == 0 ? widest_lanes() : lanes;
  if (width != 4 && width != 8) throw std::invalid_argument("gravity kernel: lanes must be 4 or 8");
  if (width == 8 && widest_lanes() < 8)
    throw std::invalid_argument("gravity kernel: 8 lanes need an x86-64-v4 (AVX-512) CPU and PERILUNE_KERNEL_LANES unset");
  const int M = order;
  sectoral_.assign(static_cast<std::size_t>(M) + 2, 1.0);
  if (M + 1 >= 1) sectoral_[1] = std::sqrt(3.0);
  for (int m = 2; m <= M + 1; ++m) {
    sectoral_[m] = std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * sectoral_[m - 1];
  }
  if (width == 8)
    lay_out<8>(field, rows_.emplace<1>());
  else
    lay_out<4>(field, rows_.emplace<0>());
}

template <int L>
void SphericalHarmonicGravity::lay_out(const GravityField& field, std::vector<Row<L>>& rows) {
  const int N = degree_, M = order_;
  for (int m0 = 0; m0 <= M; m0 += L) {
    Block blk;
    blk.m0 = m0;
    blk.steps = N - m0 + 1;
    blk.first = rows.size();
    for (int k = 0; k < blk.steps; ++k) {
      Row<L> row{};
      for (int j = 0; j < L; ++j) {
        const int m = m0 + j;
        const int n = m + k;
        if (m > M || n > N) continue;  // padding lanes stay all-zero
        row.c[j] = field.c(n, m);
        row.s[j] = field.s(n, m);
        row.a0[j] = rec_a(n, m);
        row.b0[j] = rec_b(n, m);
        row.a1[j] = rec_a(n + 1, m + 1);
        row.b1[j] = rec_b(n + 1, m + 1);
        row.k3[j] = k3_factor(n, m);
      }
      rows.push_back(row);
    }
    blocks_.push_back(blk);
  }
}

template <int L>
const SphericalHarmonicGravity::Row<L>* SphericalHarmonicGravity::rows() const {
  return std::get<std::vector<Row<L>>>(rows_).data();
}

SphericalHarmonicGravity::Workspace SphericalHarmonicGravity::make_workspace() const {
  Workspace ws;
  ws.rm.assign(static_cast<std::size_t>(order_) + kMaxLanes + 2, 0.0);
  ws.im.assign(static_cast<std::size_t>(order_) + kMaxLanes + 2, 0.0);
  return ws;
}

// The degree recursion, block by block: for one rho = R/r and u it calls
// per_block(m0, s1c, s1s, s3c, s3s, s4c, s4s) with the sums over n of each of the block's
// orders (lanes past the order M are zero). Inlined into its callers, so each is compiled
// for the instruction set of its entry point; per lane the operations and their order do not
// depend on L.
template <int L, class PerBlock>
inline __attribute__((always_inline)) void SphericalHarmonicGravity::sum_orders(double rho, double u,
                                                                                PerBlock&& per_block) const {
  using V = Lanes<L>;
  const int M = order_;
  const double urho = u * rho, rho2 = rho * rho;
  const V U = V{} + urho, R2 = V{} + rho2;
  double rho_m0 = 1.0;  // rho^m0 for the current block's first order
  const Row<L>* all = rows<L>();
  for (const Block& blk : blocks_) {
    const int m0 = blk.m0;
    V vc, wn1, f;
    double rp = rho_m0;
    for (int j = 0; j < L; ++j) {
      const int m = m0 + j;
      const bool live = m <= M;
      vc[j] = live ? rp * sectoral_[m] : 0.0;
      wn1[j] = live ? rp * rho * sectoral_[m + 1] : 0.0;
      f[j] = 2.0 * m + 1.0;  // n + m + 1 at n = m
      rp *= rho;
    }
    V vp = V{}, wn = V{};
    const Row<L>* row = all + blk.first;
    V s1c = row->c * vc, s1s = row->s * vc;
    V s3c = V{}, s3s = V{};
    V s4c = f * s1c, s4s = f * s1s;
    const V one = V{} + 1.0;
    for (int k = 1; k < blk.steps; ++k) {
      const Row<L>& q = row[k];
      const V vnew = q.a0 * U * vc - q.b0 * R2 * vp;
      vp = vc;
      vc = vnew;
      const V wnew = q.a1 * U * wn1 - q.b1 * R2 * wn;
      wn = wn1;
      wn1 = wnew;
      f += one;
      s1c += q.c * vnew;
      s1s += q.s * vnew;
      const V w3 = q.k3 * wn;
      s3c += q.c * w3;
      s3s += q.s * w3;
      const V fv = f * vnew;
      s4c += q.c * fv;
      s4s += q.s * fv;
    }
    per_block(m0, s1c, s1s, s3c, s3s, s4c, s4s);
    rho_m0 = rp;
  }
}

namespace {

// The point-dependent part of the combination, written once for T = double (one point) and
// T = a lane vector of points (combine_row): the order's sums stay scalars, which GCC broadcasts
// without arithmetic, so a lane does the operations of the scalar code in the same order and
// they contract into the same multiply-adds.

// (s + i t)^m for m = 0..M+1 into rm, im.
template <class T>
inline void powers_of_s_it(const T& s, const T& t, int M, T* rm, T* im) {
  rm[0] = T{} + 1.0;
  im[0] = T{};
  for (int m = 1; m <= M + 1; ++m) {
    rm[m] = s * rm[m - 1] - t * im[m - 1];
    im[m] = s * im[m - 1] + t * rm[m - 1];
  }
}

// One order's contribution to the potential and Pines' a1..a4 (the header's formulas).
template <class T>
struct PinesSums {
  T pot{}, a1{}, a2{}, a3{}, a4{};
  inline void add(int m, double s1c, double s1s, double s3c, double s3s, double s4c, double s4s, const T* rm,
                  const T* im) {
    const T rmm = rm[m], imm = im[m];
    pot += s1c * rmm + s1s * imm;
    if (m > 0) {
      const T rm1 = rm[m - 1], im1 = im[m - 1];
      a1 += m * (s1c * rm1 + s1s * im1);
      a2 += m * (s1s * rm1 - s1c * im1);
    }
    a3 += s3c * rmm + s3s * imm;
    a4 -= s4c * rmm + s4s * imm;
  }
};

}  // namespace

// One block's orders added to the sums, from the block's lane vectors: acceleration() and
// acceleration_from_sums() both go through this one piece of code.
template <class Lanes>
inline void combine_block(PinesSums<double>& p, int m0, const Lanes& s1c, const Lanes& s1s, const Lanes& s3c,
                          const Lanes& s3s, const Lanes& s4c, const Lanes& s4s, const double* rm, const double* im,
                          int M, int lanes) {
  for (int j = 0; j < lanes && m0 + j <= M; ++j)
    p.add(m0 + j, s1c[j], s1s[j], s3c[j], s3s[j], s4c[j], s4s[j], rm, im);
}

template <int L>
inline __attribute__((always_inline)) Eigen::Vector3d SphericalHarmonicGravity::accelerate(const Eigen::Vector3d& r,
                                                                                         Workspace& ws,
                                                                                         double* potential) const {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double inv_r = 1.0 / rn;
  const double s = r.x() * inv_r, t = r.y() * inv_r, u = r.z() * inv_r;
  const double rho = radius_ * inv_r;
  const int M = order_;
  double* rm = ws.rm.data();
  double* im = ws.im.data();
  powers_of_s_it(s, t, M, rm, im);
  PinesSums<double> p;
  using V = Lanes<L>;
  sum_orders<L>(rho, u, [&](int m0, const V& s1c, const V& s1s, const V& s3c, const V& s3s, const V& s4c,
                            const V& s4s) { combine_block(p, m0, s1c, s1s, s3c, s3s, s4c, s4s, rm, im, M, L); });
  p.a4 -= u * p.a3;
  const double g = mu_ * inv_r * inv_r;
  if (potential) *potential = mu_ * inv_r * p.pot;
  return {g * (p.a1 + s * p.a4), g * (p.a2 + t * p.a4), g * (p.a3 + u * p.a4)};
}

template <int L>
inline __attribute__((always_inline)) void SphericalHarmonicGravity::sums_into(double rho, double u,
                                                                               OrderSums& out) const {
  out.rho = rho;
  out.u = u;
  out.v.resize(6 * static_cast<std::size_t>(L) * blocks_.size());
  double* v = out.v.data();
  using V = Lanes<L>;
  sum_orders<L>(rho, u, [&](int m0, const V& s1c, const V& s1s, const V& s3c, const V& s3s, const V& s4c,
                            const V& s4s) {
    double* o = v + 6 * m0;  // block m0 / L: its six lane vectors
    for (const V* x : {&s1c, &s1s, &s3c, &s3s, &s4c, &s4s}) {
      for (int j = 0; j < L; ++j) o[j] = (*x)[j];
      o += L;
    }
  });
}

template <int L>
inline __attribute__((always_inline)) Eigen::Vector3d SphericalHarmonicGravity::combine_sums(
    const OrderSums& sums, double s, double t, double inv_r, Workspace& ws) const {
  const int M = order_;
  double* rm = ws.rm.data();
  double* im = ws.im.data();
  powers_of_s_it(s, t, M, rm, im);
  PinesSums<double> p;
  const double* v = sums.v.data();
  for (const Block& blk : blocks_) {
    Lanes<L> x[6];
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < L; ++j) x[k][j] = v[6 * blk.m0 + L * k + j];
    combine_block(p, blk.m0, x[0], x[1], x[2], x[3], x[4], x[5], rm, im, M, L);
  }
  const double u = sums.u;
  p.a4 -= u * p.a3;
  const double g = mu_ * inv_r * inv_r;
  return {g * (p.a1 + s * p.a4), g * (p.a2 + t * p.a4), g * (p.a3 + u * p.a4)};
}

// combine_sums() for a row of points, lanes of points side by side: powers_of_s_it and
// PinesSums on lane vectors, the final products as combine_sums writes them.
template <int L>
inline __attribute__((always_inline)) void SphericalHarmonicGravity::combine_row(const OrderSums& sums,
                                                                                const double* s, const double* t,
                                                                                int count, double inv_r,
                                                                                Eigen::Vector3d* out) const {
  using V = Lanes<L>;
  const int M = order_;
  // (s + i t)^m per lane, in storage aligned for V (std::vector<V> is not, for the 64-byte V
  // of the x86-64-v4 entry point).
  struct Free {
    void operator()(V* p) const { std::free(p); }
  };
  const std::size_t bytes = (static_cast<std::size_t>(M) + 2) * sizeof(V);
  const std::unique_ptr<V[], Free> rm(static_cast<V*>(std::aligned_alloc(sizeof(V), bytes))),
      im(static_cast<V*>(std::aligned_alloc(sizeof(V), bytes)));
  if (!rm || !im) throw std::bad_alloc();
  const double* v = sums.v.data();
  const double u = sums.u;
  const double g = mu_ * inv_r * inv_r;
  for (int k0 = 0; k0 < count; k0 += L) {
    V sv, tv;
    for (int j = 0; j < L; ++j) {
      const int k = std::min(k0 + j, count - 1);  // a short last chunk repeats its last point
      sv[j] = s[k];
      tv[j] = t[k];
    }
    powers_of_s_it(sv, tv, M, rm.get(), im.get());
    PinesSums<V> p;
    for (const Block& blk : blocks_) {
      for (int j = 0; j < L && blk.m0 + j <= M; ++j) {
        const double* x = v + 6 * blk.m0 + j;
        p.add(blk.m0 + j, x[0], x[L], x[2 * L], x[3 * L], x[4 * L], x[5 * L], rm.get(), im.get());
      }
    }
    p.a4 -= u * p.a3;
    const V x = g * (p.a1 + sv * p.a4), y = g * (p.a2 + tv * p.a4), z = g * (p.a3 + u * p.a4);
    for (int j = 0; j < L && k0 + j < count; ++j) out[k0 + j] = {x[j], y[j], z[j]};
  }
}

Eigen::Vector3d SphericalHarmonicGravity::acceleration(const Eigen::Vector3d& r, Workspace& ws,
                                                       double* potential) const {
  return lanes() == 8 ? acceleration8(r, ws, potential) : acceleration4(r, ws, potential);
}
void SphericalHarmonicGravity::order_sums(double rho, double u, OrderSums& out) const {
  lanes() == 8 ? order_sums8(rho, u, out) : order_sums4(rho, u, out);
}
Eigen::Vector3d SphericalHarmonicGravity::acceleration_from_sums(const OrderSums& sums, double s, double t,
                                                                 double inv_r, Workspace& ws) const {
  return lanes() == 8 ? from_sums8(sums, s, t, inv_r, ws) : from_sums4(sums, s, t, inv_r, ws);
}
void SphericalHarmonicGravity::row_from_sums(const OrderSums& sums, const double* s, const double* t, int count,
                                             double inv_r, Eigen::Vector3d* out) const {
  lanes() == 8 ? row_from_sums8(sums, s, t, count, inv_r, out) : row_from_sums4(sums, s, t, count, inv_r, out);
}

PERILUNE_KERNEL_CLONES
Eigen::Vector3d SphericalHarmonicGravity::acceleration4(const Eigen::Vector3d& r, Workspace& ws,
                                                        double* potential) const {
  return accelerate<4>(r, ws, potential);
}
PERILUNE_KERNEL_CLONES
void SphericalHarmonicGravity::order_sums4(double rho, double u, OrderSums& out) const { sums_into<4>(rho, u, out); }
PERILUNE_KERNEL_CLONES
Eigen::Vector3d SphericalHarmonicGravity::from_sums4(const OrderSums& sums, double s, double t, double inv_r,
                                                     Workspace& ws) const {
  return combine_sums<4>(sums, s, t, inv_r, ws);
}

PERILUNE_KERNEL_CLONES
void SphericalHarmonicGravity::row_from_sums4(const OrderSums& sums, const double* s, const double* t, int count,
                                              double inv_r, Eigen::Vector3d* out) const {
  combine_row<4>(sums, s, t, count, inv_r, out);
}

#if PERILUNE_HAS_V4_KERNEL
PERILUNE_KERNEL_V4
void SphericalHarmonicGravity::row_from_sums8(const OrderSums& sums, const double* s, const double* t, int count,
                                              double inv_r, Eigen::Vector3d* out) const {
  combine_row<8>(sums, s, t, count, inv_r, out);
}
PERILUNE_KERNEL_V4
Eigen::Vector3d SphericalHarmonicGravity::acceleration8(const Eigen::Vector3d& r, Workspace& ws,
                                                        double* potential) const {
  return accelerate<8>(r, ws, potential);
}
PERILUNE_KERNEL_V4
void SphericalHarmonicGravity::order_sums8(double rho, double u, OrderSums& out) const { sums_into<8>(rho, u, out); }
PERILUNE_KERNEL_V4
Eigen::Vector3d SphericalHarmonicGravity::from_sums8(const OrderSums& sums, double s, double t, double inv_r,
                                                     Workspace& ws) const {
  return combine_sums<8>(sums, s, t, inv_r, ws);
}
#else
// Never called: the constructor refuses 8 lanes without the x86-64-v4 entry points.
Eigen::Vector3d SphericalHarmonicGravity::acceleration8(const Eigen::Vector3d& r, Workspace& ws,
                                                        double* potential) const {
  return acceleration4(r, ws, potential);
}
void SphericalHarmonicGravity::order_sums8(double rho, double u, OrderSums& out) const { order_sums4(rho, u, out); }
Eigen::Vector3d SphericalHarmonicGravity::from_sums8(const OrderSums& sums, double s, double t, double inv_r,
                                                     Workspace& ws) const {
  return from_sums4(sums, s, t, inv_r, ws);
}
void SphericalHarmonicGravity::row_from_sums8(const OrderSums& sums, const double* s, const double* t, int count,
                                              double inv_r, Eigen::Vector3d* out) const {
  row_from_sums4(sums, s, t, count, inv_r, out);
}
#endif

double SphericalHarmonicGravity::flops_per_evaluation() const {
  double lane_steps = 0.0;
  for (const Block& b : blocks_) lane_steps += static_cast<double>(lanes()) * (b.steps - 1);
  const double orders = order_ + 1.0;
  // Block starts: per lane (2 products for vc, 3 for wn1, 2 for f) + 6 first sums.
  const double block_starts = static_cast<double>(blocks_.size()) * (lanes() * 7.0 + lanes() * 6.0);
  return 25.0 * lane_steps + 6.0 * orders + 18.0 * orders + block_starts + 40.0;
}

}  // namespace perilune::models
