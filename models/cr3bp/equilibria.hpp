#pragma once
// Equilibria of the low-thrust CR3BP and the gateways they open (reference section 2).
//
// An equilibrium solves grad Omega(r) + a = 0. Every root is found by Newton (Hessian of
// Omega) from a grid of starts over the plane (|x|, |y| <= 1.6 DU; z = 0 for in-plane
// thrust, a 3-D Newton otherwise), merged within 1e-9 DU, and classified by the Hessian of
// the effective potential 2 Omega + 2 a.r: a saddle (det < 0 in the plane, a gateway) or an
// extremum. The two collinear-type saddles nearest the Moon are labelled L1 (inside, x < 1 - mu)
// and L2 (outside) by continuation from the ballistic points; any further saddle on the far
// side is L3. Gateway value C_Li = 2 Omega(r_i) + 2 a.r_i; the neck at Li is open for a
// Jacobi value C iff C < C_Li. Accuracy: roots to 1e-13 DU (Newton, quadratic convergence).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace perilune::models {

struct Equilibrium {
  Eigen::Vector3d r;
  double jacobi = 0.0;  // C_L = 2 Omega + 2 a.r
  bool saddle = false;
  std::string label;  // "L1", "L2", "L3" for gateways found by continuation, else ""
};

// All equilibria for the thrust acceleration vector a (canonical units).
std::vector<Equilibrium> equilibria(double mu, const Eigen::Vector3d& a);
// The gateways only (L1, L2 by continuation from the ballistic points; the outer saddle L3
// by Newton from starts on the unit circle): cheap enough to scan in alpha.
std::vector<Equilibrium> gateways(double mu, const Eigen::Vector3d& a);
// The labelled gateway, if it exists for this thrust.
std::optional<Equilibrium> gateway(const std::vector<Equilibrium>& eq, const std::string& label);

// In-plane thrust (beta = 0) of magnitude a_lt at angle alpha (radians).
Eigen::Vector3d in_plane_thrust(double a_lt, double alpha);

// Angles alpha in [-pi, pi] where f(alpha) changes sign, bracketed by a scan at `step` rad
// and located by TOMS 748 (Boost.Math) to 1e-12 rad; where f is NaN (e.g. L3 absent) there
// is no root.
std::vector<double> roots_in_alpha(const std::function<double(double)>& f, double step);

}  // namespace perilune::models
