// The campaign engine: dispersions and their random streams, thread-count independence,
// crash safety (SIGKILL + resume, SIGINT), refusals, failures, sharding and bounded memory.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <set>
#include <thread>

#include "kinds/registry.hpp"
#include "campaigns/sensitivity.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/statistics.hpp"
#include "io/results_file.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;
using perilune::testing::run_perilune;
namespace fs = std::filesystem;

namespace {

std::string campaign_text(double max_days, int degree, const std::string& extra = "") {
  return "[campaign]\nname = \"engine\"\nseed = 99\nmax_days = " + std::to_string(max_days) +
         "\n[orbit]\na_km = 1788.0\ne = 0.001\nraan_deg = 240.0\n[gravity]\ndegree = " + std::to_string(degree) +
         "\n[control]\nlaw = \"liu2022\"\n[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 90.0, step = 10.0 }\n"
         "\"spacecraft.thrust_mN\" = [10.0, 20.0]\n[dispersion]\nsamples_per_point = 2\n\"orbit.a_km\" = { normal = 0.1 }\n"
         "[output]\ntrajectory_step_min = 120.0\n" + extra;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

// /inputs and /results equal (wall_seconds aside), trajectories too.
void expect_same_rows(const fs::path& a, const fs::path& b) {
  const auto fx = perilune::testing::read_file(a), fy = perilune::testing::read_file(b);
  const auto x = fx.finals(), y = fy.finals();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto &p = x[k], &q = y[k];
    ASSERT_EQ(p.index, q.index);
    EXPECT_EQ(p.status, q.status);
    EXPECT_EQ(p.stop_event, q.stop_event);
    EXPECT_EQ(p.message, q.message);
    ASSERT_EQ(p.values.size(), q.values.size());
    for (std::size_t v = 0; v < p.values.size(); ++v)
      EXPECT_TRUE(perilune::testing::same_value(p.values[v], q.values[v])) << "row " << k << " value " << v;
    ASSERT_EQ(p.trajectory.size(), q.trajectory.size());
    for (std::size_t v = 0; v < p.trajectory.size(); ++v)
      for (std::size_t t = 0; t < p.trajectory[v].size(); ++t) {
        const float u = p.trajectory[v][t], w = q.trajectory[v][t];
        ASSERT_TRUE(u == w || (std::isnan(u) && std::isnan(w))) << "row " << k;
      }
  }
  const auto &s = fx.contents.inputs, &t = fy.contents.inputs;
  ASSERT_EQ(s.size(), t.size());
  for (std::size_t c = 0; c < s.size(); ++c) EXPECT_TRUE(perilune::testing::same_values(s[c].values, t[c].values)) << s[c].name;
}

std::size_t final_rows(const fs::path& p) {
  try {
    return perilune::testing::read_file(p, false).finals().size();
  } catch (...) {
    return 0;
  }
}

}  // namespace

TEST(Dispersion, DrawsDependOnlyOnSeedKeyAndSample) {
  const std::string base = "[campaign]\nseed = 5\n[dispersion]\nsamples_per_point = 64\nsampler = \"random\"\n";
  const auto one = kinds::parse_campaign(base + "\"orbit.a_km\" = { normal = 0.1 }\n", "a.toml");
  const auto two = kinds::parse_campaign(
      base + "\"spacecraft.thrust_mN\" = { normal_pct = 2.0 }\n\"orbit.a_km\" = { normal = 0.1 }\n", "b.toml");
  ASSERT_EQ(one.sample_count(), 64u);
  double mean = 0;
  for (std::size_t k = 0; k < 64; ++k) {
    EXPECT_EQ(one.value(one.sample(k), "orbit.a_km"), two.value(two.sample(k), "orbit.a_km"));  // adding a dispersion changes nothing else
    mean += one.value(one.sample(k), "orbit.a_km") - 1788.0;
  }
  EXPECT_LT(std::abs(mean / 64), 4 * 0.1 / 8);  // 4 sigma of the mean
  const auto seed2 = kinds::parse_campaign("[campaign]\nseed = 6\n[dispersion]\nsamples_per_point = 64\n\"orbit.a_km\" = { normal = 0.1 }\n", "c.toml");
  EXPECT_NE(one.value(one.sample(0), "orbit.a_km"), seed2.value(seed2.sample(0), "orbit.a_km"));
}

