#include "models/frozen/averaged_zonal_hill.hpp"

#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <stdexcept>

namespace perilune::models {

AveragedZonalHill::AveragedZonalHill(double mu, double rho, std::vector<double> cn, double nu)
    : mu_(mu), rho_(rho), nu_(nu), cn_(std::move(cn)) {
  if (cn_.size() < 3) throw std::invalid_argument("averaged zonal model needs zonals up to degree 2 at least");
}

double AveragedZonalHill::q_n(int n, double e, double s, double w) const {
  const int M = 2 * degree() + 2;
  double sum = 0.0;
  for (int k = 0; k < M; ++k) {
    const double f = 2.0 * M_PI * k / M;
    const double x = s * std::sin(f + w);
    double p0 = 1.0, p1 = x;
    for (int j = 1; j < n; ++j) {
      const double p2 = ((2.0 * j + 1.0) * x * p1 - j * p0) / (j + 1.0);
      p0 = p1;
      p1 = p2;
    }
    sum += std::pow(1.0 + e * std::cos(f), n - 1) * (n == 0 ? 1.0 : p1);
  }
  return sum / M;
}

AveragedPartials AveragedZonalHill::pt(double a, double e, double s, double w) const {
  const int N = degree(), M = 2 * N + 2;
  const double eta = std::sqrt(1.0 - e * e);
  // Per degree: sums over the quadrature of (1+e cos f)^(n-1) P_n, and their partials.
  std::vector<double> q(N + 1, 0.0), qe(N + 1, 0.0), qs(N + 1, 0.0), qw(N + 1, 0.0);
  std::vector<double> P(N + 1), dP(N + 1);
  for (int k = 0; k < M; ++k) {
    const double f = 2.0 * M_PI * k / M;
    const double sf = std::sin(f + w), cf = std::cos(f + w), c = std::cos(f);
    const double x = s * sf, one = 1.0 + e * c;
    P[0] = 1.0;
    P[1] = x;
    dP[0] = 0.0;
    dP[1] = 1.0;
    for (int j = 1; j < N; ++j) {
      P[j + 1] = ((2.0 * j + 1.0) * x * P[j] - j * P[j - 1]) / (j + 1.0);
      dP[j + 1] = dP[j - 1] + (2.0 * j + 1.0) * P[j];  // P'_{n+1} = P'_{n-1} + (2n+1) P_n
    }
    double pw = one;  // (1 + e cos f)^(n-1), from n = 2
    double pw_prev = 1.0;  // (1 + e cos f)^(n-2)
    for (int n = 2; n <= N; ++n) {
      q[n] += pw * P[n];
      qe[n] += (n - 1) * pw_prev * c * P[n];
      qs[n] += pw * dP[n] * sf;
      qw[n] += pw * dP[n] * s * cf;
      pw_prev = pw;
      pw *= one;
    }
  }
  AveragedPartials r;
  double ratio = rho_ / a;
  double rn = ratio;  // (rho/a)^n
  for (int n = 2; n <= N; ++n) {
    rn *= ratio;
    const double coef = mu_ / a * cn_[static_cast<std::size_t>(n)] * rn / M;
    const double en = std::pow(eta, 1 - 2 * n);                    // eta^(1-2n)
    const double den = (2.0 * n - 1.0) * e * std::pow(eta, -2 * n - 1);  // d/de of eta^(1-2n)
    r.value += coef * en * q[n];
    r.de += coef * (den * q[n] + en * qe[n]);
    r.ds += coef * en * qs[n];
    r.dw += coef * en * qw[n];
  }
  // Hill term: K [(2 - 3 s^2)(2 + 3 e^2) + 15 e^2 s^2 cos 2w], K = nu^2 a^2 / 16.
  const double K = nu_ * nu_ * a * a / 16.0, c2w = std::cos(2 * w), s2w = std::sin(2 * w);
  r.value += K * ((2 - 3 * s * s) * (2 + 3 * e * e) + 15 * e * e * s * s * c2w);
  r.de += K * ((2 - 3 * s * s) * 6 * e + 30 * e * s * s * c2w);
  r.ds += K * (-6 * s * (2 + 3 * e * e) + 30 * e * e * s * c2w);
  r.dw += K * (-30 * e * e * s * s * s2w);
  return r;
}

double AveragedZonalHill::argp_rate(double a, double e, double i, double w) const {
  const double s = std::sin(i), c = std::cos(i), eta = std::sqrt(1 - e * e), L = std::sqrt(mu_ * a);
  const AveragedPartials p = pt(a, e, s, w);
  return eta / (L * e) * p.de - c * c / (L * eta * s) * p.ds;
}

double AveragedZonalHill::node_rate(double a, double e, double i, double w) const {
  const double s = std::sin(i), c = std::cos(i), eta = std::sqrt(1 - e * e), L = std::sqrt(mu_ * a);
  return c / (L * eta * s) * pt(a, e, s, w).ds;
}

double AveragedZonalHill::g_momentum_rate(double a, double e, double i, double w) const {
  return pt(a, e, std::sin(i), w).dw;
}

double AveragedZonalHill::frozen_function(double a, double e, double i) const {
  const double s = std::sin(i), c = std::cos(i), eta = std::sqrt(1 - e * e), L = std::sqrt(mu_ * a);
  const AveragedPartials p = pt(a, e, s, M_PI / 2);
  return eta / L * p.de - e * c * c / (L * eta * s) * p.ds;
}

std::vector<FrozenOrbit> frozen_orbits(const AveragedZonalHill& m, double a, double i_deg, double e_max, int samples) {
  const double i = i_deg * M_PI / 180.0;
  auto F = [&](double e) { return m.frozen_function(a, e, i); };
  std::vector<FrozenOrbit> out;
  double e0 = -e_max, f0 = F(e0);
  for (int k = 1; k <= samples; ++k) {
    const double e1 = -e_max + 2.0 * e_max * k / samples, f1 = F(e1);
    if (std::isfinite(f0) && std::isfinite(f1) && (f0 < 0) != (f1 < 0)) {
      boost::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(F, e0, e1, f0, f1, [](double l, double u) { return std::abs(u - l) < 1e-15; }, iters);
      FrozenOrbit o;
      o.i_deg = i_deg;
      o.e_signed = 0.5 * (r.first + r.second);
      o.e = std::abs(o.e_signed);
      o.argp_deg = o.e_signed >= 0 ? 90.0 : 270.0;
      o.impact = a * (1.0 - o.e) <= m.radius();
      // lambda^2 = (dg'/dG)(dG'/dg) at fixed L, H, via e and I: dG = -(L e / eta) de (H
      // fixed also moves I: dI/dG = cos I / (G sin I)).
      const double w = o.argp_deg * M_PI / 180.0, e = std::max(o.e, 1e-9);
      const double L = std::sqrt(m.mu() * a), eta = std::sqrt(1 - e * e), G = L * eta;
      const double he = 1e-6 * std::max(e, 1e-3), hi = 1e-6;
      const double dg_de = (m.argp_rate(a, e + he, i, w) - m.argp_rate(a, e - he, i, w)) / (2 * he);
      const double dg_di = (m.argp_rate(a, e, i + hi, w) - m.argp_rate(a, e, i - hi, w)) / (2 * hi);
      const double dg_dG = dg_de * (-eta / (L * e)) + dg_di * std::cos(i) / (G * std::sin(i));
      const double hw = 1e-5;
      const double dGdot_dg = (m.g_momentum_rate(a, e, i, w + hw) - m.g_momentum_rate(a, e, i, w - hw)) / (2 * hw);
      o.lambda2 = dg_dG * dGdot_dg;
      o.stable = o.lambda2 < 0;
      o.period_days = (o.stable ? 2 * M_PI / std::sqrt(-o.lambda2) : 1.0 / std::sqrt(o.lambda2)) / 86400.0;
      out.push_back(o);
    }
    e0 = e1;
    f0 = f1;
  }
  return out;
}

}  // namespace perilune::models
