#include "models/coverage/elevation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace perilune::models::coverage {

Eigen::Vector3d site_direction(double lon_rad, double lat_rad) {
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
