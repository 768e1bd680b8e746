#include "models/orbital_elements.hpp"

#include <cmath>
#include <stdexcept>

#include "models/constants.hpp"

namespace perilune::models {
namespace {

constexpr double kTwoPi = 2.0 * constants::kPi;

double wrap_2pi(double x) {
  x = std::fmod(x, kTwoPi);
  return x < 0.0 ? x + kTwoPi : x;
}

}  // namespace

double eccentric_from_mean(double M, double e) {
  M = std::remainder(M, kTwoPi);
  double E = e < 0.8 ? M : constants::kPi * (M < 0 ? -1.0 : 1.0);
  for (int it = 0; it < 50; ++it) {
    const double f = E - e * std::sin(E) - M;
    const double dE = f / (1.0 - e * std::cos(E));
    E -= dE;
    if (std::abs(dE) < 1e-15) break;
  }
  return E;
}

double true_from_eccentric(double E, double e) {
  return 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(0.5 * E),
                          std::sqrt(1.0 - e) * std::cos(0.5 * E));
}

double eccentric_from_true(double f, double e) {
  return 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(0.5 * f),
                          std::sqrt(1.0 + e) * std::cos(0.5 * f));
}

namespace {

// The quantities both conversions share, computed in one place so that they agree to the bit.
struct Shape {
  double rn, v2, hn, e, a, i;
  Vec3 h, hhat, evec;
};

// kEstimate: the inclination from h itself by sqrt (the estimate route), hhat left unset.
template <bool kEstimate = false>
Shape shape_of(const Vec3& r, const Vec3& v, double mu) {
  Shape s;
  s.rn = r.norm();
  s.v2 = v.squaredNorm();
  s.h = r.cross(v);
  s.hn = s.h.norm();
  s.evec = ((s.v2 - mu / s.rn) * r - r.dot(v) * v) / mu;
  s.e = s.evec.norm();
  s.a = 1.0 / (2.0 / s.rn - s.v2 / mu);
  if constexpr (kEstimate) {
    s.i = std::atan2(std::sqrt(s.h.x() * s.h.x() + s.h.y() * s.h.y()), s.h.z());
  } else {
    s.hhat = s.h / s.hn;
    s.i = std::atan2(std::hypot(s.hhat.x(), s.hhat.y()), s.hhat.z());
  }
  return s;
}

template <bool kEstimate>
ShapeWithVectors shape_with_vectors(const Vec3& r, const Vec3& v, double mu) {
  const Shape s = shape_of<kEstimate>(r, v, mu);
  ShapeWithVectors out;
  OsculatingDetail& d = out.shape;
  d.el.a = s.a;
  d.el.e = s.e;
  d.el.i = s.i;
  d.mean_motion = s.a > 0 ? std::sqrt(mu / (s.a * s.a * s.a)) : 0.0;
  d.radius = s.rn;
  out.h = s.h;
  out.evec = s.evec;
  return out;
}

}  // namespace

ShapeWithVectors cartesian_to_shape_with_vectors(const Vec3& r, const Vec3& v, double mu) {
  return shape_with_vectors<false>(r, v, mu);
}

ShapeWithVectors cartesian_to_shape_with_vectors_estimate(const Vec3& r, const Vec3& v, double mu) {
  return shape_with_vectors<true>(r, v, mu);
}

OsculatingDetail cartesian_to_osculating(const Vec3& r, const Vec3& v, double mu) {
  OsculatingDetail d;
  const Shape s = shape_of(r, v, mu);
  const double rn = s.rn, hn = s.hn, e = s.e, a = s.a, i = s.i;
  const Vec3 &h = s.h, &hhat = s.hhat, &evec = s.evec;

  Vec3 node(-h.y(), h.x(), 0.0);  // z x h
  double raan = 0.0;
  if (node.norm() < 1e-14 * hn) {
    node = Vec3::UnitX();
  } else {
    node.normalize();
    raan = wrap_2pi(std::atan2(node.y(), node.x()));
  }
  const Vec3 w = hhat.cross(node);  // in-plane, 90 deg ahead of the node
  const double u = std::atan2(r.dot(w), r.dot(node));

  double f = u, argp = 0.0;
  if (e > 1e-14) {
    // f from the eccentricity vector and r, argp = u - f keeps u exact.
    const Vec3 ehat = evec / e;
    f = std::atan2(hhat.dot(ehat.cross(r)), ehat.dot(r));
    argp = u - f;
  }
  const double E = eccentric_from_true(f, e);
  const double M = E - e * std::sin(E);

  d.el = {a, e, i, raan, wrap_2pi(argp), wrap_2pi(M)};
  d.true_anomaly = wrap_2pi(f);
  d.eccentric_anomaly = wrap_2pi(E);
  d.arg_latitude = wrap_2pi(u);
  d.mean_motion = a > 0 ? std::sqrt(mu / (a * a * a)) : 0.0;
  d.radius = rn;
  return d;
}

void kepler_to_cartesian(const KeplerElements& el, double mu, Vec3& r, Vec3& v) {
  if (!(el.e >= 0.0 && el.e < 1.0) || !(el.a > 0.0)) {
    throw std::invalid_argument("kepler_to_cartesian: elliptic orbits only (a > 0, 0 <= e < 1)");
  }
  const double E = eccentric_from_mean(el.mean_anomaly, el.e);
  const double f = true_from_eccentric(E, el.e);
  const double p = el.a * (1.0 - el.e * el.e);
  const double rn = p / (1.0 + el.e * std::cos(f));
  const double u = el.argp + f;
  const double cO = std::cos(el.raan), sO = std::sin(el.raan);
  const double ci = std::cos(el.i), si = std::sin(el.i);
  const Vec3 node(cO, sO, 0.0);
  const Vec3 hhat(si * sO, -si * cO, ci);
  const Vec3 w = hhat.cross(node);
  const double cu = std::cos(u), su = std::sin(u);
  const Vec3 rhat = cu * node + su * w;
  const Vec3 that = -su * node + cu * w;
  const double sqrt_mu_p = std::sqrt(mu / p);
  r = rn * rhat;
  v = sqrt_mu_p * (el.e * std::sin(f) * rhat + (1.0 + el.e * std::cos(f)) * that);
}

}  // namespace perilune::models
