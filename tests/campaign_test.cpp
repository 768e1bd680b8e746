// Campaign files: presets parse; bad input gets one error naming file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/progress.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "models/lunar_orientation.hpp"
#include "test_support.hpp"

using namespace perilune::campaigns;
using perilune::kinds::load_campaign;
using perilune::kinds::parse_campaign;

namespace {

std::string error_of(const std::string& text) { return perilune::testing::campaign_error_of(text); }

}  // namespace

TEST(Campaign, PresetsParse) {
  for (const char* p : {"quickstart.toml", "liu2022-uncontrolled-i3.toml", "liu2022-maintained-20mN-i3.toml",
                        "liu2022-maintained-quick.toml"}) {
    const Campaign c = load_campaign(perilune::testing::source_root() / "campaigns/presets" / p);
    EXPECT_EQ(c.sample_count(), 1u) << p;
  }
}

TEST(Campaign, UnknownKeysAndImpossibleValuesNameFileLineKey) {
  const std::string e1 = error_of("[orbit]\na_km = 1788.0\nfrobnicate = 3\n");
  EXPECT_NE(e1.find("bad.toml:3"), std::string::npos) << e1;
  EXPECT_NE(e1.find("orbit.frobnicate"), std::string::npos) << e1;
  EXPECT_NE(e1.find("a_km"), std::string::npos) << e1;  // lists the valid keys

  const std::string e2 = error_of("[orbit]\na_km = 1700.0\n");
  EXPECT_NE(e2.find("bad.toml:2"), std::string::npos) << e2;
  EXPECT_NE(e2.find("orbit.a_km"), std::string::npos) << e2;

  EXPECT_NE(error_of("[orbit]\ne = 1.0\n").find("orbit.e"), std::string::npos);
  EXPECT_NE(error_of("[spacecraft]\nmass_kg = -5.0\n").find("spacecraft.mass_kg"), std::string::npos);
  EXPECT_NE(error_of("[spacecraft]\nfuel_kg = -1.0\n").find("spacecraft.fuel_kg"), std::string::npos);
  EXPECT_NE(error_of("[control]\nlaw = \"magic\"\n").find("liu2022"), std::string::npos);
  EXPECT_NE(error_of("[nonsense]\n").find("unknown section"), std::string::npos);
  EXPECT_NE(error_of("[orbit\n").find("bad.toml:1"), std::string::npos);
  EXPECT_NE(error_of("[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 200.0, step = 10.0 }\n").find("grid.orbit.i_deg"),
            std::string::npos);
}

