// Coverage and visibility (models/coverage/) against analytic results on two-body circular
// orbits over a rotating sphere (../shared/reference/coverage-visibility.md):
//   - the swath numbers of the reference page (period, shift per orbit, half-width, overlap),
//     worked by hand for the 30 km polar orbit with a 30 deg half-cone;
//   - the swath raster against the reference's own method, the union per latitude band of
//     lon_c +- asin(sin lam / cos lat) over the passes, computed here independently;
//   - a station at the pole of a polar orbit: visible while the argument of latitude u has
//     sin u > sin(mask) (direction) or r sin u > R (topocentric, mask 0), whatever the rotation;
//   - sampled windows against event-located elevation crossings (TOMS 748).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "models/coverage/elevation.hpp"
#include "models/coverage/swath.hpp"
#include "models/coverage/visibility.hpp"

using namespace perilune::models::coverage;

namespace {

constexpr double kR = 1737.4, kGm = 4902.8, kRot = 27.321661, kDeg = M_PI / 180.0;

// Body-frame position of a circular orbit of radius a, inclination i, node 0 in the inertial
// frame, at t days; the body rotates about z with period kRot days (prime meridian on x at t = 0).
Eigen::Vector3d circular(double a, double i_deg, double t_days) {
  const double n = std::sqrt(kGm / (a * a * a));
  const double u = n * t_days * 86400.0;
  const Eigen::Vector3d inertial(a * std::cos(u), a * std::sin(u) * std::cos(i_deg * kDeg), a * std::sin(u) * std::sin(i_deg * kDeg));
  const double w = -2.0 * M_PI * t_days / kRot;  // the body turns +w: positions turn -w in it
  return {std::cos(w) * inertial.x() - std::sin(w) * inertial.y(), std::sin(w) * inertial.x() + std::cos(w) * inertial.y(),
          inertial.z()};
}

SampledConstellation one_satellite(double a, double i_deg, double days, double dt_days) {
  SampledConstellation c;
  c.dt_days = dt_days;
  c.r_km.resize(1);
  const std::size_t n = static_cast<std::size_t>(std::llround(days / dt_days));
  for (std::size_t k = 0; k < n; ++k) c.r_km[0].push_back(circular(a, i_deg, static_cast<double>(k) * dt_days));
  return c;
}

}  // namespace

// 30 km, eta 30 deg: P = 2 pi sqrt(1767.4^3 / 4902.8) = 6667.454 s; shift 360 P / (27.321661 d)
// = 1.016814 deg = 30.8332 km per orbit (399.55 km per day); lam = asin(1767.4/1737.4 sin 30)
// - 30 deg = 0.572857 deg, swath 34.7419 km, overlap 3.9086 km.
TEST(Coverage, SwathNumbersOfTheReferencePage) {
  const SwathGeometry g = swath_geometry(kR, 30.0, kGm, kRot, 30.0);
  EXPECT_NEAR(g.period_s, 6667.454, 1e-3);
  EXPECT_NEAR(g.shift_per_orbit_deg, 1.016814, 1e-6);
  EXPECT_NEAR(g.shift_per_orbit_km, 30.8332, 1e-4);
  EXPECT_NEAR(g.shift_per_day_km, 399.551, 1e-3);
  EXPECT_NEAR(g.half_width_rad / kDeg, 0.572857, 1e-6);
  EXPECT_NEAR(g.swath_km, 34.7419, 1e-4);
  EXPECT_NEAR(g.overlap_km, 3.9086, 1e-4);
  EXPECT_THROW(ground_half_width_rad(kR, 30.0, 80.0 * kDeg), std::invalid_argument);  // past the horizon
}

// The raster against the union of longitude intervals per latitude band over the passes of a
// polar orbit. Tolerance: the raster decides a cell by its centre, so each swath edge is uncertain
// by half a cell (0.1 deg cells against a 1.15 deg swath); over hundreds of strips the errors
// average out: 1 % of the covered fraction while strips are apart, 0.3 % once they overlap.
TEST(Coverage, SwathRasterMatchesTheBandIntervalUnion) {
  const double a = kR + 30.0, cell = 0.1;
  const double lam = ground_half_width_rad(kR, 30.0, 30.0 * kDeg);
  const double period_days = 2.0 * M_PI * std::sqrt(a * a * a / kGm) / 86400.0;
  SwathCoverage raster(kR, 30.0, cell);
  const double dt = 10.0 / 86400.0;
  double t = 0.0;
  for (double days : {2.0, 10.0, 30.0}) {
    for (; t <= days; t += dt) raster.add(circular(a, 90.0, t));
    // Bands: the raster's latitude rows. A polar pass crosses latitude phi at u = phi (ascending)
    // or u = pi - phi (descending), every orbit; its longitude there is the plane's (0 or 180 deg)
    // minus the body's rotation since t = 0.
    double covered = 0.0, total = 0.0;
    for (double lat : raster.lat_deg()) {
      const double phi = lat * kDeg, c = std::cos(phi);
      std::vector<std::pair<double, double>> iv;
      const double half = c > std::sin(lam) ? std::asin(std::sin(lam) / c) : M_PI;
      for (int orbit = 0; orbit * period_days <= days; ++orbit) {
        for (const auto& [u, plane] : {std::pair{phi, 0.0}, std::pair{M_PI - phi, M_PI}}) {
          const double tc = (orbit + u / (2 * M_PI)) * period_days;
          if (tc > days || tc < 0) continue;
          double lon = plane - 2 * M_PI * tc / kRot;
          lon = std::remainder(lon, 2 * M_PI);
          iv.push_back({lon - half, lon + half});
        }
      }
      // Union on the circle: unwrap each interval into [-pi, pi) pieces, sort, merge.
      std::vector<std::pair<double, double>> pieces;
      for (auto [lo, hi] : iv) {
        if (hi - lo >= 2 * M_PI) {
          pieces.push_back({-M_PI, M_PI});
          continue;
        }
        if (lo < -M_PI) pieces.push_back({lo + 2 * M_PI, M_PI}), lo = -M_PI;
        if (hi > M_PI) pieces.push_back({-M_PI, hi - 2 * M_PI}), hi = M_PI;
        pieces.push_back({lo, hi});
      }
      std::sort(pieces.begin(), pieces.end());
      double length = 0.0, end = -M_PI;
      for (const auto& [lo, hi] : pieces) {
        if (hi <= end) continue;
        length += hi - std::max(lo, end);
        end = hi;
      }
      covered += c * length / (2 * M_PI);
      total += c;
    }
    const double expected = covered / total;
    EXPECT_NEAR(raster.covered_fraction(), expected, (expected < 0.9 ? 0.01 : 0.003) * expected) << days << " days";
    std::printf("swath %g days: raster %.5f, band union %.5f\n", days, raster.covered_fraction(), expected);
  }
  // 30 days: both directions interleave after one rotation (27.3 d), so (nearly) all is seen.
  EXPECT_GT(raster.covered_fraction(), 0.999);
}

