#pragma once
// Ground-track swath coverage of a nadir sensor (../shared/reference/coverage-visibility.md,
// section 5; Song et al. 2019, section 4.3).
//
// Analytic numbers of a circular orbit of altitude h over a sphere of radius R rotating with
// period T_rot (the plane fixed in inertial space):
//   period            P = 2 pi sqrt((R + h)^3 / GM)
//   shift per orbit   360 deg P / T_rot at the equator, times pi R / 180 in km
//   half-width        lam = asin((R + h) / R sin eta) - eta (central angle; eta the half-cone)
//   swath             2 lam R;  overlap of adjacent swaths at the equator = swath - shift.
// SwathCoverage accumulates what a sensor saw along any sampled track: a cell of a cell-centred
// lat/lon grid is covered once its centre lies within the ground half-width lam(t) (from the
// altitude at that time) of the great-circle arc between two consecutive sub-satellite points.
// The covered fraction is the cos(lat)-weighted share of covered cells: the covered share of the
// surface to the grid's resolution (half a cell at each swath edge; tests compare it with the
// latitude-band interval union of the reference page).
#include <vector>

#include <Eigen/Core>

namespace perilune::models::coverage {

struct SwathGeometry {
  double period_s = 0, shift_per_orbit_deg = 0, shift_per_orbit_km = 0, shift_per_day_km = 0;
  double half_width_rad = 0, swath_km = 0, overlap_km = 0;
};

// Ground half-width (central angle, radians) of a nadir cone of half-angle eta from altitude h;
// the cone sees past the horizon (no intersection) when (R + h) / R sin eta > 1: throws.
double ground_half_width_rad(double radius_km, double altitude_km, double half_cone_rad);

SwathGeometry swath_geometry(double radius_km, double altitude_km, double gm_km3s2, double rotation_period_days,
                             double half_cone_deg);

class SwathCoverage {
 public:
  // Cell-centred grid of `cell_deg` (lat from -90 + cell/2, lon from -180 + cell/2).
  SwathCoverage(double radius_km, double half_cone_deg, double cell_deg);
  // The arc from the previous body-frame position (if any) to r_km is seen.
  void add(const Eigen::Vector3d& r_km);
  // Starts a new arc (after a gap in the track, e.g. an excluded pass).
  void break_track() { have_previous_ = false; }
  double covered_fraction() const;
  const std::vector<double>& lat_deg() const { return lat_; }
  const std::vector<double>& lon_deg() const { return lon_; }
  const std::vector<char>& covered() const { return covered_; }  // [lat][lon]

 private:
  void cover_arc(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double lam);
  double radius_km_, half_cone_rad_, cell_rad_;
  std::vector<double> lat_, lon_, weight_;
  std::vector<char> covered_;
  double covered_weight_ = 0.0, total_weight_ = 0.0;
  bool have_previous_ = false;
  Eigen::Vector3d previous_;
  double previous_lam_ = 0.0;
};

}  // namespace perilune::models::coverage
