// The low-thrust Earth-Moon CR3BP (kind cr3bp) against its invariants and the study's numbers
// (../shared/reference/cr3bp-low-thrust.md): modified Jacobi conservation and its jump rule,
// the mirror theorem with the thrust flipped at every crossing, the equilibria and gateway
// values, the published lunar orbit (a), and a map campaign refined into /periodic_orbits.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "io/results_file.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"
#include "kinds/cr3bp/moon_frame.hpp"
#include "models/cr3bp/cr3bp_dynamics.hpp"
#include "models/cr3bp/equilibria.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;
namespace fs = std::filesystem;
using models::Cr3bpDynamics;
using State = Cr3bpDynamics::State;

namespace {

constexpr double kMu = 0.0121550991;  // the study's 1/82.27
constexpr double kDeg = M_PI / 180.0;

cr3bp::Cr3bpOutcome fly(double x0, double c0, double alpha_deg, int crossings, models::ThrustRule rule = models::ThrustRule::kFlipEveryCrossing,
                        double a_lt = 0.07) {
  cr3bp::Cr3bpSettings s;
  s.rule = rule;
  cr3bp::Cr3bpInputs in;
  in.x0 = x0;
  in.c0 = c0;
  in.alpha_deg = alpha_deg;
  in.a_lt = a_lt;
  cr3bp::FlightOptions o;
  o.stop_after_crossings = crossings;
  return cr3bp::fly_cr3bp(s, in, o, nullptr);
}

// RKF7(8) at 1e-12 from y0 for t with a fixed thrust vector; the final state.
State propagate(Cr3bpDynamics& d, const State& y0, double t) {
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;
  ps.initial_step = 1e-3;
  engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps);
  return prop.run(d, 0.0, y0, t, {}, {}).y;
}

}  // namespace

// Over 60 TU (260 days) of a lunar orbit, ballistic and with constant thrust, C stays within
// 1e-9 of its start (RKF7(8) at 1e-12 drifts ~1e-11 per TU here; 1e-9 leaves a margin of 2).
TEST(Cr3bp, ModifiedJacobiIsConservedBallisticAndWithConstantThrust) {
  for (double a_lt : {0.0, 0.07}) {
    const auto r = fly(0.9950480, 3.17, 0.0, 1000, models::ThrustRule::kFixed, a_lt);
    ASSERT_GT(r.end_tu, 1.0) << "a_lt " << a_lt;
    EXPECT_LT(r.jacobi_error_max, 1e-9) << "a_lt " << a_lt << " over " << r.end_tu << " TU, stop " << r.stop_event;
  }
  // The flip-every-crossing rule changes the thrust only on y = 0, where the jump
  // 2 (a_new - a_old).r vanishes: C stays at C0 + 2 a_lt x0 cos(alpha).
  const auto m = fly(0.7966113, 3.00, 90.0, 8);
  EXPECT_LT(m.jacobi_error_max, 1e-9);
  EXPECT_NEAR(m.jacobi_initial, 3.00 + 2 * 0.07 * 0.7966113 * std::cos(90 * kDeg), 1e-12);
}

// Changing the thrust vector at r changes C by exactly 2 (a_new - a_old).r.
TEST(Cr3bp, JacobiJumpRuleWhenTheAngleChanges) {
  Cr3bpDynamics d(kMu);
  d.set_thrust(0.07, 30 * kDeg, 0.0);
  State y0;
  y0 << 0.85, 0.05, 0.0, 0.02, 0.3, 0.0;
  const double c_start = d.jacobi(y0);
  const State y1 = propagate(d, y0, 0.7);
  const Eigen::Vector3d a_old = d.thrust();
  d.set_thrust(0.07, 150 * kDeg, 10 * kDeg);
  const double jump = 2.0 * (d.thrust() - a_old).dot(y1.head<3>());
  ASSERT_GT(std::abs(jump), 1e-3);
  const State y2 = propagate(d, y1, 0.5);
  EXPECT_NEAR(d.jacobi(y2) - c_start, jump, 1e-10);
}