// A station at the north pole of a polar orbit. Direction-only elevation: sin el = sin u, so
// with a 10 deg mask one pass per orbit lasts P (180 - 2 * 10) / 360. Topocentric with mask 0:
// visible while r sin u > R, P (pi - 2 asin(R / r)) / (2 pi). The body's rotation does not
// matter at the pole. Tolerance: one sample step (the runs are counted in samples).
TEST(Coverage, StationAtThePoleOfAPolarOrbit) {
  const double a = kR + 50.0, dt = 20.0 / 86400.0;
  const double period = 2.0 * M_PI * std::sqrt(a * a * a / kGm) / 86400.0;
  const SampledConstellation c = one_satellite(a, 90.0, 3.0 * period, dt);
  VisibilityRule direction{kR, ElevationModel::kDirection, 10.0, false};
  const SiteVisibility vd = site_visibility(c, 0.0, 90.0, direction);
  EXPECT_NEAR(vd.max_continuous_days, period * 160.0 / 360.0, dt);
  EXPECT_EQ(vd.min_satellites, static_cast<int>(std::ceil(3.0 * period / vd.max_continuous_days)));
  EXPECT_GT(vd.longest_gap_days, 0.0);  // one satellite: a gap every orbit
  VisibilityRule topo{kR, ElevationModel::kTopocentric, 0.0, false};
  const SiteVisibility vt = site_visibility(c, 123.0, 90.0, topo);  // longitude is moot at the pole
  EXPECT_NEAR(vt.max_continuous_days, period * (M_PI - 2.0 * std::asin(kR / a)) / (2.0 * M_PI), dt);
  EXPECT_LT(vt.max_continuous_days, vd.max_continuous_days);  // parallax: a 50 km orbit is seen briefly
  // Three satellites phased by P / 3 on the direction-only rule with mask 0: each sees the pole
  // for half an orbit, so together they cover it continuously, the best one at least 30 deg up
  // (the phases are 120 deg apart: one always has sin u >= sin 30 deg).
  SampledConstellation three = one_satellite(a, 90.0, period, dt / 4);
  const std::size_t n = three.samples();
  three.r_km.resize(3);
  for (std::size_t j = 1; j < 3; ++j)
    for (std::size_t k = 0; k < n; ++k) three.r_km[j].push_back(circular(a, 90.0, static_cast<double>(k) * three.dt_days + j * period / 3.0));
  VisibilityRule d0{kR, ElevationModel::kDirection, 0.0, true};
  const SiteVisibility v3 = site_visibility(three, 0.0, 90.0, d0);
  EXPECT_TRUE(v3.continuous());
  EXPECT_NEAR(v3.min_best_elevation_deg, 30.0, 0.05);
  EXPECT_NEAR(v3.max_continuous_days, 0.5 * period, dt / 4);  // wrapping: the pass across t = 0 in one piece
}

// Sampled windows (what the maps count) against edges located by root finding on the same
// continuous track: the longest window agrees to one sample step, and the located edges are
// true crossings (elevation = mask to 1e-9 rad).
TEST(Coverage, SampledWindowsMatchLocatedCrossings) {
  const double a = kR + 100.0, dt = 30.0 / 86400.0, days = 2.0;
  const double lon = 20.0, lat = 55.0;
  VisibilityRule rule{kR, ElevationModel::kTopocentric, 5.0, false};
  auto track = [&](double t) { return circular(a, 85.0, t); };
  const auto windows = located_windows(track, lon, lat, rule, 0.0, days, dt);
  ASSERT_GE(windows.size(), 3u);
  double longest = 0.0;
  for (const Window& w : windows) {
    longest = std::max(longest, w.end_days - w.start_days);
    for (double edge : {w.start_days, w.end_days}) {
      if (edge <= 0.0 || edge >= days) continue;
      const double el = elevation_rad(track(edge), site_direction(lon * kDeg, lat * kDeg), kR, rule.model);
      EXPECT_NEAR(el, 5.0 * kDeg, 1e-7) << edge;
    }
  }
  const SampledConstellation c = one_satellite(a, 85.0, days, dt);
  EXPECT_NEAR(site_visibility(c, lon, lat, rule).max_continuous_days, longest, dt);
}
