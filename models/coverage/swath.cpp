#include "models/coverage/swath.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace perilune::models::coverage {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

double ground_half_width_rad(double radius_km, double altitude_km, double half_cone_rad) {
  const double x = (radius_km + altitude_km) / radius_km * std::sin(half_cone_rad);
  if (x > 1.0)
    throw std::invalid_argument("coverage: a " + std::to_string(half_cone_rad / kDeg) + " deg half-cone at " +
                                std::to_string(altitude_km) + " km sees past the horizon");
  return std::asin(x) - half_cone_rad;
}

SwathGeometry swath_geometry(double radius_km, double altitude_km, double gm_km3s2, double rotation_period_days,
                             double half_cone_deg) {
  SwathGeometry g;
  const double a = radius_km + altitude_km;
  g.period_s = 2.0 * M_PI * std::sqrt(a * a * a / gm_km3s2);
  g.shift_per_orbit_deg = 360.0 * g.period_s / (rotation_period_days * 86400.0);
  g.shift_per_orbit_km = g.shift_per_orbit_deg * M_PI * radius_km / 180.0;
  g.shift_per_day_km = g.shift_per_orbit_km * 86400.0 / g.period_s;
  g.half_width_rad = ground_half_width_rad(radius_km, altitude_km, half_cone_deg * kDeg);
  g.swath_km = 2.0 * g.half_width_rad * radius_km;
  g.overlap_km = g.swath_km - g.shift_per_orbit_km;
  return g;
}

SwathCoverage::SwathCoverage(double radius_km, double half_cone_deg, double cell_deg)
    : radius_km_(radius_km), half_cone_rad_(half_cone_deg * kDeg), cell_rad_(cell_deg * kDeg) {
  if (!(cell_deg > 0 && cell_deg <= 10)) throw std::invalid_argument("coverage: swath cell must be in (0, 10] deg");
  const int nlat = static_cast<int>(std::lround(180.0 / cell_deg)), nlon = static_cast<int>(std::lround(360.0 / cell_deg));
  for (int i = 0; i < nlat; ++i) lat_.push_back(-90.0 + (i + 0.5) * 180.0 / nlat);
  for (int j = 0; j < nlon; ++j) lon_.push_back(-180.0 + (j + 0.5) * 360.0 / nlon);
  covered_.assign(lat_.size() * lon_.size(), 0);
  for (double lat : lat_) weight_.push_back(std::cos(lat * kDeg));
  for (double w : weight_) total_weight_ += w * static_cast<double>(lon_.size());
}

void SwathCoverage::add(const Eigen::Vector3d& r_km) {
  const double lam = ground_half_width_rad(radius_km_, r_km.norm() - radius_km_, half_cone_rad_);
  const Eigen::Vector3d u = r_km.normalized();
  cover_arc(have_previous_ ? previous_ : u, u, have_previous_ ? 0.5 * (lam + previous_lam_) : lam);
  previous_ = u;
  previous_lam_ = lam;
  have_previous_ = true;
}

void SwathCoverage::cover_arc(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double lam) {
  const std::size_t nlat = lat_.size(), nlon = lon_.size();
  const double lat_a = std::asin(std::clamp(a.z(), -1.0, 1.0)), lat_b = std::asin(std::clamp(b.z(), -1.0, 1.0));
  const double lon_a = std::atan2(a.y(), a.x()), lon_b = std::atan2(b.y(), b.x());
  const double lo = std::min(lat_a, lat_b) - lam - cell_rad_, hi = std::max(lat_a, lat_b) + lam + cell_rad_;
  const Eigen::Vector3d n = a.cross(b);
  const double n_norm = n.norm();
  const double arc = std::atan2(n_norm, a.dot(b));
  const double cos_lam = std::cos(lam);
  const double dlat = M_PI / static_cast<double>(nlat), dlon = 2.0 * M_PI / static_cast<double>(nlon);
  const int i0 = std::max(0, static_cast<int>(std::floor((lo + M_PI / 2) / dlat)));
  const int i1 = std::min(static_cast<int>(nlat) - 1, static_cast<int>(std::floor((hi + M_PI / 2) / dlat)));
  // Longitude half-span of the arc's neighbourhood: the arc's own span plus lam / cos(lat).
  double mid = lon_a, half_span = 0.0;
  {
    double d = lon_b - lon_a;
    while (d > M_PI) d -= 2 * M_PI;
    while (d < -M_PI) d += 2 * M_PI;
    mid = lon_a + 0.5 * d;
    half_span = 0.5 * std::abs(d);
  }
  for (int i = i0; i <= i1; ++i) {
    const double lat = lat_[static_cast<std::size_t>(i)] * kDeg;
    const double c = std::cos(lat);
    const double extra = c > std::sin(lam + cell_rad_) ? std::asin(std::min(1.0, std::sin(lam + cell_rad_) / c)) : M_PI;
    const double span = half_span + extra;
    int j0 = 0, j1 = static_cast<int>(nlon) - 1;
    const bool all = span >= M_PI;
    if (!all) {
      j0 = static_cast<int>(std::floor((mid - span + M_PI) / dlon));
      j1 = static_cast<int>(std::floor((mid + span + M_PI) / dlon));
    }
    for (int jj = j0; jj <= j1; ++jj) {
      const std::size_t j = static_cast<std::size_t>(((jj % static_cast<int>(nlon)) + static_cast<int>(nlon)) % static_cast<int>(nlon));
      char& cell = covered_[static_cast<std::size_t>(i) * nlon + j];
      if (cell) continue;
      const double lon = lon_[j] * kDeg;
      const Eigen::Vector3d p(c * std::cos(lon), c * std::sin(lon), std::sin(lat));
      bool seen = p.dot(a) >= cos_lam || p.dot(b) >= cos_lam;
      if (!seen && n_norm > 1e-15) {
        // Distance to the great circle through a and b, if the foot point lies on the arc.
        const Eigen::Vector3d nh = n / n_norm;
        const double off = std::asin(std::clamp(p.dot(nh), -1.0, 1.0));
        if (std::abs(off) <= lam) {
          const Eigen::Vector3d foot = (p - p.dot(nh) * nh).normalized();
          const double along = std::atan2(a.cross(foot).dot(nh), a.dot(foot));
          seen = along >= 0.0 && along <= arc;
        }
      }
      if (seen) {
        cell = 1;
        covered_weight_ += weight_[static_cast<std::size_t>(i)];
      }
    }
  }
}

double SwathCoverage::covered_fraction() const { return total_weight_ > 0 ? covered_weight_ / total_weight_ : 0.0; }

}  // namespace perilune::models::coverage