// Mirror theorem with thrust: a run reflected in y, reversed in time and flown with the
// mirrored angles retraces the forward one crossing by crossing back to its start.
TEST(Cr3bp, ReflectedTimeReversedRunRetracesTheOrbit) {
  const int k = 5;
  const auto fwd = fly(0.9950480, 3.17, 0.0, k);
  ASSERT_EQ(fwd.crossings.size(), static_cast<std::size_t>(k));
  cr3bp::Cr3bpSettings s;
  s.initial_mode = "state";
  cr3bp::Cr3bpInputs in;
  const State& e = fwd.y_end;
  in.x = e[0];
  in.y = 0.0;  // on the axis (the located crossing leaves ~1e-17): no crossing at t = 0
  in.z = e[2];
  in.vx = -e[3];
  in.vy = e[4];
  in.vz = -e[5];
  // The last forward arc flew alpha (flips at crossings 1..4 leave +alpha on arc 5); the
  // mirrored run starts with -alpha and flips at every crossing too.
  in.alpha_deg = -0.0;
  cr3bp::FlightOptions o;
  o.stop_after_crossings = k;
  const auto back = cr3bp::fly_cr3bp(s, in, o, nullptr);
  ASSERT_EQ(back.crossings.size(), static_cast<std::size_t>(k));
  const double t_k = fwd.crossings.back().t;
  for (int j = 1; j < k; ++j) {  // mirrored crossing j is forward crossing k - j
    const auto& b = back.crossings[static_cast<std::size_t>(j - 1)];
    const auto& f = fwd.crossings[static_cast<std::size_t>(k - j - 1)];
    EXPECT_NEAR(b.t, t_k - f.t, 1e-8) << j;
    EXPECT_NEAR(b.x, f.x, 1e-8) << j;
    EXPECT_NEAR(b.xdot, -f.xdot, 1e-8) << j;
  }
  EXPECT_NEAR(back.crossings.back().t, t_k, 1e-8);
  EXPECT_NEAR((back.y_end.head<3>() - fwd.y0.head<3>()).norm(), 0.0, 1e-8);
  EXPECT_NEAR(back.y_end[4], fwd.y0[4], 1e-8);
}

// The same with alpha = 70 deg (the thrust field mirrored: the test is not trivial).
TEST(Cr3bp, MirrorTheoremWithObliqueThrust) {
  const int k = 3;
  const auto fwd = fly(0.85, 3.1, 70.0, k);
  ASSERT_EQ(fwd.crossings.size(), static_cast<std::size_t>(k));
  cr3bp::Cr3bpSettings s;
  s.initial_mode = "state";
  cr3bp::Cr3bpInputs in;
  const State& e = fwd.y_end;
  in.x = e[0], in.y = 0.0, in.z = e[2], in.vx = -e[3], in.vy = e[4], in.vz = -e[5];
  // Arc k flew (-1)^(k-1) 70 deg = +70 (k = 3); the mirrored run starts with its negative.
  in.alpha_deg = -70.0;
  cr3bp::FlightOptions o;
  o.stop_after_crossings = k;
  const auto back = cr3bp::fly_cr3bp(s, in, o, nullptr);
  ASSERT_EQ(back.crossings.size(), static_cast<std::size_t>(k));
  EXPECT_NEAR(back.crossings.back().t, fwd.crossings.back().t, 1e-8);
  EXPECT_NEAR((back.y_end.head<3>() - fwd.y0.head<3>()).norm(), 0.0, 1e-8);
  EXPECT_NEAR(back.y_end[3], -fwd.y0[3], 1e-8);
  EXPECT_NEAR(back.y_end[4], fwd.y0[4], 1e-8);
}

