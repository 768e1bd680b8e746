#pragma once
// Visibility of a constellation from sites on a spherical body, on sampled body-frame tracks.
//
// Input: the body-frame positions r_j(t_k) of N satellites at equal steps t_k = t0 + k dt,
// k = 0 .. n-1 (the caller phases and rotates them: a constellation on one periodic orbit is
// satellite j at state s((t + j T / N) mod T) seen in the body frame of time t). A sample is
// visible from a site when its elevation (models/coverage/elevation.hpp) exceeds the mask (by
// more than 1e-9 rad: a satellite on the horizon is not seen);
// sample k stands for [t_k, t_k + dt), so a run of m visible samples lasts m dt and a site
// seen throughout n samples is seen for n dt (one period when n dt = T).
// Per site (../shared/reference/coverage-visibility.md, section 4):
//   - max_continuous_days: the longest run of one satellite (satellite 0) visible, optionally
//     wrapping across the end of the span (periodic tracks);
//   - min_satellites = ceil(span / max_continuous) (the study's rule; 0: never visible, so no
//     number of satellites on this orbit covers the site);
//   - longest_gap_days: the longest run with no satellite visible (0: continuous coverage);
//   - min_best_elevation_deg: the minimum over time of the highest satellite's elevation.
// Accuracy: window edges to the sample step dt (located_windows() refines them by root
// finding on a continuous track, the check of that resolution).
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "models/coverage/elevation.hpp"

namespace perilune::models::coverage {

struct SampledConstellation {
  double t0_days = 0.0, dt_days = 0.0;
  std::vector<std::vector<Eigen::Vector3d>> r_km;  // [satellite][sample], body frame
  std::size_t samples() const { return r_km.empty() ? 0 : r_km.front().size(); }
  double span_days() const { return dt_days * static_cast<double>(samples()); }
};

struct VisibilityRule {
  double radius_km = 1737.4;
  ElevationModel model = ElevationModel::kDirection;
  double mask_deg = 0.0;
  bool wrap = false;  // runs may continue across the end of the span (a periodic span)
};

struct SiteVisibility {
  double max_continuous_days = 0.0;
  int min_satellites = 0;
  double longest_gap_days = 0.0;
  double min_best_elevation_deg = 0.0;
  bool continuous() const { return longest_gap_days == 0.0; }
};

// One site (lon, lat in degrees).
SiteVisibility site_visibility(const SampledConstellation& c, double lon_deg, double lat_deg, const VisibilityRule& rule);

// Elevation in degrees of every satellite at every sample: [satellite][sample].
std::vector<std::vector<double>> elevation_series_deg(const SampledConstellation& c, double lon_deg, double lat_deg,
                                                      const VisibilityRule& rule);

// A lon/lat grid of sites, row-major [lat][lon].
struct VisibilityMap {
  std::vector<double> lat_deg, lon_deg;
  std::vector<double> max_continuous_days, longest_gap_days, min_best_elevation_deg;
  std::vector<int> min_satellites;
  // cos(lat)-weighted share of the sites with continuous coverage (a cell-centred grid makes
  // it the covered share of the surface).
  double continuous_fraction = 0.0;
  // The same weighting of the sites that never see a satellite (min_satellites 0).
  double never_visible_fraction = 0.0;
};
VisibilityMap visibility_map(const SampledConstellation& c, const std::vector<double>& lat_deg,
                             const std::vector<double>& lon_deg, const VisibilityRule& rule);

// Visibility windows [start, end] (days) of a continuous track r(t) over [t0, t1]: sign
// changes of el - mask found at steps of dt, each edge located by TOMS 748 to 1e-9 day.
struct Window {
  double start_days, end_days;
};
std::vector<Window> located_windows(const std::function<Eigen::Vector3d(double t_days)>& r_km, double lon_deg,
                                    double lat_deg, const VisibilityRule& rule, double t0_days, double t1_days,
                                    double dt_days);

}  // namespace perilune::models::coverage
