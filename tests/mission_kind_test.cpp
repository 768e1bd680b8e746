// The campaign engine across mission kinds, and the defects fixed while generalizing it:
// the kind registry and column table, merge of tuned shards, the one horizon when max_days
// is dispersed, HDF5 handles released on errors, and the --threads range message.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/mission_kind.hpp"
#include "io/h5_handle.hpp"
#include "io/results_file.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "models/constants.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;
namespace fs = std::filesystem;
using perilune::testing::read_file;
using perilune::testing::run_perilune;
using perilune::testing::same_value;

namespace {

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

// Runs the perilune binary through the shell and returns (exit status, stderr).
std::pair<int, std::string> run_capturing(const std::string& args) {
  const std::string cmd = std::string(PERILUNE_BINARY) + " " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// A polar orbit about a two-body Moon with its periapsis 40 km and apoapsis 54 km above the
// 1737.4 km sphere, flown 0.06 days with law deadband (50 km +-5 km): one burn at the first
// apoapsis. `campaign`, `control` and `tail` add keys to [campaign], [control] and the end.
std::string two_body_deadband_campaign(const std::string& campaign, const std::string& control, const std::string& tail) {
  const double R = 1737.4, rp = R + 40.0, ra = R + 54.0, a = 0.5 * (rp + ra), e = (ra - rp) / (ra + rp);
  std::ostringstream t;
  t.precision(17);
  t << "[campaign]\nmax_days = 0.06\n" << campaign << "[orbit]\na_km = " << a << "\ne = " << e << "\ni_deg = 90.0\n[gravity]\ndegree = 0\n"
    << "[perturbations]\nearth = false\nsun = false\n[integrator]\ntolerance = 1e-12\n"
    << "[control]\nlaw = \"deadband\"\nh_ref_km = 50.0\nband_km = 5.0\n" << control << tail << "[output]\ntrajectory_step_min = 0\n";
  return t.str();
}

}  // namespace

TEST(MissionKind, RegistryKnowsLunarAndEveryKindHasTheHorizonKey) {
  for (const std::string& name : kinds::registry().names()) {
    const auto k = kinds::registry().make(name);
    ASSERT_NE(k, nullptr) << name;
    EXPECT_EQ(k->name(), name);
    bool horizon = false;
    std::set<std::string> seen;
    for (const auto& key : k->keys()) {
      horizon |= key.name == campaigns::kHorizonKey;
      EXPECT_TRUE(seen.insert(key.name).second) << "key listed twice: " << key.name;
    }
    EXPECT_TRUE(horizon) << name;
  }
  EXPECT_EQ(kinds::registry().make("no-such-kind"), nullptr);
  // [campaign] kind defaults to lunar; an unknown one names the valid ones.
  EXPECT_EQ(kinds::parse_campaign("", "k.toml").kind->name(), "lunar");
  EXPECT_EQ(kinds::parse_campaign("[campaign]\nkind = \"lunar\"\n", "k.toml").kind->name(), "lunar");
  try {
    kinds::parse_campaign("[campaign]\nkind = \"mars\"\n", "k.toml");
    FAIL();
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("k.toml:2: key 'campaign.kind'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'lunar'"), std::string::npos) << e.what();
  }
}

TEST(MissionKind, LunarColumnTableIsConsistent) {
  const campaigns::Campaign c = kinds::parse_campaign(
      "[control]\nlaw = \"liu2022\"\n[output]\naltitude_histogram_km = { start = 30.0, stop = 60.0, step = 5.0 }\n", "t.toml");
  const io::ResultSchema s = c.kind->schema(c);
  std::set<std::string> names;
  for (const auto& col : s.columns) {
    EXPECT_TRUE(names.insert(col.name).second) << col.name;
    EXPECT_FALSE(col.units.empty()) << col.name;
    EXPECT_FALSE(col.description.empty()) << col.name;
    if (col.width > 1) {
      bool found = false;
      for (const auto& sc : s.scales) found |= sc.name == col.scale && sc.values.size() == col.width;
      EXPECT_TRUE(found) << col.name << ": no scale " << col.scale << " of width " << col.width;
    }
  }
  EXPECT_EQ(s.column("altitude_fraction").width, 8u);  // 6 bins + under/overflow
  EXPECT_EQ(s.offset("fuel_depleted_days"), 1u);
  EXPECT_EQ(s.blank_values().size(), s.row_width());
  for (const std::string& v : c.trajectory) EXPECT_NE(s.trajectory_variable(v), nullptr) << v;
}

