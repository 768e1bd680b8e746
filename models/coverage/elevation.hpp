#pragma once
// Elevation of a satellite seen from a site on a spherical body, in the body-fixed frame.
//
// A site at longitude lon and latitude lat on the sphere of radius R is at
//   s = R (cos lat cos lon, cos lat sin lon, sin lat).
// Topocentric elevation (the engineering one, with parallax):
//   sin el = (r - s) . s_hat / |r - s|.
// Direction-only elevation (the satellite's direction from the body's centre, no parallax):
//   sin el = r_hat . s_hat,
// so a satellite is "visible" above mask m when its sub-satellite point lies within 90 deg - m
// of the site. De Leo & Pontani (2022, section 4.4) do not say which they used; their figures
// fit direction-only (../shared/reference/coverage-visibility.md, section 3).
// Both are exact formulas: the accuracy is that of the positions fed in.
#include <Eigen/Core>

namespace perilune::models::coverage {

enum class ElevationModel { kTopocentric, kDirection };

// Unit vector of the site (lon, lat in radians) in the body frame.
Eigen::Vector3d site_direction(double lon_rad, double lat_rad);

// Elevation in radians of the body-frame position r (km) from the site of unit vector s_hat
// on the sphere of radius radius_km.
double elevation_rad(const Eigen::Vector3d& r_km, const Eigen::Vector3d& s_hat, double radius_km, ElevationModel model);

}  // namespace perilune::models::coverage