// Ballistic L1, L2 of the reference (x = 0.836893, 1.155700 for the study's mu), the gateway
// values at a_lt = 0.07, alpha = 70 deg (3.22948, 3.22930), and the published angle limits
// (69.8 and 103.6 deg), computed as roots in alpha. The study read its angles off plots at
// 0.1-deg steps, so the roots are held to 0.1 deg (measured: 69.73 and 103.6x deg).
TEST(Cr3bp, EquilibriaGatewaysAndOpeningAngles) {
  const auto ballistic = models::equilibria(kMu, Eigen::Vector3d::Zero());
  ASSERT_EQ(ballistic.size(), 5u);  // L1..L5
  const auto l1 = models::gateway(ballistic, "L1"), l2 = models::gateway(ballistic, "L2");
  ASSERT_TRUE(l1 && l2);
  EXPECT_NEAR(l1->r.x(), 0.836893, 1e-6);
  EXPECT_NEAR(l2->r.x(), 1.155700, 1e-6);
  const auto g70 = models::gateways(kMu, models::in_plane_thrust(0.07, 70 * kDeg));
  EXPECT_NEAR(models::gateway(g70, "L1")->jacobi, 3.22948, 5e-6);
  EXPECT_NEAR(models::gateway(g70, "L2")->jacobi, 3.22930, 5e-6);
  EXPECT_FALSE(models::gateway(models::gateways(kMu, models::in_plane_thrust(0.07, 0.0)), "L3"));
  EXPECT_TRUE(models::gateway(models::gateways(kMu, models::in_plane_thrust(0.07, 90 * kDeg)), "L3"));
  auto c = [&](double al, const char* label) {
    const auto g = models::gateway(models::gateways(kMu, models::in_plane_thrust(0.07, al)), label);
    return g ? g->jacobi : std::nan("");
  };
  const auto r12 = models::roots_in_alpha([&](double al) { return c(al, "L2") - c(al, "L1"); }, 1 * kDeg);
  ASSERT_EQ(r12.size(), 2u);
  EXPECT_NEAR(r12[0] / kDeg, -69.8, 0.1);
  EXPECT_NEAR(r12[1] / kDeg, 69.8, 0.1);
  const auto r23 = models::roots_in_alpha([&](double al) { return c(al, "L3") - c(al, "L2"); }, 1 * kDeg);
  ASSERT_EQ(r23.size(), 2u);
  EXPECT_NEAR(std::abs(r23[0]) / kDeg, 103.6, 0.1);
  EXPECT_NEAR(std::abs(r23[1]) / kDeg, 103.6, 0.1);
}

// Lunar orbit (a) of the study: C0 3.17, alpha 0, x0 0.99505; the reconstruction refines it
// to x0 0.9950480 with k = 5, T = 6.30460 TU (27.38 d), D_M 1031.5 km. Five years of thrust at
// 1.96e-4 m/s^2 and c = 30 km/s leave m/m0 = 0.357.
TEST(Cr3bp, PublishedLunarOrbitA) {
  const auto r = fly(0.9950480, 3.17, 0.0, 10);
  ASSERT_GE(r.crossings.size(), 5u);
  EXPECT_LT(std::abs(r.crossings[4].xdot), 2e-5);  // x0 given to 7 digits
  EXPECT_NEAR(2 * r.crossings[4].t, 6.30460, 2e-4);
  EXPECT_NEAR(r.dmin_moon_km, 1031.5, 1.0);
  EXPECT_NEAR(std::exp(-1.96e-4 * 1826.25 * 86400 / 30e3), 0.357, 5e-4);
}