// A file carries the columns of its law: none for maintenance without a law, none of the
// thrust law's with impulsive burns, no maneuvers without them.
TEST(MissionKind, LunarColumnsFollowTheLaw) {
  auto columns_of = [](const std::string& law) {
    const campaigns::Campaign c = kinds::parse_campaign("[control]\nlaw = \"" + law + "\"\n", "t.toml");
    std::set<std::string> names;
    for (const auto& col : c.kind->schema(c).columns) names.insert(col.name);
    return names;
  };
  const auto none = columns_of("none"), liu = columns_of("liu2022"), deadband = columns_of("deadband");
  for (const char* k : {"maintenance_days", "fuel_used_kg", "thrust_time_days", "control_weights", "altitude_fraction", "maneuver_count"})
    EXPECT_EQ(none.count(k), 0u) << k;
  for (const char* k : {"lifetime_days", "min_altitude_km", "max_altitude_km", "n_steps"}) {
    EXPECT_EQ(none.count(k), 1u) << k;
    EXPECT_EQ(deadband.count(k), 1u) << k;
  }
  for (const char* k : {"thrust_time_days", "burn_count", "control_weights", "out_of_band_fraction"}) {
    EXPECT_EQ(liu.count(k), 1u) << k;
    EXPECT_EQ(deadband.count(k), 0u) << k;
  }
  for (const char* k : {"maneuver_count", "total_delta_v_mps", "maneuver_t_days"}) {
    EXPECT_EQ(liu.count(k), 0u) << k;
    EXPECT_EQ(deadband.count(k), 1u) << k;
  }
  EXPECT_EQ(deadband.count("maintenance_days"), 1u);
}

// Before: make_layout sized trajectories and the survival grid by the base and grid values
// of max_days only, so a sample whose dispersed max_days exceeded the base lost the end of
// its trajectory, while the ephemeris span (a third computation) covered it.
TEST(MissionKind, DispersedHorizonSizesTrajectoriesAndSurvival) {
  const fs::path dir = perilune::testing::temp_dir("horizon");
  const fs::path c = write(dir, "h.toml",
                           "[campaign]\nseed = 4\nmax_days = 0.5\n[gravity]\ndegree = 4\n[dispersion]\nsamples_per_point = 4\n"
                           "\"campaign.max_days\" = { uniform = [0.0, 0.5] }\n[output]\ntrajectory_step_min = 60.0\n");
  const campaigns::Campaign parsed = kinds::load_campaign(c);
  double longest = 0;
  for (std::size_t k = 0; k < parsed.sample_count(); ++k) longest = std::max(longest, parsed.value(parsed.sample(k), "campaign.max_days"));
  ASSERT_GT(longest, 0.6);
  EXPECT_EQ(parsed.horizon_days, longest);
  EXPECT_EQ(parsed.trajectory_length(), static_cast<std::size_t>(std::floor(longest * 24 + 1e-9)) + 1);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "h.h5"}).exit_status, 0);
  const auto f = read_file(dir / "h.h5");
  const auto& days = f.input("campaign_max_days").values;
  for (std::size_t k = 0; k < days.size(); ++k) {
    const auto& alt = f.contents.rows[k].trajectory.at(0);
    const std::size_t last = static_cast<std::size_t>(std::floor(days[k] * 24 + 1e-9));
    ASSERT_LT(last, alt.size()) << "sample " << k;
    EXPECT_TRUE(std::isfinite(alt[last])) << "sample " << k << " lost its trajectory at " << last << " h";
  }
}

