// Time scales, lunar frames and ephemerides against published values and each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/time_scales.hpp"
#include "io/chebyshev_file.hpp"
#include "models/constants.hpp"
#include "models/environment_interpolant.hpp"
#include "models/ephemeris.hpp"
#include "models/lunar_environment.hpp"
#include "models/lunar_orientation.hpp"

using namespace perilune;
using models::Vec3;

namespace {

const std::shared_ptr<const models::De405Data>& de405() {
  static const auto d = io::load_de405(io::DataPath());
  return d;
}

// Seconds since J2000 of 2025-01-01 + k months (30.4375 d).
double month(int k) { return (9131.5 + 30.4375 * k) * 86400.0; }

}  // namespace

// IERS Bulletin C: TAI-UTC = 37 s since 2017-01-01, 34 s in 2010; TT = TAI + 32.184 s.
TEST(TimeScales, TaiMinusUtcAndTtMinusTaiArePublishedValues) {
  EXPECT_DOUBLE_EQ(std::round(engine::scale_offsets_at_utc("2020-06-01T00:00:00").tai_minus_utc_s * 1e6) / 1e6, 37.0);
  EXPECT_DOUBLE_EQ(std::round(engine::scale_offsets_at_utc("2010-06-01T00:00:00").tai_minus_utc_s * 1e6) / 1e6, 34.0);
  EXPECT_NEAR(engine::scale_offsets_at_utc("2020-06-01T00:00:00").tt_minus_tai_s, 32.184, 1e-6);
}

// TDB-TT against the two-term series of USNO Circular 179 (eq. 2.6, ~30 us accuracy):
// 0.001657 sin g + 0.000014 sin 2g, g = 357.53 + 0.98560028 (JD - 2451545) deg.
TEST(TimeScales, TdbMinusTtMatchesUsnoCircular179) {
  for (const char* utc : {"2000-01-01T12:00:00", "2025-03-20T00:00:00", "2030-07-04T06:00:00", "2033-11-11T18:30:00"}) {
    const auto o = engine::scale_offsets_at_utc(utc);
    const engine::Epoch e = engine::epoch_from_utc_iso(utc);
    const double jd = e.jd1 + e.jd2;
    const double g = (357.53 + 0.98560028 * (jd - 2451545.0)) * models::constants::kDeg;
    EXPECT_NEAR(o.tdb_minus_tt_s, 0.001657 * std::sin(g) + 0.000014 * std::sin(2 * g), 3e-5) << utc;
  }
}

TEST(TimeScales, EpochChainAndDubiousYearWarning) {
  const engine::Epoch e = engine::epoch_from_utc_iso("2030-01-01T00:00:00");
  // 2030-01-01 00:00 UTC = JD 2462502.5 UTC; TDB = UTC + 69.184 s + ~1.6 ms.
  EXPECT_NEAR((e.jd1 - 2462502.5 + e.jd2) * 86400.0, 69.184, 2e-3);
  EXPECT_FALSE(e.warning.empty());
  EXPECT_TRUE(engine::epoch_from_utc_iso("2020-01-01T00:00:00Z").warning.empty());
  EXPECT_THROW(engine::epoch_from_utc_iso("2030-13-01T00:00:00"), std::invalid_argument);
  EXPECT_THROW(engine::epoch_from_utc_iso("yesterday"), std::invalid_argument);
}

// The IAU 2009 frame approximates the mean-Earth frame; DE405's librations give the
// principal-axis frame. They differ by ~100 arcsec (the ME/PA offset plus series error).
TEST(Frames, Iau2009AndDe405BodyFramesDifferBy60To150Arcsec) {
  models::De405Ephemeris eph(de405());
  double lo = 1e9, hi = 0;
  for (int k = 0; k <= 132; ++k) {
    const double t = month(k);
    const double ang = models::rotation_angle_between(models::icrf_to_body_iau2009(t),
                                                      models::icrf_to_body_from_librations(eph.librations(t))) /
                       models::constants::kArcsec;
    lo = std::min(lo, ang);
    hi = std::max(hi, ang);
  }
  RecordProperty("min_arcsec", std::to_string(lo));
  RecordProperty("max_arcsec", std::to_string(hi));
  EXPECT_GT(lo, 60.0);
  EXPECT_LT(hi, 150.0);
}

