#include "models/coverage/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/tools/roots.hpp>

namespace perilune::models::coverage {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kHorizonTolerance = 1e-9;  // rad

// Longest run of true in `flags` (wrapping across the end when asked), in samples.
std::size_t longest_run(const std::vector<char>& flags, bool wrap) {
  const std::size_t n = flags.size();
  std::size_t best = 0, run = 0;
  for (std::size_t k = 0; k < n; ++k) {
    run = flags[k] ? run + 1 : 0;
    best = std::max(best, run);
  }
  if (wrap && n > 0 && best < n) {  // the run ending at n - 1 continues at 0
    std::size_t head = 0, tail = 0;
    while (head < n && flags[head]) ++head;
    while (tail < n && flags[n - 1 - tail]) ++tail;
    best = std::max(best, head + tail);
  }
  return best;
}

}  // namespace

std::vector<std::vector<double>> elevation_series_deg(const SampledConstellation& c, double lon_deg, double lat_deg,
                                                      const VisibilityRule& rule) {
  const Eigen::Vector3d s = site_direction(lon_deg * kDeg, lat_deg * kDeg);
  std::vector<std::vector<double>> out(c.r_km.size());
  for (std::size_t j = 0; j < c.r_km.size(); ++j) {
    out[j].reserve(c.samples());
    for (const Eigen::Vector3d& r : c.r_km[j]) out[j].push_back(elevation_rad(r, s, rule.radius_km, rule.model) / kDeg);
  }
  return out;
}

SiteVisibility site_visibility(const SampledConstellation& c, double lon_deg, double lat_deg, const VisibilityRule& rule) {
  if (c.r_km.empty() || c.samples() == 0) throw std::invalid_argument("coverage: a constellation with no samples");
  const std::size_t n = c.samples();
  const Eigen::Vector3d s = site_direction(lon_deg * kDeg, lat_deg * kDeg);
  // Visible strictly above the mask, by more than rounding: a satellite on the horizon (an orbit
  // in the equator seen from a pole) is not seen, not seen at random.
  const double mask = rule.mask_deg * kDeg + kHorizonTolerance;
  std::vector<char> first(n), none(n);
  double min_best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    double best = -M_PI;
    for (std::size_t j = 0; j < c.r_km.size(); ++j) {
      const double el = elevation_rad(c.r_km[j][k], s, rule.radius_km, rule.model);
      if (j == 0) first[k] = el > mask;
      best = std::max(best, el);
    }
    none[k] = !(best > mask);
    min_best = std::min(min_best, best);
  }
  SiteVisibility v;
  v.max_continuous_days = static_cast<double>(longest_run(first, rule.wrap)) * c.dt_days;
  v.longest_gap_days = static_cast<double>(longest_run(none, rule.wrap)) * c.dt_days;
  v.min_best_elevation_deg = min_best / kDeg;
  v.min_satellites = v.max_continuous_days > 0 ? static_cast<int>(std::ceil(c.span_days() / v.max_continuous_days - 1e-12)) : 0;
  return v;
}

VisibilityMap visibility_map(const SampledConstellation& c, const std::vector<double>& lat_deg,
                             const std::vector<double>& lon_deg, const VisibilityRule& rule) {
  VisibilityMap m;
  m.lat_deg = lat_deg;
  m.lon_deg = lon_deg;
  const std::size_t cells = lat_deg.size() * lon_deg.size();
  m.max_continuous_days.reserve(cells);
  double weight = 0.0, covered = 0.0, never = 0.0;
  for (double lat : lat_deg) {
    for (double lon : lon_deg) {
      const SiteVisibility v = site_visibility(c, lon, lat, rule);
      m.max_continuous_days.push_back(v.max_continuous_days);
      m.longest_gap_days.push_back(v.longest_gap_days);
      m.min_best_elevation_deg.push_back(v.min_best_elevation_deg);
      m.min_satellites.push_back(v.min_satellites);
      const double w = std::cos(lat * kDeg);
      weight += w;
      if (v.continuous()) covered += w;
      if (v.min_satellites == 0) never += w;
    }
  }
  m.continuous_fraction = weight > 0 ? covered / weight : 0.0;
  m.never_visible_fraction = weight > 0 ? never / weight : 0.0;
  return m;
}

std::vector<Window> located_windows(const std::function<Eigen::Vector3d(double t_days)>& r_km, double lon_deg,
                                    double lat_deg, const VisibilityRule& rule, double t0_days, double t1_days,
                                    double dt_days) {
  const Eigen::Vector3d s = site_direction(lon_deg * kDeg, lat_deg * kDeg);
  const double mask = rule.mask_deg * kDeg;
  auto f = [&](double t) { return elevation_rad(r_km(t), s, rule.radius_km, rule.model) - mask; };
  auto locate = [&](double a, double b, double fa, double fb) {
    boost::uintmax_t iterations = 100;
    const auto r = boost::math::tools::toms748_solve(
        f, a, b, fa, fb, [](double x, double y) { return std::abs(x - y) < 1e-9; }, iterations);
    return 0.5 * (r.first + r.second);
  };
  std::vector<Window> out;
  double a = t0_days, fa = f(a);
  double open = fa > 0 ? t0_days : std::nan("");
  while (a < t1_days) {
    const double b = std::min(t1_days, a + dt_days), fb = f(b);
    if ((fa > 0) != (fb > 0)) {
      const double edge = (fa == 0.0 || fb == 0.0) ? (fa == 0.0 ? a : b) : locate(a, b, fa, fb);
      if (fb > 0) {
        open = edge;
      } else {
        out.push_back({open, edge});
        open = std::nan("");
      }
    }
    a = b;
    fa = fb;
  }
  if (!std::isnan(open)) out.push_back({open, t1_days});
  return out;
}

}  // namespace perilune::models::coverage
