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

// Compiled for x86-64-v3 (AVX2 + FMA) and the baseline; the loader picks the best the CPU
// runs, so the portable build still uses FMA where it exists (GCC function multiversioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(PERILUNE_NO_CLONES)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
Eigen::Vector3d SphericalHarmonicGravity::acceleration(const Eigen::Vector3d& r, Workspace& ws,
                                                       double* potential) const {
  constexpr int L = kLanes;
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double inv_r = 1.0 / rn;
  const double s = r.x() * inv_r, t = r.y() * inv_r, u = r.z() * inv_r;
  const double rho = radius_ * inv_r;
  const double urho = u * rho, rho2 = rho * rho;

  // (s + i t)^m for m = 0..M+1
  const int M = order_;
  double* rm = ws.rm.data();
  double* im = ws.im.data();
  rm[0] = 1.0;
  im[0] = 0.0;
  for (int m = 1; m <= M + 1; ++m) {
    rm[m] = s * rm[m - 1] - t * im[m - 1];
    im[m] = s * im[m - 1] + t * rm[m - 1];
  }

  double pot = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0;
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
    for (int j = 0; j < L; ++j) {
      const int m = m0 + j;
      if (m > M) break;
      const double rmm = rm[m], imm = im[m];
      pot += s1c[j] * rmm + s1s[j] * imm;
      if (m > 0) {
        const double rm1 = rm[m - 1], im1 = im[m - 1];
        a1 += m * (s1c[j] * rm1 + s1s[j] * im1);
        a2 += m * (s1s[j] * rm1 - s1c[j] * im1);
      }
      a3 += s3c[j] * rmm + s3s[j] * imm;
      a4 -= s4c[j] * rmm + s4s[j] * imm;
    }
    rho_m0 = rp;
  }
  a4 -= u * a3;
  const double g = mu_ * inv_r * inv_r;
  if (potential) *potential = mu_ * inv_r * pot;
  return {g * (a1 + s * a4), g * (a2 + t * a4), g * (a3 + u * a4)};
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