TEST(Frames, EquatorOfEpochHasPoleAlongZAndNodeOnIcrfEquator) {
  const models::Mat3 R = models::icrf_to_body_iau2009(month(60));
  const models::Mat3 E = models::equator_of_epoch_to_icrf(R);
  EXPECT_LT((E.transpose() * E - models::Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(E.determinant(), 1.0, 1e-14);
  EXPECT_LT((E.col(2) - R.row(2).transpose()).norm(), 1e-14);  // z = lunar pole
  EXPECT_NEAR(E.col(0).z(), 0.0, 1e-15);                         // node on the ICRF equator
  // The pole's declination is 66.54 deg +- 1.54 deg (the 18.6-year E1 term of IAU 2009).
  EXPECT_NEAR(std::asin(E.col(2).z()) / models::constants::kDeg, 66.54, 1.6);
}

// eraMoon98 is a truncated ELP-2000/82B (Meeus), documented at ~10 arcsec: measured here
// RMS ~5 km and worst 22 km against DE405 over 2025-2035 (weekly samples). Bounds: RMS < 8 km,
// worst < 30 km. The Sun's direction agrees to 1e-5 rad.
TEST(Ephemerides, ErfaAndDe405AgreeOnMoonAndSunDirection2025To2035) {
  models::ErfaEphemeris erfa;
  models::De405Ephemeris de(de405());
  double worst_km = 0, worst_sun = 0, sum2 = 0;
  int count = 0;
  for (int k = 0; k <= 132 * 4; ++k) {
    const double t = month(0) + k * 7.6 * 86400.0;
    const double d = (erfa.earth_from_moon_km(t) - de.earth_from_moon_km(t)).norm();
    sum2 += d * d;
    ++count;
    worst_km = std::max(worst_km, d);
    worst_sun = std::max(worst_sun, std::acos(std::min(1.0, erfa.sun_from_moon_km(t).normalized().dot(de.sun_from_moon_km(t).normalized()))));
  }
  const double rms = std::sqrt(sum2 / count);
  RecordProperty("moon_worst_km", std::to_string(worst_km));
  RecordProperty("moon_rms_km", std::to_string(rms));
  RecordProperty("sun_rad", std::to_string(worst_sun));
  EXPECT_LT(rms, 8.0);
  EXPECT_LT(worst_km, 30.0);
  EXPECT_LT(worst_sun, 1e-5);
}

// The tabulated environment reproduces its sources (Chebyshev fit error).
TEST(Ephemerides, TabulatedEnvironmentMatchesSources) {
  models::ErfaEphemeris erfa;
  const double t0 = month(60);
  models::LunarEnvironment env(erfa, models::OrientationModel::kIau2009, nullptr, t0, t0 + 20 * 86400.0);
  for (int k = 0; k < 200; ++k) {
    const double t = t0 + k * 0.0997 * 86400.0;
    const auto s = env.at(t);
    EXPECT_LT((s.earth_km - erfa.earth_from_moon_km(t)).norm(), 1e-3);
    EXPECT_LT((s.sun_km - erfa.sun_from_moon_km(t)).norm(), 1e-3);
    EXPECT_LT((s.earth_pole - models::earth_pole_of_date(t)).norm(), 1e-10);
    EXPECT_LT(models::rotation_angle_between(s.icrf_to_body, models::icrf_to_body_iau2009(t)), 1e-10);
  }
}

// The maintained fixed-step method's environment between exact lookups 300 s apart
// (models/environment_interpolant.hpp) against the lookup itself at times off the grid.
// Measured: 3.3e-6 km (the Sun; the Earth 7e-8 km) and 7.8e-12 rad, set by the Chebyshev
// table's own high-order terms, not by the motions (those give 4e-9 km, 1e-14 rad). Bounds:
// 1e-5 km and 1e-10 rad, a hundredth of and equal to the table's fit to its sources (1e-3 km,
// 1e-10 rad, TabulatedEnvironmentMatchesSources); a linear interpolation (3e-2 km, 8e-8 rad)
// or a node one interval off fails them. At a node the lookup's own bits.
TEST(Ephemerides, EnvironmentInterpolantMatchesLookup) {
  models::ErfaEphemeris erfa;
  const double t0 = month(60);
  const models::LunarEnvironment env(erfa, models::OrientationModel::kIau2009, nullptr, t0, t0 + 5 * 86400.0);
  models::EnvironmentInterpolant interp(env);
  double worst_km = 0.0, worst_rad = 0.0, worst_pole = 0.0;
  // Forward in 17 s steps (the usual path: one node a new interval), then jumps back and far.
  std::vector<double> times;
  for (double t = t0 + 3600.0; t < t0 + 2 * 86400.0; t += 17.0) times.push_back(t);
  for (int k = 0; k < 200; ++k) times.push_back(t0 + 86400.0 * (0.5 + 0.0173 * ((k * 37) % 200)));
  for (const double t : times) {
    const models::EnvironmentState a = interp.at(t), b = env.at(t);
    worst_km = std::max({worst_km, (a.earth_km - b.earth_km).norm(), (a.sun_km - b.sun_km).norm()});
    worst_rad = std::max(worst_rad, (a.icrf_to_body - b.icrf_to_body).cwiseAbs().maxCoeff());
    worst_pole = std::max(worst_pole, (a.earth_pole - b.earth_pole).norm());
  }
  RecordProperty("worst_km", std::to_string(worst_km));
  RecordProperty("worst_rad", std::to_string(worst_rad));
  EXPECT_LT(worst_km, 1e-5);
  EXPECT_LT(worst_rad, 1e-10);
  EXPECT_LT(worst_pole, 1e-10);
  const double node = std::ceil(t0 / models::EnvironmentInterpolant::kSpacing + 10.0) * models::EnvironmentInterpolant::kSpacing;
  const models::EnvironmentState a = interp.at(node), b = env.at(node);
  EXPECT_EQ(a.earth_km, b.earth_km);
  EXPECT_EQ(a.icrf_to_body, b.icrf_to_body);
}