// A small map through `perilune run`, then `perilune periodic`: lunar orbit (a) is found,
// refined to |x'_5| < 1e-10 and written to /periodic_orbits; the map is identical on 1 and
// 2 threads.
TEST(Cr3bp, MapCampaignFindsLunarOrbitA) {
  const fs::path dir = perilune::testing::temp_dir("cr3bp-map");
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/deleo2022-lunar-a-quick.toml";
  ASSERT_EQ(perilune::testing::run_perilune({"run", preset, "--out", dir / "m.h5", "--threads", "2"}).exit_status, 0);
  ASSERT_EQ(perilune::testing::run_perilune({"run", preset, "--out", dir / "m1.h5", "--threads", "1"}).exit_status, 0);
  const auto a = perilune::testing::read_file(dir / "m.h5"), b = perilune::testing::read_file(dir / "m1.h5");
  ASSERT_EQ(a.contents.rows.size(), b.contents.rows.size());
  for (std::size_t k = 0; k < a.contents.rows.size(); ++k)
    for (std::size_t v = 0; v < a.contents.rows[k].values.size(); ++v)
      ASSERT_TRUE(perilune::testing::same_value(a.contents.rows[k].values[v], b.contents.rows[k].values[v]));
  ASSERT_EQ(perilune::testing::run_perilune({"periodic", dir / "m.h5"}).exit_status, 0);
  const auto tables = io::read_tables(dir / "m.h5");
  ASSERT_EQ(tables.size(), 1u);
  ASSERT_EQ(tables[0].first, "periodic_orbits");
  const auto col = [&](const std::string& n) -> const io::TableColumn& {
    for (const auto& c : tables[0].second)
      if (c.name == n) return c;
    throw std::out_of_range(n);
  };
  bool found = false;
  for (std::size_t r = 0; r < col("x0").values.size(); ++r) {
    if (std::abs(col("x0").values[r] - 0.9950480) > 2e-6) continue;
    found = true;
    EXPECT_EQ(col("crossing").values[r], 5.0);
    EXPECT_NEAR(col("period_tu").values[r], 6.30460, 1e-4);
    EXPECT_LT(col("residual").values[r], 1e-10);
    EXPECT_LT(col("closure_error").values[r], 1e-7);
    EXPECT_EQ(col("class").strings[r], "lunar");
  }
  EXPECT_TRUE(found) << "lunar orbit (a) not among " << col("x0").values.size() << " orbits";
  EXPECT_EQ(perilune::testing::run_perilune({"summary", dir / "m.h5"}).exit_status, 0);
}

// [analysis] periodic_orbits = true: `perilune run` alone leaves /periodic_orbits in the
// file, row for row the table `perilune periodic` writes from the same map; a resume of the
// finished file (what follows a run killed during the search) writes it again; the key is
// refused outside a Poincare map, naming it.
TEST(Cr3bp, RunRefinesPeriodicOrbitsWhenAsked) {
  const fs::path dir = perilune::testing::temp_dir("cr3bp-analysis");
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/deleo2022-lunar-a-quick.toml";
  std::ifstream in(preset);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path asked = dir / "asked.toml";
  std::ofstream(asked) << text << "\n[analysis]\nperiodic_orbits = true\n";
  ASSERT_EQ(perilune::testing::run_perilune({"run", asked, "--out", dir / "a.h5"}).exit_status, 0);
  ASSERT_EQ(perilune::testing::run_perilune({"run", preset, "--out", dir / "p.h5"}).exit_status, 0);
  EXPECT_TRUE(io::read_tables(dir / "p.h5").empty());  // not asked: no search
  ASSERT_EQ(perilune::testing::run_perilune({"periodic", dir / "p.h5"}).exit_status, 0);
  auto x0_of = [](const fs::path& f) {
    const auto tables = io::read_tables(f);
    EXPECT_EQ(tables.size(), 1u);
    for (const auto& c : tables.at(0).second)
      if (c.name == "x0") return c.values;
    return std::vector<double>{};
  };
  const std::vector<double> by_run = x0_of(dir / "a.h5"), by_command = x0_of(dir / "p.h5");
  ASSERT_FALSE(by_run.empty());
  EXPECT_EQ(by_run, by_command);
  ASSERT_EQ(perilune::testing::run_perilune({"run", asked, "--out", dir / "a.h5", "--resume"}).exit_status, 0);
  EXPECT_EQ(x0_of(dir / "a.h5"), by_command);

  try {
    kinds::parse_campaign("[campaign]\nkind = \"cr3bp\"\n[initial]\nmode = \"state\"\nx = 0.9\nvy = 0.1\n"
                              "[analysis]\nperiodic_orbits = true\n",
                              "state.toml");
    FAIL() << "periodic_orbits accepted without a Poincare map";
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.periodic_orbits"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("state.toml:8"), std::string::npos) << e.what();
  }
}