TEST(Dispersion, LatinHypercubeAndSobolFillStrata) {
  for (const char* sampler : {"lhs", "sobol"}) {
    const auto c = kinds::parse_campaign(std::string("[dispersion]\nsamples_per_point = 32\nsampler = \"") + sampler +
                                                 "\"\n\"orbit.i_deg\" = { uniform = [0.0, 32.0] }\n",
                                             "s.toml");
    std::set<int> strata;
    for (std::size_t k = 0; k < 32; ++k) strata.insert(static_cast<int>(std::floor(c.value(c.sample(k), "orbit.i_deg"))));
    EXPECT_EQ(strata.size(), 32u) << sampler;  // one draw per stratum of width 1 deg
  }
}

TEST(Statistics, EstimatorsAgainstHandValues) {
  // Wilson 95% for 0/10: [0, 0.2775] (z = 1.96); for 5/10: [0.2366, 0.7634].
  const auto w0 = campaigns::wilson_interval(0, 10);
  EXPECT_NEAR(w0.high, 0.27754, 1e-4);
  const auto w5 = campaigns::wilson_interval(5, 10);
  EXPECT_NEAR(w5.low, 0.23659, 1e-4);
  EXPECT_NEAR(w5.high, 0.76341, 1e-4);
  // Kaplan-Meier: times 1, 2(censored), 3, 4 -> S = 3/4 after 1, 3/4 * 1/2 after 3, 0 after 4.
  const auto km = campaigns::kaplan_meier({1, 2, 3, 4}, {true, false, true, true}, {0.5, 1.5, 2.5, 3.5, 4.5});
  EXPECT_DOUBLE_EQ(km.survival[0], 1.0);
  EXPECT_DOUBLE_EQ(km.survival[1], 0.75);
  EXPECT_DOUBLE_EQ(km.survival[2], 0.75);
  EXPECT_DOUBLE_EQ(km.survival[3], 0.375);
  EXPECT_DOUBLE_EQ(km.survival[4], 0.0);
  const auto q = campaigns::quantile_interval({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.5);
  EXPECT_DOUBLE_EQ(q.estimate, 5.5);
  EXPECT_LE(q.low, 5.5);
  EXPECT_GE(q.high, 5.5);
}

TEST(CampaignEngine, OneAndTwoThreadsGiveIdenticalFiles) {
  const fs::path dir = perilune::testing::temp_dir("threads");
  const fs::path c = write(dir, "c.toml", campaign_text(0.5, 12));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t1.h5", "--threads", "1"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t2.h5", "--threads", "2"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "t2.h5");
}

TEST(CampaignEngine, KillThenResumeEqualsUninterrupted) {
  const fs::path dir = perilune::testing::temp_dir("kill");
  const fs::path c = write(dir, "c.toml", campaign_text(20.0, 30));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "full.h5"}).exit_status, 0);
  const pid_t pid = perilune::testing::spawn({"run", c, "--out", dir / "k.h5"});
  // Wait until some rows are final (a checkpoint has happened), then kill hard. The campaign
  // runs several checkpoint intervals (2 s) even on a fast, idle machine, so it cannot finish
  // before the kill.
  for (int i = 0; i < 400 && final_rows(dir / "k.h5") == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  kill(pid, SIGKILL);
  const auto killed = perilune::testing::wait_child(pid);
  const std::size_t before = final_rows(dir / "k.h5");
  RecordProperty("rows_final_at_kill", std::to_string(before));
  EXPECT_EQ(killed.exit_status, 128 + SIGKILL);
  EXPECT_GT(before, 0u);
  EXPECT_LT(before, 40u);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "k.h5", "--resume"}).exit_status, 0);
  expect_same_rows(dir / "full.h5", dir / "k.h5");
}

