#include "models/cr3bp/equilibria.hpp"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>

#include "models/cr3bp/cr3bp_dynamics.hpp"

namespace perilune::models {
namespace {

using Vec3 = Eigen::Vector3d;

// Newton on F(r) = grad Omega(r) + a (in the plane when a_z = 0).
std::optional<Vec3> newton(double mu, const Vec3& a, Vec3 r) {
  const bool planar = a.z() == 0.0;
  for (int it = 0; it < 60; ++it) {
    const Vec3 F = Cr3bpDynamics::grad_omega(mu, r) + a;
    if (!F.allFinite()) return std::nullopt;
    if (F.norm() < 1e-14) return r;
    const Eigen::Matrix3d H = Cr3bpDynamics::hessian_omega(mu, r);
    Vec3 step;
    if (planar) {
      const Eigen::Matrix2d H2 = H.topLeftCorner<2, 2>();
      if (std::abs(H2.determinant()) < 1e-300) return std::nullopt;
      const Eigen::Vector2d s2 = H2.partialPivLu().solve(F.head<2>());
      step = Vec3(s2.x(), s2.y(), 0.0);
    } else {
      step = H.partialPivLu().solve(F);
    }
    // Damped: never jump more than 0.2 DU (the potential is singular at the primaries).
    const double n = step.norm();
    if (n > 0.2) step *= 0.2 / n;
    r -= step;
    if (r.norm() > 3.0) return std::nullopt;
  }
  const Vec3 F = Cr3bpDynamics::grad_omega(mu, r) + a;
  return F.norm() < 1e-12 ? std::optional<Vec3>(r) : std::nullopt;
}

double gateway_jacobi(double mu, const Vec3& a, const Vec3& r) { return 2.0 * Cr3bpDynamics::omega(mu, r) + 2.0 * a.dot(r); }

bool is_saddle(double mu, const Vec3& r) {
  // Effective potential 2 Omega + 2 a.r has the Hessian of 2 Omega (a.r is linear).
  return Cr3bpDynamics::hessian_omega(mu, r).topLeftCorner<2, 2>().determinant() < 0.0;
}

// Ballistic collinear points from the quintic of each segment (Newton from the Hill radius).
double ballistic_collinear(double mu, int which) {
  const double h = std::cbrt(mu / 3.0);
  Vec3 r = which == 1 ? Vec3(1 - mu - h, 0, 0) : which == 2 ? Vec3(1 - mu + h, 0, 0) : Vec3(-1 - 5.0 * mu / 12.0, 0, 0);
  const auto s = newton(mu, Vec3::Zero(), r);
  return s ? s->x() : r.x();
}

}  // namespace

Vec3 in_plane_thrust(double a_lt, double alpha) { return a_lt * Vec3(std::cos(alpha), std::sin(alpha), 0.0); }

std::vector<Equilibrium> equilibria(double mu, const Vec3& a) {
  std::vector<Equilibrium> out;
  auto add = [&](const Vec3& r) {
    for (const Equilibrium& e : out)
      if ((e.r - r).norm() < 1e-9) return;
    Equilibrium e;
    e.r = r;
    e.jacobi = gateway_jacobi(mu, a, r);
    e.saddle = is_saddle(mu, r);
    out.push_back(e);
  };
  for (double x = -1.6; x <= 1.6 + 1e-12; x += 0.05)
    for (double y = -1.6; y <= 1.6 + 1e-12; y += 0.05) {
      // Skip starts on a primary (singular).
      if (std::hypot(x + mu, y) < 1e-3 || std::hypot(x - 1 + mu, y) < 1e-3) continue;
      if (const auto r = newton(mu, a, Vec3(x, y, 0.0))) add(*r);
    }
  for (const Equilibrium& g : gateways(mu, a))
    for (Equilibrium& e : out)
      if ((e.r - g.r).norm() < 1e-8) e.label = g.label;
  std::sort(out.begin(), out.end(), [](const Equilibrium& p, const Equilibrium& q) { return p.r.x() < q.r.x(); });
  return out;
}

std::vector<Equilibrium> gateways(double mu, const Vec3& a) {
  std::vector<Equilibrium> out;
  auto make = [&](const Vec3& r, const char* label) {
    Equilibrium e;
    e.r = r;
    e.jacobi = gateway_jacobi(mu, a, r);
    e.saddle = is_saddle(mu, r);
    e.label = label;
    out.push_back(e);
  };
  // L1, L2 by continuation in the thrust magnitude from the ballistic points (20 steps).
  for (int which : {1, 2}) {
    Vec3 r(ballistic_collinear(mu, which), 0.0, 0.0);
    bool ok = true;
    for (int k = 1; k <= 20 && ok; ++k) {
      const auto s = newton(mu, a * (k / 20.0), r);
      if (s) r = *s;
      else ok = false;
    }
    if (ok && is_saddle(mu, r)) make(r, which == 1 ? "L1" : "L2");
  }
  // The outer saddle: Newton from starts on the unit circle away from the Moon; the saddle
  // furthest from the Moon is "L3" (it exists only for some thrust angles).
  std::optional<Vec3> l3;
  for (int k = 0; k < 72; ++k) {
    const double th = 2 * M_PI * k / 72;
    const Vec3 start(std::cos(th), std::sin(th), 0.0);
    if (start.x() > 0.5) continue;
    const auto r = newton(mu, a, start);
    if (!r || !is_saddle(mu, *r) || r->x() > 0.5) continue;
    if (!l3 || r->x() < l3->x()) l3 = r;
  }
  if (l3) make(*l3, "L3");
  return out;
}

std::optional<Equilibrium> gateway(const std::vector<Equilibrium>& eq, const std::string& label) {
  for (const Equilibrium& e : eq)
    if (e.label == label) return e;
  return std::nullopt;
}

std::vector<double> roots_in_alpha(const std::function<double(double)>& f, double step) {
  std::vector<double> roots;
  double a = -M_PI, fa = f(a);
  const int n = static_cast<int>(std::ceil(2 * M_PI / step));
  for (int k = 1; k <= n; ++k) {
    const double b = std::min(M_PI, -M_PI + k * 2 * M_PI / n), fb = f(b);
    if (std::isfinite(fa) && std::isfinite(fb) && (fa == 0.0 || (fa < 0) != (fb < 0))) {
      if (fa == 0.0) {
        roots.push_back(a);
      } else {
        boost::uintmax_t iters = 100;
        const auto r = boost::math::tools::toms748_solve(f, a, b, fa, fb,
                                                         [](double l, double u) { return std::abs(u - l) < 1e-12; }, iters);
        roots.push_back(0.5 * (r.first + r.second));
      }
    }
    a = b;
    fa = fb;
  }
  return roots;
}

}  // namespace perilune::models