// The reference's Moon frame (coverage-visibility.md, section 2): a point of the synodic plane
// at synodic longitude lam has Moon-frame latitude asin(sin d sin(th + lam)), d = i - eps,
// th = th0 + t; with i = eps it stays on the lunar equator at longitude lam (i1 from the Earth
// towards the Moon: longitude 0 is the far side).
TEST(Cr3bp, MoonFrameTiltsTheSynodicPlaneByIMinusEps) {
  const double deg = M_PI / 180.0;
  cr3bp::MoonFrameGeometry g;
  g.inclination_rad = 28.74 * deg;
  g.obliquity_rad = 23.4 * deg;
  g.phase_rad = 180.0 * deg;
  for (double t : {0.0, 0.7, 2.5, 6.3})
    for (double lam : {0.0, 0.4, 1.9, -2.2}) {
      const Eigen::Vector3d r = cr3bp::moon_frame_position(Eigen::Vector3d(std::cos(lam), std::sin(lam), 0.0) * 1000.0, t, g);
      EXPECT_NEAR(std::asin(r.z() / r.norm()), std::asin(std::sin(5.34 * deg) * std::sin(M_PI + t + lam)), 1e-12) << t << " " << lam;
    }
  g.inclination_rad = g.obliquity_rad;
  const Eigen::Vector3d r = cr3bp::moon_frame_position(Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0) * 1000.0, 1.1, g);
  EXPECT_NEAR(r.z(), 0.0, 1e-9);
  EXPECT_NEAR(std::atan2(r.y(), r.x()), 0.3, 1e-12);
}

// [coverage] on orbit (a) (the quick preset with the exact mirror pair of inclinations 18.06 and
// 28.74 = 2 eps - 18.06): the span is one period 2 t_5 = 27.38 d (published 27.4); the
// structural checks of the reference: at i = eps the direction-only map is symmetric in
// longitude and independent of latitude; the maps at i and 2 eps - i mirror each other east-west.
// Tolerance: one sample step for the symmetry. The mirror is exact only when the Earth-Moon line
// turns a whole number of times per period: it turns T = 2 pi + 0.021 TU, so the mirror image of
// the span [0, T) is shifted by 0.021 TU (0.092 d) in the line's phase; cells agree to that
// shift plus a step, except where the shift moves a run across a merge (measured: 2 cells of
// 264 jump by 1.4 d), so at least 98 % of the cells off the poles agree.
TEST(Cr3bp, ConstellationVisibilityOfOrbitA) {
  const fs::path dir = perilune::testing::temp_dir("cr3bp-coverage");
  std::ifstream in(perilune::testing::source_root() / "campaigns/presets/deleo2022-constellation-visibility-quick.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "[18.16, 23.4, 28.74]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "[18.06, 23.4, 28.74]");
  std::ofstream(dir / "c.toml") << text;
  ASSERT_EQ(perilune::testing::run_perilune({"run", dir / "c.toml", "--out", dir / "c.h5"}).exit_status, 0);
  const auto f = perilune::testing::read_file(dir / "c.h5");
  ASSERT_EQ(f.contents.rows.size(), 3u);
  const double span = f.get(0, "coverage_span_days");
  EXPECT_NEAR(span, 27.3776, 1e-3);
  const double dt = 1e-3 * 4.342480 * (1 + 1e-3);  // the sample step (step_tu 1e-3, rounded to a divisor of T)
  const std::size_t nlat = 13, nlon = 24;          // 15 deg: lat -90 ... 90, lon -180 ... 165
  auto map = [&](std::size_t row) {
    const std::size_t off = f.schema.offset("max_visibility_days");
    return std::vector<double>(f.contents.rows[row].values.begin() + static_cast<long>(off),
                               f.contents.rows[row].values.begin() + static_cast<long>(off + nlat * nlon));
  };
  auto mirror = [&](std::size_t j) { return (nlon - j) % nlon; };  // lon -> -lon on the -180 ... 165 grid
  const double shift = (span / 4.342480 - 2.0 * M_PI) * 4.342480;   // days of the line's extra turn
  const auto m18 = map(0), m23 = map(1), m28 = map(2);
  std::size_t agree = 0, cells = 0;
  for (std::size_t i = 1; i + 1 < nlat; ++i)
    for (std::size_t j = 0; j < nlon; ++j) {
      EXPECT_NEAR(m23[i * nlon + j], m23[i * nlon + mirror(j)], dt) << "i = eps: symmetric in longitude";
      EXPECT_NEAR(m23[i * nlon + j], m23[nlon * (nlat / 2) + j], dt) << "i = eps: independent of latitude";
      ++cells;
      if (std::abs(m18[i * nlon + mirror(j)] - m28[i * nlon + j]) <= shift + dt) ++agree;
    }
  EXPECT_GE(static_cast<double>(agree), 0.98 * static_cast<double>(cells)) << agree << " of " << cells;
  // Three satellites phased by T / 3 keep both stations of the study in view.
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(f.get(k, "south_70e_longest_gap_days"), 0.0) << k;
    EXPECT_GT(f.get(k, "south_70e_min_best_elevation_deg"), 0.0) << k;
    EXPECT_GT(f.get(k, "coverage_continuous_fraction"), 0.5) << k;
  }
}