TEST(CampaignEngine, SigintStopsConsistentlyWith130AndResumes) {
  const fs::path dir = perilune::testing::temp_dir("sigint");
  const fs::path c = write(dir, "c.toml", campaign_text(20.0, 30));
  const pid_t pid = perilune::testing::spawn({"run", c, "--out", dir / "i.h5"});
  for (int i = 0; i < 400 && final_rows(dir / "i.h5") == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  kill(pid, SIGINT);
  EXPECT_EQ(perilune::testing::wait_child(pid).exit_status, 130);
  const auto s = perilune::testing::read_file(dir / "i.h5");  // a closed, consistent file
  EXPECT_EQ(s.contents.n_samples, 40u);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "i.h5", "--resume"}).exit_status, 0);
  EXPECT_EQ(final_rows(dir / "i.h5"), 40u);
}

TEST(CampaignEngine, RefusalsBeforeAnyWork) {
  const fs::path dir = perilune::testing::temp_dir("refuse");
  const fs::path c = write(dir, "c.toml", campaign_text(0.2, 4));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "r.h5"}).exit_status, 0);
  EXPECT_EQ(run_perilune({"run", c, "--out", dir / "r.h5"}).exit_status, 2);  // exists
  const fs::path other = write(dir, "o.toml", campaign_text(0.3, 4));
  EXPECT_EQ(run_perilune({"run", other, "--out", dir / "r.h5", "--resume"}).exit_status, 2);  // hash differs
  fs::create_directories(dir / "ro");
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (access((dir / "ro").c_str(), W_OK) != 0) {  // root can write anywhere; skip that check then
    EXPECT_EQ(run_perilune({"run", c, "--out", dir / "ro" / "x.h5"}).exit_status, 2);
  }
  // A second process on the same file while the first runs.
  const fs::path slow = write(dir, "slow.toml", campaign_text(20.0, 30));
  const pid_t pid = perilune::testing::spawn({"run", slow, "--out", dir / "busy.h5"});
  for (int i = 0; i < 400 && !fs::exists(dir / "busy.h5.lock"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(run_perilune({"run", slow, "--out", dir / "busy.h5", "--overwrite"}).exit_status, 2);
  kill(pid, SIGTERM);
  EXPECT_EQ(perilune::testing::wait_child(pid).exit_status, 130);
}

TEST(CampaignEngine, FailedSamplesAreRecordedAndExitIs3) {
  const fs::path dir = perilune::testing::temp_dir("fail");
  const fs::path c = write(dir, "c.toml",
                           "[campaign]\nmax_days = 1.0\n[gravity]\ndegree = 4\n[integrator]\nmax_steps = 50\n"
                           "[grid]\n\"orbit.i_deg\" = [10.0, 20.0]\n");
  EXPECT_EQ(run_perilune({"run", c, "--out", dir / "f.h5"}).exit_status, 3);
  const auto s = perilune::testing::read_file(dir / "f.h5");
  ASSERT_EQ(s.contents.n_samples, 2u);
  EXPECT_EQ(s.contents.rows[0].status, io::SampleStatus::kFailed);
  EXPECT_EQ(s.contents.rows[0].stop_event, "failed");
  EXPECT_NE(s.contents.rows[0].message.find("step limit"), std::string::npos) << s.contents.rows[0].message;
}

TEST(CampaignEngine, ShardsMergeIntoTheUnshardedFile) {
  const fs::path dir = perilune::testing::temp_dir("shard");
  const fs::path c = write(dir, "c.toml", campaign_text(0.5, 8));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "all.h5"}).exit_status, 0);
  for (const char* k : {"1", "2", "3"}) {
    std::string file = "s", shard = k;
    file += k;
    file += ".h5";
    shard += "/3";
    ASSERT_EQ(run_perilune({"run", c, "--out", dir / file, "--shard", shard}).exit_status, 0);
  }
  const std::size_t n1 = final_rows(dir / "s1.h5"), n2 = final_rows(dir / "s2.h5"), n3 = final_rows(dir / "s3.h5");
  EXPECT_EQ(n1 + n2 + n3, 40u);
  EXPECT_GE(std::min({n1, n2, n3}), 12u);  // cost-balanced
  ASSERT_EQ(run_perilune({"merge", dir / "m.h5", dir / "s1.h5", dir / "s2.h5", dir / "s3.h5"}).exit_status, 0);
  expect_same_rows(dir / "all.h5", dir / "m.h5");
}