// Before: merge rebuilt the layout from the stored TOML, so a merge of tuned shards lost
// /tuning, the gravity_surrogate attribute, and the tuned weights in /inputs.
TEST(MissionKind, MergeOfTunedShardsEqualsTheUnshardedTunedRun) {
  const fs::path dir = perilune::testing::temp_dir("merge-tuned");
  const fs::path c = write(dir, "t.toml",
                           "[campaign]\nname = \"mt\"\nseed = 8\nmax_days = 1.5\n[orbit]\na_km = 1788.0\ne = 0.0005\nraan_deg = 240.0\n"
                           "[gravity]\ndegree = 6\n[control]\nlaw = \"liu2022\"\nweights = \"optimize\"\n"
                           "[tuning]\nhorizon_days = 1.0\nbudget = 8\n[grid]\n\"orbit.i_deg\" = [3.0, 27.0]\n"
                           "[output]\ntrajectory_step_min = 120.0\n");
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "all.h5"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "s1.h5", "--shard", "1/2"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "s2.h5", "--shard", "2/2"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"merge", dir / "m.h5", dir / "s1.h5", dir / "s2.h5"}).exit_status, 0);
  const auto a = read_file(dir / "all.h5"), m = read_file(dir / "m.h5");
  ASSERT_EQ(a.contents.inputs.size(), m.contents.inputs.size());
  for (std::size_t k = 0; k < a.contents.inputs.size(); ++k)
    EXPECT_TRUE(perilune::testing::same_values(a.contents.inputs[k].values, m.contents.inputs[k].values)) << a.contents.inputs[k].name;
  const double w = a.input("control_weights_a").values[0];
  EXPECT_GT(w, 0.0);  // the tuned weight, not the 0 ("auto") of the campaign file
  ASSERT_EQ(a.contents.rows.size(), m.contents.rows.size());
  for (std::size_t k = 0; k < a.contents.rows.size(); ++k) {
    EXPECT_EQ(a.contents.rows[k].stop_event, m.contents.rows[k].stop_event);
    for (std::size_t v = 0; v < a.contents.rows[k].values.size(); ++v)
      EXPECT_TRUE(same_value(a.contents.rows[k].values[v], m.contents.rows[k].values[v])) << k << "," << v;
  }
  ASSERT_FALSE(a.contents.fixed.empty());
  ASSERT_EQ(a.contents.fixed.size(), m.contents.fixed.size());
  for (std::size_t k = 0; k < a.contents.fixed.size(); ++k) {
    EXPECT_EQ(a.contents.fixed[k].group, "tuning");
    EXPECT_EQ(a.contents.fixed[k].name, m.contents.fixed[k].name);
    if (a.contents.fixed[k].name == "core_seconds") continue;  // timing
    ASSERT_EQ(a.contents.fixed[k].values.size(), m.contents.fixed[k].values.size());
    for (std::size_t v = 0; v < a.contents.fixed[k].values.size(); ++v)
      EXPECT_TRUE(same_value(a.contents.fixed[k].values[v], m.contents.fixed[k].values[v])) << a.contents.fixed[k].name;
  }
  EXPECT_EQ(m.contents.attrs.get("gravity_surrogate"), a.contents.attrs.get("gravity_surrogate"));
  EXPECT_EQ(m.contents.attrs.get("gravity_sha256"), a.contents.attrs.get("gravity_sha256"));
  EXPECT_FALSE(m.contents.attrs.get("gravity_surrogate").empty());
}

