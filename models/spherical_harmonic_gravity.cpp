#include "models/spherical_harmonic_gravity.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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

SphericalHarmonicGravity::SphericalHarmonicGravity(const GravityField& field, int degree,
                                                   int order)
    : degree_(degree), order_(order), mu_(field.mu_km3s2), radius_(field.radius_km) {
  if (degree < 0 || order < 0 || order > degree || degree > field.degree ||
      order > field.order) {
    throw std::invalid_argument("gravity field '" + field.name + "' holds degree " +
                                std::to_string(field.degree) + " and order " +
                                std::to_string(field.order) + "; requested " +
                                std::to_string(degree) + "x" + std::to_string(order));
  }
  const int N = degree, M = order;
  sectoral_.assign(static_cast<std::size_t>(M) + 2, 1.0);
  if (M + 1 >= 1) sectoral_[1] = std::sqrt(3.0);
  for (int m = 2; m <= M + 1; ++m) {
    sectoral_[m] = std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * sectoral_[m - 1];
  }
  for (int m0 = 0; m0 <= M; m0 += kLanes) {
    Block blk;
    blk.m0 = m0;
    blk.steps = N - m0 + 1;
    blk.first = rows_.size();
    for (int k = 0; k < blk.steps; ++k) {
      Row row{};
      for (int j = 0; j < kLanes; ++j) {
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
      rows_.push_back(row);
    }
    blocks_.push_back(blk);
  }
}

SphericalHarmonicGravity::Workspace SphericalHarmonicGravity::make_workspace() const {
  Workspace ws;
  ws.rm.assign(static_cast<std::size_t>(order_) + kLanes + 2, 0.0);
  ws.im.assign(static_cast<std::size_t>(order_) + kLanes + 2, 0.0);
  return ws;
}

// The degree recursion, block by block: for one rho = R/r and u it calls
// per_block(m0, s1c, s1s, s3c, s3s, s4c, s4s) with the sums over n of each of the block's
// orders (lanes past the order M are zero). Inlined into its callers, so each is compiled
// for the instruction set of its clone.
template <class PerBlock>
inline void SphericalHarmonicGravity::sum_orders(double rho, double u, PerBlock&& per_block) const {
  constexpr int L = kLanes;
  const int M = order_;
  const double urho = u * rho, rho2 = rho * rho;
  const Lanes U = {urho, urho, urho, urho}, R2 = {rho2, rho2, rho2, rho2};
  double rho_m0 = 1.0;  // rho^m0 for the current block's first order
  for (const Block& blk : blocks_) {
    const int m0 = blk.m0;
    Lanes vc, wn1, f;
    double rp = rho_m0;
    for (int j = 0; j < L; ++j) {
      const int m = m0 + j;
      const bool live = m <= M;
      vc[j] = live ? rp * sectoral_[m] : 0.0;
      wn1[j] = live ? rp * rho * sectoral_[m + 1] : 0.0;
      f[j] = 2.0 * m + 1.0;  // n + m + 1 at n = m
      rp *= rho;
    }
    Lanes vp = {0, 0, 0, 0}, wn = {0, 0, 0, 0};
    const Row* row = rows_.data() + blk.first;
    Lanes s1c = row->c * vc, s1s = row->s * vc;
    Lanes s3c = {0, 0, 0, 0}, s3s = {0, 0, 0, 0};
    Lanes s4c = f * s1c, s4s = f * s1s;
    const Lanes one = {1, 1, 1, 1};
    for (int k = 1; k < blk.steps; ++k) {
      const Row& q = row[k];
      const Lanes vnew = q.a0 * U * vc - q.b0 * R2 * vp;
      vp = vc;
      vc = vnew;
      const Lanes wnew = q.a1 * U * wn1 - q.b1 * R2 * wn;
      wn = wn1;
      wn1 = wnew;
      f += one;
      s1c += q.c * vnew;
      s1s += q.s * vnew;
      const Lanes w3 = q.k3 * wn;
      s3c += q.c * w3;
      s3s += q.s * w3;
      const Lanes fv = f * vnew;
      s4c += q.c * fv;
      s4s += q.s * fv;
    }
    per_block(m0, s1c, s1s, s3c, s3s, s4c, s4s);
    rho_m0 = rp;
  }
}

namespace {

// (s + i t)^m for m = 0..M+1 into rm, im.
void powers_of_s_it(double s, double t, int M, double* rm, double* im) {
  rm[0] = 1.0;
  im[0] = 0.0;
  for (int m = 1; m <= M + 1; ++m) {
    rm[m] = s * rm[m - 1] - t * im[m - 1];
    im[m] = s * im[m - 1] + t * rm[m - 1];
  }
}

// One order's contribution to the potential and Pines' a1..a4 (the header's formulas).
struct PinesSums {
  double pot = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0;
  inline void add(int m, double s1c, double s1s, double s3c, double s3s, double s4c, double s4s, const double* rm,
                  const double* im) {
    const double rmm = rm[m], imm = im[m];
    pot += s1c * rmm + s1s * imm;
    if (m > 0) {
      const double rm1 = rm[m - 1], im1 = im[m - 1];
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
inline void combine_block(PinesSums& p, int m0, const Lanes& s1c, const Lanes& s1s, const Lanes& s3c,
                          const Lanes& s3s, const Lanes& s4c, const Lanes& s4s, const double* rm, const double* im,
                          int M, int lanes) {
  for (int j = 0; j < lanes && m0 + j <= M; ++j)
    p.add(m0 + j, s1c[j], s1s[j], s3c[j], s3s[j], s4c[j], s4s[j], rm, im);
}

// Compiled for x86-64-v3 (AVX2 + FMA) and the baseline; the loader picks the best the CPU
// runs, so the portable build still uses FMA where it exists (GCC function multiversioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(PERILUNE_NO_CLONES)
#define PERILUNE_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PERILUNE_KERNEL_CLONES
#endif

PERILUNE_KERNEL_CLONES
Eigen::Vector3d SphericalHarmonicGravity::acceleration(const Eigen::Vector3d& r, Workspace& ws,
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
  PinesSums p;
  sum_orders(rho, u, [&](int m0, const Lanes& s1c, const Lanes& s1s, const Lanes& s3c, const Lanes& s3s,
                         const Lanes& s4c, const Lanes& s4s) { combine_block(p, m0, s1c, s1s, s3c, s3s, s4c, s4s, rm, im, M, kLanes); });
  p.a4 -= u * p.a3;
  const double g = mu_ * inv_r * inv_r;
  if (potential) *potential = mu_ * inv_r * p.pot;
  return {g * (p.a1 + s * p.a4), g * (p.a2 + t * p.a4), g * (p.a3 + u * p.a4)};
}

PERILUNE_KERNEL_CLONES
void SphericalHarmonicGravity::order_sums(double rho, double u, OrderSums& out) const {
  out.rho = rho;
  out.u = u;
  out.v.resize(6 * kLanes * blocks_.size());
  double* v = out.v.data();
  sum_orders(rho, u, [&](int m0, const Lanes& s1c, const Lanes& s1s, const Lanes& s3c, const Lanes& s3s,
                         const Lanes& s4c, const Lanes& s4s) {
    double* o = v + 6 * m0;  // block m0 / kLanes: its six lane vectors
    for (const Lanes* x : {&s1c, &s1s, &s3c, &s3s, &s4c, &s4s}) {
      for (int j = 0; j < kLanes; ++j) o[j] = (*x)[j];
      o += kLanes;
    }
  });
}

PERILUNE_KERNEL_CLONES
Eigen::Vector3d SphericalHarmonicGravity::acceleration_from_sums(const OrderSums& sums, double s, double t,
                                                                 double inv_r, Workspace& ws) const {
  const int M = order_;
  double* rm = ws.rm.data();
  double* im = ws.im.data();
  powers_of_s_it(s, t, M, rm, im);
  PinesSums p;
  const double* v = sums.v.data();
  for (const Block& blk : blocks_) {
    Lanes x[6];
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < kLanes; ++j) x[k][j] = v[6 * blk.m0 + kLanes * k + j];
    combine_block(p, blk.m0, x[0], x[1], x[2], x[3], x[4], x[5], rm, im, M, kLanes);
  }
  const double u = sums.u;
  p.a4 -= u * p.a3;
  const double g = mu_ * inv_r * inv_r;
  return {g * (p.a1 + s * p.a4), g * (p.a2 + t * p.a4), g * (p.a3 + u * p.a4)};
}

double SphericalHarmonicGravity::flops_per_evaluation() const {
  double lane_steps = 0.0;
  for (const Block& b : blocks_) lane_steps += static_cast<double>(kLanes) * (b.steps - 1);
  const double orders = order_ + 1.0;
  // Block starts: 4 lanes x (2 products for vc, 3 for wn1, 2 for f) + 6 first sums.
  const double block_starts = static_cast<double>(blocks_.size()) * (kLanes * 7.0 + kLanes * 6.0);
  return 25.0 * lane_steps + 6.0 * orders + 18.0 * orders + block_starts + 40.0;
}

}  // namespace perilune::models