// 20,000 tiny samples: memory must not grow with the sample count beyond the input tables
// (about 30 numeric inputs x 8 bytes x 20,000 = 5 MB, plus the per-row scalars for statistics).
TEST(CampaignEngine, TwentyThousandSamplesStayInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "a sanitizer's shadow memory (and AddressSanitizer's quarantine) make RSS meaningless here";
#endif
  const fs::path dir = perilune::testing::temp_dir("rss");
  const fs::path c = write(dir, "c.toml",
                           "[campaign]\nmax_days = 0.002\n[gravity]\ndegree = 2\n[perturbations]\nearth = false\nsun = false\n"
                           "[grid]\n\"orbit.i_deg\" = { start = 0.0, stop = 99.5, step = 0.5 }\n"
                           "\"orbit.raan_deg\" = { start = 0.0, stop = 99.0, step = 1.0 }\n[output]\ntrajectory_step_min = 0.0\n");
  const auto r = run_perilune({"run", c, "--out", dir / "big.h5", "--progress", "none"});
  ASSERT_EQ(r.exit_status, 0);
  RecordProperty("peak_rss_mb", std::to_string(r.max_rss_kb / 1024.0));
  EXPECT_EQ(perilune::testing::read_file(dir / "big.h5", false).contents.n_samples, 20000u);
  EXPECT_LT(r.max_rss_kb, 200 * 1024);
}