// Capture and escape (reference section 3) on the quick preset: at 2255 km and C = 3.184 the
// 70-deg capture thrust closes both gateways at every periselene angle; the Jacobi check
// follows the jumps at the escape burn and the cut-off (the departure stays at the
// integrator's 1e-9 level); at the cut-off C equals the ballistic C_L2 (3.17220), so the gate
// closes behind the craft; and at least one sample escapes through L2.
TEST(Cr3bp, CaptureThenEscapeThroughL2) {
  const fs::path dir = perilune::testing::temp_dir("cr3bp-capture");
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/deleo2022-capture-escape-quick.toml";
  ASSERT_EQ(perilune::testing::run_perilune({"run", preset, "--out", dir / "c.h5"}).exit_status, 0);
  const auto f = perilune::testing::read_file(dir / "c.h5");
  const double c_l2_ballistic = models::gateway(models::gateways(kMu, Eigen::Vector3d::Zero()), "L2")->jacobi;
  EXPECT_NEAR(c_l2_ballistic, 3.17220, 5e-6);
  int escaped = 0;
  for (std::size_t k = 0; k < f.contents.rows.size(); ++k) {
    EXPECT_EQ(f.get(k, "capture_trapped"), 1.0) << k;
    EXPECT_LT(f.get(k, "jacobi_error_max"), 1e-9) << k;
    if (!std::isnan(f.get(k, "escape_cutoff_days"))) {
      EXPECT_NEAR(f.get(k, "escape_jacobi_after_cutoff"), c_l2_ballistic, 1e-9) << k;
    }
    if (f.contents.rows[k].stop_event == "escape") {
      ++escaped;
      EXPECT_EQ(f.get(k, "escape_admissible"), 1.0);
      EXPECT_GT(f.get(k, "escape_cutoff_days"), f.get(k, "escape_exit_days"));
      EXPECT_NEAR(f.get(k, "mass_ratio_final"), std::exp(-1.96e-4 * f.get(k, "burn_days") * 86400 / 30e3), 1e-12);
    }
  }
  EXPECT_GE(escaped, 1);
}
