// End to end through the command line: a small campaign runs, the file it writes has the
// contract's layout (checked from Python by h5py, pandas and xarray, run by CTest), an
// existing output is refused, and bad campaigns exit with status 2 writing nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "io/results_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(PERILUNE_BINARY) + " " + args + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

const char* kSmall = R"([campaign]
name = "small"
max_days = 0.5
[orbit]
a_km = 1788.0
e = 0.001
i_deg = 27.0
raan_deg = 240.0
[gravity]
degree = 8
[grid]
"orbit.i_deg" = [3.0, 27.0]
[output]
trajectory_step_min = 30.0
trajectory = ["altitude_km", "a_km", "e", "i_deg"]
)";

}  // namespace

TEST(ResultsFile, RunWritesContractLayoutAndRefusesToOverwrite) {
  const fs::path dir = perilune::testing::temp_dir("results");
  std::ofstream(dir / "small.toml") << kSmall;
  const fs::path out = dir / "small.h5";
  ASSERT_EQ(run("run " + (dir / "small.toml").string() + " --out " + out.string()), 0);
  const auto s = perilune::testing::read_file(out);
  ASSERT_EQ(s.contents.n_samples, 2u);
  EXPECT_EQ(s.contents.rows[0].status, perilune::io::SampleStatus::kMaxDuration);
  EXPECT_EQ(s.contents.rows[0].stop_event, "max_days");
  EXPECT_EQ(s.contents.attrs.get("kind"), "lunar");
  EXPECT_EQ(s.contents.attrs.get("format_version"), "2");
  EXPECT_DOUBLE_EQ(s.get(0, "lifetime_days"), 0.5);
  EXPECT_GT(s.get(0, "min_altitude_km"), 10.0);
  EXPECT_EQ(run("run " + (dir / "small.toml").string() + " --out " + out.string()), 2);
  EXPECT_EQ(run("run " + (dir / "small.toml").string() + " --out " + out.string() + " --overwrite"), 0);
  EXPECT_EQ(run("summary " + out.string()), 0);
}

TEST(ResultsFile, BadCampaignExitsTwoAndWritesNothing) {
  const fs::path dir = perilune::testing::temp_dir("badrun");
  std::ofstream(dir / "bad.toml") << "[orbit]\na_km = 100.0\n";
  EXPECT_EQ(run("run " + (dir / "bad.toml").string() + " --out " + (dir / "x.h5").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  EXPECT_EQ(run("validate " + (dir / "bad.toml").string()), 2);
  EXPECT_EQ(run("run"), 2);
  EXPECT_EQ(run("validate " + (perilune::testing::source_root() / "campaigns/presets/quickstart.toml").string()), 0);
}