// A Sobol' sensitivity campaign keeps the engine's guarantees: 1 and 2 threads, three shards
// merged, and a half-flown file resumed give the same rows and the same /sensitivity.
TEST(CampaignEngine, SensitivityCampaignIsIdenticalAcrossThreadsShardsAndResume) {
  const fs::path dir = perilune::testing::temp_dir("sobol");
  const fs::path c = write(dir, "c.toml",
                           "[campaign]\nname = \"sobol\"\nseed = 5\nmax_days = 0.3\n[orbit]\na_km = 1788.0\ne = 0.001\n"
                           "[gravity]\ndegree = 8\n[control]\nlaw = \"liu2022\"\n[grid]\n\"orbit.i_deg\" = [0.0, 45.0]\n"
                           "[dispersion]\nsamples_per_point = 16\n\"orbit.a_km\" = { normal = 2.0 }\n\"orbit.e\" = { uniform = [0.0, 0.002] }\n"
                           "\"spacecraft.thrust_mN\" = { normal_pct = 5.0 }\n[statistics]\nsensitivity = \"sobol\"\n"
                           "sensitivity_columns = [\"min_altitude_km\", \"max_altitude_km\"]\n[output]\ntrajectory_step_min = 0.0\n");
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t1.h5", "--threads", "1"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t2.h5", "--threads", "2"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "t2.h5");
  const campaigns::SensitivityContents s1 = campaigns::read_sensitivity(dir / "t1.h5");
  ASSERT_EQ(s1.inputs, (std::vector<std::string>{"orbit.a_km", "orbit.e", "spacecraft.thrust_mN"}));
  ASSERT_EQ(s1.columns, (std::vector<std::string>{"max_altitude_km", "min_altitude_km"}));
  const std::vector<double>& st = s1.values.at("min_altitude_km/total_order");
  ASSERT_EQ(st.size(), 6u);  // [2 inclinations, 3 inputs]
  // r_p = a (1 - e): the 2 km sigma of a against a e (sd 1 km) and a thrust that barely acts.
  for (int g = 0; g < 2; ++g) {
    EXPECT_GT(st[3 * g], st[3 * g + 1]) << g;
    EXPECT_LT(st[3 * g + 2], 0.1) << g;
  }
  EXPECT_EQ(s1.values.at("min_altitude_km/rows_used"), (std::vector<double>{16.0, 16.0}));
  auto same = [](const campaigns::SensitivityContents& a, const campaigns::SensitivityContents& b) {
    ASSERT_EQ(a.values.size(), b.values.size());
    for (const auto& [k, v] : a.values) {
      ASSERT_EQ(v.size(), b.values.at(k).size()) << k;
      for (std::size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(perilune::testing::same_value(v[i], b.values.at(k)[i])) << k << " " << i;
    }
  };
  same(s1, campaigns::read_sensitivity(dir / "t2.h5"));
  for (const char* k : {"1", "2", "3"})
    ASSERT_EQ(run_perilune({"run", c, "--out", dir / (std::string("s") + k + ".h5"), "--shard", std::string(k) + "/3"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"merge", dir / "m.h5", dir / "s1.h5", dir / "s2.h5", dir / "s3.h5"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "m.h5");
  same(s1, campaigns::read_sensitivity(dir / "m.h5"));
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "s1.h5", "--resume"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "s1.h5");
  same(s1, campaigns::read_sensitivity(dir / "s1.h5"));
}

// Grid refinement: candidates fly exactly where their two neighbours along the refined axis
// disagree (class or > threshold relative difference), the rest are skipped; 1 and 2 threads,
// two shards merged then resumed (the resume flies the levels) give the same file.
TEST(CampaignEngine, GridRefinementFliesWhereNeighboursDisagree) {
  const fs::path dir = perilune::testing::temp_dir("refine");
  const fs::path c = write(dir, "c.toml",
                           "[campaign]\nname = \"refine\"\nmax_days = 20.0\n[orbit]\na_km = 1758.0\ne = 0.001\n"
                           "[gravity]\ndegree = 12\n[control]\nlaw = \"none\"\n[grid]\n"
                           "\"orbit.i_deg\" = { start = 0.0, stop = 90.0, step = 15.0 }\n\"orbit.raan_deg\" = [0.0, 90.0]\n"
                           "refine = { value = \"lifetime_days\", levels = 2, threshold = 0.2, axes = [\"orbit.i_deg\"] }\n"
                           "[output]\ntrajectory_step_min = 0.0\n");
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t1.h5", "--threads", "1"}).exit_status, 0);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "t2.h5", "--threads", "2"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "t2.h5");
  const auto f = perilune::testing::read_file(dir / "t1.h5", false);
  // 7 x 2 base points; candidates at 7.5, 22.5, ... (level 1: 12) and 3.75, 11.25, ... (level 2: 24).
  ASSERT_EQ(f.contents.n_samples, 14u + 12u + 24u);
  const auto& inc = f.input("orbit_i_deg").values;
  const auto& raan = f.input("orbit_raan_deg").values;
  const auto& level = f.input("refine_level").values;
  auto find = [&](double i, double r) {
    for (std::size_t k = 0; k < inc.size(); ++k)
      if (std::abs(inc[k] - i) < 1e-9 && raan[k] == r) return k;
    return inc.size();
  };
  std::size_t flown = 0, skipped = 0;
  for (std::size_t k = 14; k < inc.size(); ++k) {
    const double h = level[k] == 1 ? 7.5 : 3.75;
    const std::size_t lo = find(inc[k] - h, raan[k]), hi = find(inc[k] + h, raan[k]);
    ASSERT_LT(lo, inc.size());
    ASSERT_LT(hi, inc.size());
    const auto &p = f.contents.rows[lo], &q = f.contents.rows[hi];
    const bool both = p.status != io::SampleStatus::kSkipped && q.status != io::SampleStatus::kSkipped;
    const double u = f.get(lo, "lifetime_days"), v = f.get(hi, "lifetime_days");
    const bool differ = both && (p.status != q.status || std::abs(u - v) > 0.2 * std::max(u, v));
    EXPECT_EQ(f.contents.rows[k].status != io::SampleStatus::kSkipped, differ) << "i " << inc[k] << " raan " << raan[k];
    (differ ? flown : skipped)++;
  }
  EXPECT_GT(flown, 0u);
  EXPECT_GT(skipped, 0u);
  for (const char* k : {"1", "2"})
    ASSERT_EQ(run_perilune({"run", c, "--out", dir / (std::string("s") + k + ".h5"), "--shard", std::string(k) + "/2"}).exit_status, 0);
  run_perilune({"merge", dir / "m.h5", dir / "s1.h5", dir / "s2.h5"});  // candidates still pending
  EXPECT_EQ(final_rows(dir / "m.h5"), 14u);
  ASSERT_EQ(run_perilune({"run", c, "--out", dir / "m.h5", "--resume"}).exit_status, 0);
  expect_same_rows(dir / "t1.h5", dir / "m.h5");
}
