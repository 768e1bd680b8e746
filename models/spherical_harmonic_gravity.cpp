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
double k4_factor(int n, int m) {
  const double f = m == 0 ? 0.5 : 1.0;
  return std::sqrt(f * (2.0 * n + 1.0) / (2.0 * n + 3.0) * (n + m + 1.0) * (n + m + 2.0));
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
        row.k4[j] = k4_factor(n, m);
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
  // rho^m0 for the current block's first order
  double rho_m0 = 1.0;
  double rho_pow_lane[L];
  for (const Block& blk : blocks_) {
    const int m0 = blk.m0;
    double vp[L], vc[L], wn[L], wn1[L];
    double s1c[L], s1s[L], s3c[L], s3s[L], s4c[L], s4s[L];
    double rp = rho_m0;
    for (int j = 0; j < L; ++j) {
      rho_pow_lane[j] = rp;
      rp *= rho;
    }
    for (int j = 0; j < L; ++j) {
      const int m = m0 + j;
      const bool live = m <= M;
      vp[j] = 0.0;
      vc[j] = live ? rho_pow_lane[j] * sectoral_[m] : 0.0;
      wn[j] = 0.0;
      wn1[j] = live ? rho_pow_lane[j] * rho * sectoral_[m + 1] : 0.0;
    }
    const Row* row = rows_.data() + blk.first;
    for (int j = 0; j < L; ++j) {
      s1c[j] = row->c[j] * vc[j];
      s1s[j] = row->s[j] * vc[j];
      s3c[j] = 0.0;
      s3s[j] = 0.0;
      const double w4 = row->k4[j] * wn1[j];
      s4c[j] = row->c[j] * w4;
      s4s[j] = row->s[j] * w4;
    }
    for (int k = 1; k < blk.steps; ++k) {
      const Row& q = row[k];
#pragma GCC ivdep
      for (int j = 0; j < L; ++j) {
        const double vnew = q.a0[j] * urho * vc[j] - q.b0[j] * rho2 * vp[j];
        vp[j] = vc[j];
        vc[j] = vnew;
        const double wnew = q.a1[j] * urho * wn1[j] - q.b1[j] * rho2 * wn[j];
        wn[j] = wn1[j];
        wn1[j] = wnew;
        s1c[j] += q.c[j] * vnew;
        s1s[j] += q.s[j] * vnew;
        const double w3 = q.k3[j] * wn[j];
        s3c[j] += q.c[j] * w3;
        s3s[j] += q.s[j] * w3;
        const double w4 = q.k4[j] * wnew;
        s4c[j] += q.c[j] * w4;
        s4s[j] += q.s[j] * w4;
      }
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
  a4 /= rho;
  const double g = mu_ * inv_r * inv_r;
  if (potential) *potential = mu_ * inv_r * pot;
  return {g * (a1 + s * a4), g * (a2 + t * a4), g * (a3 + u * a4)};
}

}  // namespace perilune::models
