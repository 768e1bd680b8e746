#pragma once
// The doubly averaged zonal + Hill (Earth tidal) problem of a low lunar orbit (Lara, De
// Saedeleer & Ferrer, "Preliminary design of low lunar orbits"; reference
// ../shared/reference/frozen-orbits.md, section 2).
//
// At fixed a, with s = sin I, eta = sqrt(1 - e^2), n_o = sqrt(mu/a^3):
//   Pt = <Z> + (mu/2a)(nu/n_o)^2 (1/8) [(2 - 3 s^2)(2 + 3 e^2) + 15 e^2 s^2 cos 2w]
//   <Z> = (mu/a) sum_{n=2..N} C_n (rho/a)^n eta^(1-2n) Q_n(e, s, w)
//   Q_n = (1/M) sum_{k<M} (1 + e cos f_k)^(n-1) P_n(s sin(f_k + w)),  f_k = 2 pi k / M
// with C_n = sqrt(2n + 1) Cbar_n0 (J_n = -C_n). Each summand is a trigonometric polynomial
// of degree 2n - 1 in the true anomaly f, so M = 2N + 2 equal steps give the exact average
// (to rounding; checked against Q_2 = (3 s^2 - 2)/4, Q_3 = 3 e s (5 s^2 - 4) sin w / 8 and a
// brute-force mean-anomaly average in tests/frozen_orbits_test.cpp).
// Reduced flow (Delaunay L = sqrt(mu a), G = L eta, H = G cos I; partials of Pt analytic):
//   g' = (eta/(L e)) dPt/de - (cos^2 I/(L eta s)) dPt/ds,  G' = dPt/dw,
//   Omega' = (cos I/(L eta s)) dPt/ds.
// Signed e: Pt(-e, s, 90 deg) = Pt(e, s, 270 deg), so frozen orbits are the roots in signed e
// of F(e) = e g'(e, I, 90 deg), smooth through e = 0 (odd zonals give g' ~ A(I)/e there).
#include <vector>

namespace perilune::models {

struct AveragedPartials {
  double value = 0, de = 0, ds = 0, dw = 0;  // Pt and its partials (km^2/s^2 per unit)
};

class AveragedZonalHill {
 public:
  // Unnormalized zonals C_n for n = 0..N (C_0, C_1 ignored); nu in rad/s (0: no Earth).
  AveragedZonalHill(double mu_km3s2, double radius_km, std::vector<double> zonal_cn, double nu_rad_s);

  double mu() const { return mu_; }
  double radius() const { return rho_; }
  int degree() const { return static_cast<int>(cn_.size()) - 1; }
  double nu() const { return nu_; }

  AveragedPartials pt(double a_km, double e, double s, double w) const;
  // The zonal part's quadrature Q_n alone (for tests against closed forms).
  double q_n(int n, double e, double s, double w) const;

  // Rates (rad/s) of the argument of periapsis and of the inertial node.
  double argp_rate(double a_km, double e, double i_rad, double w) const;
  double node_rate(double a_km, double e, double i_rad, double w) const;
  // G' = dPt/dw (the eccentricity's driver): de/dt = -(eta/(L e)) G'.
  double g_momentum_rate(double a_km, double e, double i_rad, double w) const;
  // F(e) = e g'(e, I, 90 deg) in signed e (e < 0: w = 270 deg with |e|).
  double frozen_function(double a_km, double e_signed, double i_rad) const;

 private:
  double mu_, rho_, nu_;
  std::vector<double> cn_;
};

// The frozen orbits at one (a, I): every root of F in signed e over (-e_max, e_max) by a
// scan of `samples` points and TOMS 748, with stability from lambda^2 = (dg'/dG)(dG'/dg) at
// fixed L, H (central differences of the analytic rates): lambda^2 < 0 elliptic (stable,
// libration period 2 pi / sqrt(-lambda^2)), > 0 hyperbolic (e-folding time 1 / lambda).
struct FrozenOrbit {
  double i_deg = 0, e = 0, argp_deg = 90;  // e >= 0, argp 90 or 270
  double e_signed = 0;
  bool stable = false, impact = false;
  double lambda2 = 0;         // 1/s^2
  double period_days = 0;     // libration period (stable) or e-folding time (unstable), days
  int branch = -1;
};
std::vector<FrozenOrbit> frozen_orbits(const AveragedZonalHill& m, double a_km, double i_deg, double e_max, int samples = 4000);

}  // namespace perilune::models