// Before: a reader threw between H5Fopen and H5Fclose (a bad n_samples attribute, a missing
// dataset) and left the file open; the handle was copyable, so a copy closed it twice.
TEST(MissionKind, ReadersReleaseEveryHandleOnErrors) {
  static_assert(!std::is_copy_constructible_v<io::H5Handle> && !std::is_copy_assignable_v<io::H5Handle>);
  static_assert(std::is_nothrow_move_constructible_v<io::H5Handle>);
  const fs::path dir = perilune::testing::temp_dir("h5-leak");
  auto make = [&](const std::string& name, const char* n_samples) {
    const fs::path p = dir / name;
    io::H5Handle f(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    for (auto [k, v] : {std::pair{"format", "perilune-campaign"}, std::pair{"n_samples", n_samples}}) {
      io::H5Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(t, H5T_VARIABLE);
      io::H5Handle sp(H5Screate(H5S_SCALAR), H5Sclose);
      io::H5Handle a(H5Acreate2(f, k, t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      H5Awrite(a, t, &v);
    }
    return p;
  };
  const campaigns::Campaign c = kinds::parse_campaign("", "x.toml");
  const io::ResultSchema schema = c.kind->schema(c);
  for (const fs::path& p : {make("bad-count.h5", "oops"), make("no-results.h5", "3")}) {
    EXPECT_THROW(io::read_results(p, schema, true), std::runtime_error) << p;
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "handles left open after reading " << p;
  }
  // A move hands the identifier over: closed once, by the new owner.
  io::H5Handle a(H5Screate(H5S_SCALAR), H5Sclose);
  const hid_t id = a.id;
  io::H5Handle b = std::move(a);
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(b.id, id);
  EXPECT_GT(H5Iis_valid(id), 0);
  b.reset();
  EXPECT_LE(H5Iis_valid(id), 0);
}

// Before: --threads -3 printed CLI11's NonNegativeNumber range, a 300-digit upper limit.
TEST(MissionKind, NegativeThreadCountNamesTheValidRange) {
  const fs::path dir = perilune::testing::temp_dir("kind-threads");
  const fs::path c = write(dir, "c.toml", "[campaign]\nmax_days = 0.1\n[gravity]\ndegree = 4\n");
  const auto [status, err] = run_capturing("run " + c.string() + " --out " + (dir / "x.h5").string() + " --threads -3");
  EXPECT_EQ(status, 2);
  EXPECT_LT(err.size(), 300u) << err;
  EXPECT_NE(err.find("not in range 0 to 4096"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

// The altitude checks use the Moon's reference radius constant, not a literal beside it.
TEST(MissionKind, SurfaceCheckFollowsTheRadiusConstant) {
  const double R = models::constants::kRadiusMoon;
  auto text = [](double a) { return "[orbit]\ne = 0.0\na_km = " + std::to_string(a) + "\n"; };
  EXPECT_NO_THROW(kinds::parse_campaign(text(R + 0.01), "r.toml"));
  EXPECT_THROW(kinds::parse_campaign(text(R), "r.toml"), campaigns::CampaignError);
}

// A file of format 1 (tests/fixtures/format1-small.h5, written by the previous main) still reads,
// summarizes and resumes; its values equal a run of today's build bit for bit.
TEST(MissionKind, FormatOneFilesReadSummarizeAndResume) {
  const fs::path data = perilune::testing::source_root() / "tests/fixtures";
  const fs::path dir = perilune::testing::temp_dir("format1");
  const auto old = read_file(data / "format1-small.h5");
  EXPECT_EQ(old.contents.attrs.get("format_version"), "1");
  ASSERT_EQ(old.finals().size(), 4u);
  for (const auto& r : old.contents.rows) EXPECT_EQ(r.stop_event, "");  // format 1 did not record it
  EXPECT_EQ(run_perilune({"summary", data / "format1-small.h5"}).exit_status, 0);

  ASSERT_EQ(run_perilune({"run", data / "format1-small.toml", "--out", dir / "now.h5"}).exit_status, 0);
  const auto now = read_file(dir / "now.h5");
  ASSERT_EQ(now.contents.rows.size(), old.contents.rows.size());
  for (std::size_t k = 0; k < now.contents.rows.size(); ++k) {
    EXPECT_FALSE(now.contents.rows[k].stop_event.empty());
    for (std::size_t v = 0; v < now.contents.rows[k].values.size(); ++v)
      EXPECT_TRUE(same_value(now.contents.rows[k].values[v], old.contents.rows[k].values[v])) << k << "," << v;
    EXPECT_EQ(now.contents.rows[k].trajectory, old.contents.rows[k].trajectory);
  }

  fs::copy_file(data / "format1-small.h5", dir / "resumed.h5");
  ASSERT_EQ(run_perilune({"run", data / "format1-small.toml", "--out", dir / "resumed.h5", "--resume"}).exit_status, 0);
  const auto resumed = read_file(dir / "resumed.h5");
  EXPECT_EQ(resumed.contents.attrs.get("format_version"), "2");
  for (std::size_t k = 0; k < resumed.contents.rows.size(); ++k)
    for (std::size_t v = 0; v < resumed.contents.rows[k].values.size(); ++v)
      EXPECT_TRUE(same_value(resumed.contents.rows[k].values[v], old.contents.rows[k].values[v]));
}

// Frozen seeding ([orbit] frozen = true): e and argp come from the averaged theory, dispersions
// of e become offsets around it, the frozen orbit's eccentricity varies less than its
// non-frozen neighbour's over 30 days of the full model, and a gap of the e-I diagram is one
// clear error naming the key.
TEST(MissionKind, FrozenSeedingFillsEAndArgp) {
  const fs::path dir = perilune::testing::temp_dir("frozen-seed");
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/frozen-seeding-quick.toml";
  ASSERT_EQ(run_perilune({"run", preset, "--out", dir / "f.h5"}).exit_status, 0);
  const auto f = read_file(dir / "f.h5");
  ASSERT_EQ(f.contents.rows.size(), 2u);
  EXPECT_EQ(f.input("orbit_frozen").values, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(f.input("orbit_e").values[0], 0.01);
  EXPECT_NEAR(f.input("orbit_e").values[1], 0.0036, 1e-4);  // the study's I = 84 deg frozen e
  EXPECT_EQ(f.input("orbit_argp_deg").values[1], 90.0);
  auto e_range = [&](std::size_t k) {
    const auto& e = f.contents.rows[k].trajectory.at(2);
    float lo = e[0], hi = e[0];
    for (float x : e)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    return hi - lo;
  };
  EXPECT_LT(e_range(1), e_range(0));
  // Dispersed e around the frozen value.
  std::string text;
  {
    std::ifstream in(preset);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string dispersed = text.substr(0, text.find("\n[grid]") + 1) +
                                "[dispersion]\nsamples_per_point = 3\n\"orbit.e\" = { uniform = [0.0, 0.001] }\n" +
                                "[output]\ntrajectory_step_min = 0.0\n";
  std::string frozen_on = dispersed;
  frozen_on.replace(frozen_on.find("frozen_model"), 0, "frozen = true\n");
  frozen_on.replace(frozen_on.find("max_days = 30.0"), 15, "max_days = 0.2");
  const fs::path c2 = write(dir, "d.toml", frozen_on);
  ASSERT_EQ(run_perilune({"run", c2, "--out", dir / "d.h5"}).exit_status, 0);
  const auto g = read_file(dir / "d.h5");
  for (double e : g.input("orbit_e").values) {
    EXPECT_GE(e, 0.0036 - 1e-4);
    EXPECT_LE(e, 0.0036 + 0.001 + 1e-4);
  }
  // A gap: at a = 1861 km no non-impact frozen orbit exists near I = 35 deg.
  std::string gap = frozen_on;
  gap.replace(gap.find("i_deg = 84.0"), 12, "i_deg = 35.0");
  const fs::path c3 = write(dir, "gap.toml", gap);
  const auto [status, err] = run_capturing("run " + c3.string() + " --out " + (dir / "gap.h5").string());
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("orbit.frozen"), std::string::npos) << err;
  EXPECT_NE(err.find("i = 35"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "gap.h5"));
}

// Kind hill (the frozen-orbit validation model) through `perilune run`: seeded at the study's
// I = 84 deg frozen orbit, 30 days in the rotating Hill + 50x0 model keep the Jacobi integral
// to 1e-8 (the integrator's error at 1e-12) and w librating about 90 deg, with the run's mean elements where the reference's
// independent implementation averaged them (a 1861.48, e 0.0040, I 83.94, w 90.0; over three
// years there, 30 days here: 0.1 km, 0.0003, 0.02 deg and 1 deg).
TEST(MissionKind, HillKindFliesTheFrozenOrbit) {
  const fs::path dir = perilune::testing::temp_dir("hill");
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/lara-frozen-quick.toml";
  ASSERT_EQ(run_perilune({"run", preset, "--out", dir / "h.h5"}).exit_status, 0);
  const auto f = read_file(dir / "h.h5");
  EXPECT_EQ(f.contents.rows.at(0).stop_event, "max_days");
  EXPECT_LT(std::abs(f.get(0, "jacobi_error")), 1e-8);  // RKF7(8) at 1e-12: ~5e-9 in 30 days
  EXPECT_EQ(f.get(0, "argp_librating"), 1.0);
  EXPECT_NEAR(f.get(0, "mean_a_km"), 1861.48, 0.1);
  EXPECT_NEAR(f.get(0, "mean_e"), 0.0040, 3e-4);
  EXPECT_NEAR(f.get(0, "mean_i_deg"), 83.94, 0.02);
  EXPECT_NEAR(f.get(0, "mean_argp_deg"), 90.0, 1.0);
}

// Strategy deadband on a two-body Moon (point mass, no third bodies): started at periapsis
// 40 km (apoapsis 54 km, inside the band) with h_ref 50 km +- 5 km, the first apoapsis predicts a periapsis below the band and
// burns; the corrector's impulse equals vis-viva's (the exact two-body answer) to 1e-4 m/s
// and reaches 50 km to its 1 m tolerance; the mass drops by the rocket equation.
TEST(MissionKind, DeadbandBurnMatchesVisViva) {
  const fs::path dir = perilune::testing::temp_dir("deadband");
  const double R = 1737.4, ra = R + 54.0, a = R + 47.0;
  const fs::path c = write(dir, "d.toml", two_body_deadband_campaign("", "burn_isp_s = 300.0\n", ""));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "d.h5"}).exit_status, 0);
  const auto f = read_file(dir / "d.h5");
  ASSERT_EQ(f.get(0, "maneuver_count"), 1.0);
  const double mu = perilune::testing::lp165p().mu_km3s2, rt = R + 50.0;
  const double v_b = std::sqrt(mu * (2 / ra - 1 / a)), x = (std::sqrt(2 * mu * rt / (ra * (ra + rt))) - v_b) * 1e3;
  const std::size_t o = f.schema.offset("maneuver_dv_mps");
  EXPECT_NEAR(f.contents.rows[0].values[o], x, 1e-4);
  EXPECT_NEAR(f.contents.rows[0].values[f.schema.offset("maneuver_altitude_km")], 50.0, 1e-3);
  EXPECT_EQ(f.contents.rows[0].values[f.schema.offset("maneuver_apsis")], 1.0);
  EXPECT_NEAR(f.get(0, "fuel_used_kg"), 100.0 * (1 - std::exp(-x / (300.0 * 9.80665))), 1e-9);
  // The maneuver log: one row per burn, the UTC epoch to the millisecond.
  const auto tables = io::read_tables(dir / "d.h5");
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].first, "maneuvers");
  for (const auto& col : tables[0].second)
    if (col.name == "epoch_utc") {
      ASSERT_EQ(col.strings.size(), 1u);
      EXPECT_EQ(col.strings[0].size(), std::string("2030-01-01T00:00:00.000Z").size()) << col.strings[0];
    }
}

// SRP and the solid tide switched on in a campaign: each moves a 50 km polar orbit by more
// than a metre in a quarter day and by less than twice a t^2 (a its largest acceleration:
// 9.1e-6 m/s^2 for A/m = 2 m^2/kg, 100 times the study's so that the float32 trajectory
// resolves it; 3 k2 GM_E R^5 / (r_E^3 r^4) for the tide), and the file
// records what was flown.
TEST(MissionKind, SrpAndSolidTideMoveTheOrbitByTheirSize) {
  const fs::path dir = perilune::testing::temp_dir("srp_tide");
  const std::string common =
      "[campaign]\nmax_days = 0.25\n[epoch]\nutc = \"2025-01-01T00:00:00\"\n[orbit]\na_km = 1788.0\ne = 0.0\ni_deg = 90.0\n"
      "[gravity]\ndegree = 2\n[integrator]\ntolerance = 1e-13\nerror_control = \"relative_state\"\nabsolute_tolerance = 1e-13\n"
      "initial_step_s = 60.0\nmax_step_s = 600.0\n[output]\ntrajectory_step_min = 360.0\ntrajectory = [\"x_km\", \"y_km\", \"z_km\"]\n";
  const double t = 0.25 * 86400.0;
  struct Case {
    const char* name;
    std::string extra;
    double accel_mps2;
  };
  const double R = 1738.0, r = 1788.0, rE = 356000.0, k2 = 0.024116;
  const double tide = 3 * k2 * models::constants::kMuEarth * std::pow(R, 5) / (std::pow(rE, 3) * std::pow(r, 4)) * 1e3;
  for (const Case& k : {Case{"srp", "[perturbations]\nsrp = true\n[grid]\n\"spacecraft.area_m2\" = [0.0, 200.0]\n", 9.2e-6},
                        Case{"tide", "[perturbations]\nsolid_tide = true\n[grid]\n\"perturbations.love_k2\" = [0.0, 0.024116]\n", tide}}) {
    const fs::path c = write(dir, std::string(k.name) + ".toml", common + k.extra);
    ASSERT_EQ(run_perilune({"run", c, "--out", dir / (std::string(k.name) + ".h5")}).exit_status, 0) << k.name;
    const auto f = read_file(dir / (std::string(k.name) + ".h5"));
    const auto& a = f.contents.rows[0].trajectory;
    const auto& b = f.contents.rows[1].trajectory;
    const std::size_t last = a[0].size() - 1;
    double d2 = 0;
    for (int v = 0; v < 3; ++v) d2 += std::pow((static_cast<double>(a[v][last]) - b[v][last]) * 1e3, 2);
    const double moved = std::sqrt(d2);
    EXPECT_GT(moved, 1.0) << k.name;
    EXPECT_LT(moved, 2.0 * k.accel_mps2 * t * t) << k.name;
    EXPECT_NE(f.contents.attrs.strings.at(k.name == std::string("srp") ? "srp" : "solid_tide"), "off");
    EXPECT_EQ(f.contents.attrs.strings.at("integrator_error_control"), "relative_state");
  }
}

// frozen_correction = "averaged": the flown orbit's osculating e-vector, averaged over the month
// from the results file's own trajectory, sits on the theory's frozen point (within 2e-5; the
// trajectory's 10-minute sampling against the corrector's 60 s grid), where the default (mean
// elements flown as osculating) misses it by more than 1e-3 at a = 1861 km, i = 84 deg.
TEST(MissionKind, FrozenAveragingCorrectionPutsTheMeanOnTheFrozenPoint) {
  const fs::path dir = perilune::testing::temp_dir("frozen_avg");
  const std::string base =
      "[campaign]\nmax_days = 30.0\n[orbit]\na_km = 1861.0\ni_deg = 84.0\nfrozen = true\nfrozen_model = \"LP150Q-zonals50.cof\"\n"
      "[gravity]\nmodel = \"LP165P\"\ndegree = 20\n[integrator]\ntolerance = 1e-10\n"
      "[output]\ntrajectory_step_min = 10.0\ntrajectory = [\"e\", \"argp_deg\"]\n";
  auto mean_evector = [&](const std::string& name, const std::string& extra) {
    std::string text = base;
    text.insert(text.find("[gravity]"), extra);
    const fs::path c = write(dir, name + ".toml", text);
    EXPECT_EQ(run_perilune({"run", c, "--out", dir / (name + ".h5")}).exit_status, 0);
    const auto f = read_file(dir / (name + ".h5"));
    const auto& tr = f.contents.rows.at(0).trajectory;
    double sx = 0, sy = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < tr[0].size(); ++k) {
      if (!std::isfinite(tr[0][k])) continue;
      sx += tr[0][k] * std::cos(tr[1][k] * M_PI / 180.0);
      sy += tr[0][k] * std::sin(tr[1][k] * M_PI / 180.0);
      ++n;
    }
    return std::pair{sx / static_cast<double>(n), sy / static_cast<double>(n)};
  };
  const double e_frozen = 0.00357689;  // the theory at (1861 km, 84 deg), argp 90 (docs/frozen-orbits.md)
  const auto corrected = mean_evector("corrected", "frozen_correction = \"averaged\"\n");
  EXPECT_NEAR(corrected.first, 0.0, 2e-5);
  EXPECT_NEAR(corrected.second, e_frozen, 2e-5);
  const auto plain = mean_evector("plain", "");
  EXPECT_GT(std::hypot(plain.first, plain.second - e_frozen), 1e-3);
}

// Burn execution errors: per-maneuver draws with the configured spread (64 burns of 5 %: the
// sample standard deviation of delivered / planned - 1 within 0.035-0.065, the 99.9 % range of
// a chi distribution with 63 degrees of freedom), the reached altitude off the target, and the
// draws the same on 1 and 2 threads.
TEST(MissionKind, DeadbandBurnErrorsHaveTheirSpreadAndDoNotDependOnThreads) {
  const fs::path dir = perilune::testing::temp_dir("deadband_errors");
  const fs::path c = write(dir, "e.toml", two_body_deadband_campaign("seed = 11\n", "burn_magnitude_sigma = 0.05\nburn_pointing_sigma_deg = 2.0\n",
                                                                       "[dispersion]\nsamples_per_point = 64\n\"orbit.raan_deg\" = { uniform = [0.0, 1e-9] }\n"));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "e1.h5", "--threads", "1"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "e2.h5", "--threads", "2"}).exit_status, 0);
  const auto f1 = read_file(dir / "e1.h5"), f2 = read_file(dir / "e2.h5");
  const std::size_t od = f1.schema.offset("maneuver_dv_mps"), op = f1.schema.offset("maneuver_planned_dv_mps");
  const std::size_t oh = f1.schema.offset("maneuver_altitude_km");
  double s = 0, s2 = 0, off = 0;
  int n = 0;
  for (std::size_t k = 0; k < f1.contents.rows.size(); ++k) {
    const auto& r = f1.contents.rows[k].values;
    ASSERT_EQ(f1.get(k, "maneuver_count"), 1.0) << k;
    EXPECT_TRUE(same_value(r[od], f2.contents.rows[k].values[od])) << k;
    const double x = r[od] / r[op] - 1.0;
    s += x, s2 += x * x, ++n;
    off = std::max(off, std::abs(r[oh] - 50.0));
  }
  const double sd = std::sqrt((s2 - s * s / n) / (n - 1));
  EXPECT_GT(sd, 0.035);
  EXPECT_LT(sd, 0.065);
  EXPECT_GT(off, 0.1);  // a 5 % error on a ~1 m/s burn misses the target by ~100s of metres
}