// NaN and infinities (TOML's nan, inf) and absurd sizes are refused before any work, naming
// the file, line and key: a value, a horizon of 1e300 days, a grid of 10^12 points (refused as
// its second axis is laid out, before any value is checked), a dispersion sigma.
TEST(Campaign, NonFiniteAndAbsurdValuesAreRefusedWithTheirKey) {
  for (const char* text : {"[orbit]\na_km = nan\n", "[orbit]\ni_deg = inf\n", "[orbit]\nraan_deg = -inf\n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
    EXPECT_NE(e.find("orbit."), std::string::npos) << e;
  }
  const std::string horizon = error_of("[campaign]\nmax_days = 1e300\n");
  EXPECT_NE(horizon.find("campaign.max_days"), std::string::npos) << horizon;
  const std::string grid = error_of("[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 90.0, step = 0.0001 }\n"
                                    "\"orbit.raan_deg\" = { start = 0.0, stop = 360.0, step = 0.0001 }\n");
  EXPECT_NE(grid.find("bad.toml:3"), std::string::npos) << grid;
  EXPECT_NE(grid.find("grid.orbit.raan_deg"), std::string::npos) << grid;
  EXPECT_NE(grid.find("more than 1e8"), std::string::npos) << grid;
  EXPECT_NE(error_of("[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 1e12, step = 1.0 }\n").find("more than 1e7"), std::string::npos);
  EXPECT_NE(error_of("[grid]\n\"orbit.i_deg\" = [0.0, nan]\n").find("grid.orbit.i_deg"), std::string::npos);
  const std::string sigma = error_of("[dispersion]\n\"orbit.i_deg\" = { normal = nan }\n");
  EXPECT_NE(sigma.find("bad.toml:2"), std::string::npos) << sigma;
  EXPECT_NE(sigma.find("finite"), std::string::npos) << sigma;
}

// [integrator] order: the orders stormer_thrust is built for, named in the error; recorded as
// the file attribute integrator_order (the default 6 included).
TEST(Campaign, StormerThrustOrderIsOneOfTheBuiltOnes) {
  const std::string e = error_of("[integrator]\nmethod = \"stormer_thrust\"\norder = 7\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("integrator.order"), std::string::npos) << e;
  EXPECT_NE(e.find("6, 8 or 10"), std::string::npos) << e;
  EXPECT_NE(error_of("[integrator]\norder = 6.5\n").find("integrator.order"), std::string::npos);
  const auto c8 = perilune::lunar::parse_lunar_campaign("[integrator]\nmethod = \"stormer_thrust\"\norder = 8\n", "o8.toml");
  EXPECT_EQ(c8.settings().stormer_order, 8);
  EXPECT_EQ(perilune::lunar::parse_lunar_campaign("[integrator]\nmethod = \"stormer_thrust\"\n", "o.toml").settings().stormer_order, 6);
}

TEST(Campaign, DegreeAboveTheModelIsRejectedWithKey) {
  const auto c = perilune::lunar::parse_lunar_campaign("[gravity]\nmodel = \"LP165P\"\ndegree = 200\n", "deg.toml");
  try {
    perilune::lunar::LunarModels m(c, perilune::io::DataPath());
    FAIL();
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity.degree"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("165"), std::string::npos) << e.what();
  }
}

TEST(Campaign, GridIsFullFactorialLastAxisFastest) {
  const Campaign c = parse_campaign(
      "[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 90.0, step = 30.0 }\n\"orbit.raan_deg\" = [0.0, 120.0]\n",
      "grid.toml");
  ASSERT_EQ(c.sample_count(), 8u);
  EXPECT_DOUBLE_EQ(c.value(c.sample(0), "orbit.i_deg"), 0.0);
  EXPECT_DOUBLE_EQ(c.value(c.sample(1), "orbit.raan_deg"), 120.0);
  EXPECT_DOUBLE_EQ(c.value(c.sample(2), "orbit.i_deg"), 30.0);
  EXPECT_DOUBLE_EQ(c.value(c.sample(7), "orbit.i_deg"), 90.0);
  EXPECT_EQ(c.grid_index(7), (std::vector<int>{3, 1}));
}

// Progress lines: the samples' style for set-up steps; log mode writes the final line with the
// last update's extra, mode none writes nothing.
TEST(Progress, LogLinesAndSilence) {
  std::ostringstream log;
  {
    ProgressLine line(log, ProgressMode::kLog, "weight tuning", 60, "evaluations");
    line.update(12, "best objective 0.5");
  }
  EXPECT_NE(log.str().find("weight tuning: 12/60 evaluations"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("best objective 0.5"), std::string::npos) << log.str();
  std::ostringstream quiet;
  {
    ProgressLine line(quiet, ProgressMode::kNone, "merge: writing", 10, "rows");
    line.update(5);
  }
  EXPECT_TRUE(quiet.str().empty());
  EXPECT_EQ(format_duration(42), "42s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(4020), "1h07m");
}

// [epoch] leap_seconds: an epoch beyond ERFA's leap-second table warns once ("warn", the
// default), is silent when the campaign states the assumption ("hold"), is refused with the
// key named ("error"); the choice and the held offset are file attributes either way. An epoch
// inside the table never warns.
TEST(Campaign, LeapSecondAssumptionIsStatedRecordedOrRefused) {
  const std::string grav = "[gravity]\nmodel = \"LP165P\"\ndegree = 4\norder = 4\n";
  auto models_of = [&](const std::string& epoch) {
    return perilune::lunar::LunarModels(perilune::lunar::parse_lunar_campaign(epoch + grav, "leap.toml"), perilune::io::DataPath());
  };
  const auto warned = models_of("[epoch]\nutc = \"2030-01-01T00:00:00\"\n");
  ASSERT_EQ(warned.warnings.size(), 1u);
  EXPECT_NE(warned.warnings[0].find("leap_seconds = \"hold\""), std::string::npos) << warned.warnings[0];
  EXPECT_EQ(warned.string_attrs.at("epoch_leap_seconds"), "warn");

  const auto held = models_of("[epoch]\nutc = \"2030-01-01T00:00:00\"\nleap_seconds = \"hold\"\n");
  EXPECT_TRUE(held.warnings.empty());
  EXPECT_EQ(held.string_attrs.at("epoch_leap_seconds"), "hold");
  EXPECT_NE(held.string_attrs.at("epoch_leap_second_table").find("beyond"), std::string::npos);
  EXPECT_DOUBLE_EQ(held.number_attrs.at("epoch_tai_minus_utc_s"), 37.0);

  const auto inside = models_of("[epoch]\nutc = \"2010-01-01T00:00:00\"\nleap_seconds = \"error\"\n");
  EXPECT_TRUE(inside.warnings.empty());
  EXPECT_DOUBLE_EQ(inside.number_attrs.at("epoch_tai_minus_utc_s"), 34.0);  // 2009-2012: TAI-UTC = 34 s
  EXPECT_EQ(inside.string_attrs.at("epoch_leap_second_table"), "within ERFA's table");

  try {
    models_of("[epoch]\nutc = \"2030-01-01T00:00:00\"\nleap_seconds = \"error\"\n");
    FAIL();
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("epoch.leap_seconds"), std::string::npos) << e.what();
  }
  EXPECT_NE(error_of("[epoch]\nleap_seconds = \"ignore\"\n").find("hold"), std::string::npos);
}

// [orbit] frame: the axes the elements are given in. "moon_fixed_epoch" shares the epoch's pole
// with "moon_equator_epoch" (only x differs: the prime meridian instead of the ICRF node);
// "moon_equator_j2000" has the IAU 2009 pole of J2000.0, whose direction is computed here from
// the IAU angles alpha0, delta0 independently of the frame code; "icrf" is the identity.
TEST(Campaign, OrbitFramesAreTheAxesTheElementsAreGivenIn) {
  using perilune::models::Vec3;
  auto models_of = [](const std::string& frame) {
    return perilune::lunar::LunarModels(
        perilune::lunar::parse_lunar_campaign("[epoch]\nutc = \"2025-01-01T00:00:00\"\n[orbit]\nframe = \"" + frame + "\"\n[gravity]\ndegree = 4\norder = 4\n",
                       "frame.toml"),
        perilune::io::DataPath());
  };
  const auto epoch = models_of("moon_equator_epoch"), fixed = models_of("moon_fixed_epoch");
  const auto j2000 = models_of("moon_equator_j2000"), icrf = models_of("icrf");
  EXPECT_TRUE(icrf.elements_to_icrf().isIdentity(0.0));
  EXPECT_TRUE(epoch.elements_to_icrf().isApprox(epoch.equator_to_icrf(), 0.0));
  EXPECT_LT((fixed.elements_to_icrf().col(2) - epoch.elements_to_icrf().col(2)).norm(), 1e-12);
  EXPECT_GT((fixed.elements_to_icrf().col(0) - epoch.elements_to_icrf().col(0)).norm(), 1e-3);
  const Vec3 a = perilune::models::iau2009_moon_angles(0.0);
  const Vec3 pole(std::cos(a[1]) * std::cos(a[0]), std::cos(a[1]) * std::sin(a[0]), std::sin(a[1]));
  EXPECT_LT((j2000.elements_to_icrf().col(2) - pole).norm(), 1e-12);
  // The J2000 pole is 2-3 deg from the 2025 one (the 18.6-year nodal term of the IAU series).
  const double deg = std::acos(j2000.elements_to_icrf().col(2).dot(epoch.elements_to_icrf().col(2))) * 180.0 / M_PI;
  EXPECT_GT(deg, 1.0);
  EXPECT_LT(deg, 4.0);
}
