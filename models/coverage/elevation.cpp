#include "models/coverage/elevation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace perilune::models::coverage {

Eigen::Vector3d site_direction(double lon_rad, double lat_rad) {
  // The poles exactly: cos(pi/2) is 6e-17, enough to decide a satellite on the horizon (an
  // orbit in the equator seen from a pole) by rounding.
  if (std::abs(std::abs(lat_rad) - M_PI / 2) < 1e-12) return {0.0, 0.0, lat_rad > 0 ? 1.0 : -1.0};
  return {std::cos(lat_rad) * std::cos(lon_rad), std::cos(lat_rad) * std::sin(lon_rad), std::sin(lat_rad)};
}

double elevation_rad(const Eigen::Vector3d& r_km, const Eigen::Vector3d& s_hat, double radius_km, ElevationModel model) {
  double sin_el = 0.0;
  if (model == ElevationModel::kDirection) {
    sin_el = r_km.dot(s_hat) / r_km.norm();
  } else {
    const Eigen::Vector3d d = r_km - radius_km * s_hat;
    sin_el = d.dot(s_hat) / d.norm();
  }
  return std::asin(std::clamp(sin_el, -1.0, 1.0));
}

}  // namespace perilune::models::coverage