// The readings of the deadband trigger and goal on the same two-body orbit
// (periapsis 40 km, apoapsis 54 km, started at periapsis, band 45-55 km), where every reading
// has an exact answer: "predicted" burns at the first apoapsis (half a period), "reached"
// at the second (the first located periapsis, 40 km, schedules it: one and a half periods);
// prediction "mean" equals the osculating one on a Kepler orbit (a and e constant), to the
// corrector's tolerance; goal_offset_km = -5 targets the crossed edge (45 km) with vis-viva's
// impulse for it. The file records the trigger and prediction.
TEST(MissionKind, DeadbandTriggerPredictionAndGoalReadings) {
  const fs::path dir = perilune::testing::temp_dir("deadband_readings");
  const double R = 1737.4, rp = R + 40.0, ra = R + 54.0, a = 0.5 * (rp + ra);
  const double mu = perilune::testing::lp165p().mu_km3s2;
  const double period_days = 2 * M_PI * std::sqrt(a * a * a / mu) / 86400.0;
  const double v_b = std::sqrt(mu * (2 / ra - 1 / a));
  auto vis_viva = [&](double h) {
    const double rt = R + h;
    return (std::sqrt(2 * mu * rt / (ra * (ra + rt))) - v_b) * 1e3;
  };
  struct Reading {
    std::string name, control;
    double first_burn_periods, goal_km;
  };
  for (const Reading& k : {Reading{"predicted", "", 0.5, 50.0}, Reading{"reached", "trigger = \"reached\"\n", 1.5, 50.0},
                           Reading{"mean", "prediction = \"mean\"\n", 0.5, 50.0},
                           Reading{"edge", "goal_offset_km = -5.0\n", 0.5, 45.0}}) {
    std::string text = two_body_deadband_campaign("", k.control, "");
    text.replace(text.find("max_days = 0.06"), 15, "max_days = 0.13");  // 1.68 periods
    const fs::path c = write(dir, k.name + ".toml", text);
    ASSERT_EQ(run_perilune({"run", c, "--out", dir / (k.name + ".h5")}).exit_status, 0) << k.name;
    const auto f = read_file(dir / (k.name + ".h5"));
    ASSERT_EQ(f.get(0, "maneuver_count"), 1.0) << k.name;
    EXPECT_NEAR(f.get(0, "first_maneuver_days"), k.first_burn_periods * period_days, 1e-6) << k.name;
    EXPECT_NEAR(f.contents.rows[0].values[f.schema.offset("maneuver_dv_mps")], vis_viva(k.goal_km), 1e-4) << k.name;
    EXPECT_NEAR(f.contents.rows[0].values[f.schema.offset("maneuver_altitude_km")], k.goal_km, 1e-3) << k.name;
    EXPECT_EQ(f.contents.attrs.strings.at("control_trigger"), k.name == "reached" ? "reached" : "predicted");
    EXPECT_EQ(f.contents.attrs.strings.at("control_prediction"), k.name == "mean" ? "mean" : "osculating");
  }
  // Bad readings are refused with the key and what would be valid.
  for (const auto& [control, key] : std::vector<std::pair<std::string, std::string>>{
           {"trigger = \"stop\"\n", "control.trigger"}, {"prediction = \"brouwer\"\n", "control.prediction"},
           {"goal_offset_km = 6.0\n", "control.goal_offset_km"}}) {
    const fs::path c = write(dir, "bad.toml", two_body_deadband_campaign("", control, ""));
    const auto [status, err] = run_capturing("run " + c.string() + " --out " + (dir / "bad.h5").string());
    EXPECT_NE(status, 0) << control;
    EXPECT_NE(err.find(key), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "bad.h5")) << control;
  }
}
