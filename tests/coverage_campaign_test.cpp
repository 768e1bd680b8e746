// [coverage] through `perilune run` for kind lunar: the swath of a nadir camera over a flown
// deadband orbit (song2019-coverage-30km-quick) and the keys' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace perilune;

namespace {

std::string preset_text(const char* name) {
  std::ifstream in(perilune::testing::source_root() / "campaigns/presets" / name);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

// The covered fraction grows day by day and ends at the scalar; one pass direction sees about
// half of what both see while the strips do not yet overlap (3 days at 30 km: measured 0.498;
// the polar caps, where the strips of both directions overlap, and the cell raster move it by a
// few per cent, hence 0.45-0.6).
TEST(CoverageCampaign, SwathOfAFlownOrbitGrowsAndHalvesWithOneDirection) {
  const fs::path dir = perilune::testing::temp_dir("coverage-swath");
  const std::string text = preset_text("song2019-coverage-30km-quick.toml");
  std::ofstream(dir / "both.toml") << text;
  std::ofstream(dir / "up.toml") << replaced(text, "swath_passes = \"both\"", "swath_passes = \"ascending\"");
  ASSERT_EQ(perilune::testing::run_perilune({"run", dir / "both.toml", "--out", dir / "both.h5"}).exit_status, 0);
  ASSERT_EQ(perilune::testing::run_perilune({"run", dir / "up.toml", "--out", dir / "up.h5"}).exit_status, 0);
  const auto both = perilune::testing::read_file(dir / "both.h5"), up = perilune::testing::read_file(dir / "up.h5");
  const std::size_t off = both.schema.offset("swath_fraction"), n = both.schema.column("swath_fraction").width;
  ASSERT_EQ(n, 3u);  // days 1, 2, 3
  const auto& v = both.contents.rows[0].values;
  for (std::size_t k = 1; k < n; ++k) EXPECT_GT(v[off + k], v[off + k - 1]);
  EXPECT_DOUBLE_EQ(both.get(0, "swath_covered_fraction"), v[off + n - 1]);
  EXPECT_GT(v[off], 0.05);
  EXPECT_TRUE(std::isnan(both.get(0, "swath_days_to_99_percent")));  // 3 days are far from 99 %
  const double ratio = up.get(0, "swath_covered_fraction") / both.get(0, "swath_covered_fraction");
  EXPECT_GT(ratio, 0.45);
  EXPECT_LT(ratio, 0.6);
}

// Bad [coverage] input names the key: a constellation on a flown orbit, a section asking for
// nothing, an unknown pass direction, a station without a latitude.
TEST(CoverageCampaign, BadKeysAreNamed) {
  auto error_of = [](const std::string& coverage) {
    try {
      kinds::parse_campaign("[gravity]\ndegree = 8\n[coverage]\n" + coverage, "cov.toml");
    } catch (const campaigns::CampaignError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("swath = true\nsatellites = 3\n").find("coverage.satellites"), std::string::npos);
  EXPECT_NE(error_of("mask_deg = 5.0\n").find("asks for nothing"), std::string::npos);
  EXPECT_NE(error_of("swath = true\nswath_passes = \"up\"\n").find("coverage.swath_passes"), std::string::npos);
  EXPECT_NE(error_of("stations = [{ name = \"a\", lon_deg = 1.0 }]\n").find("lat_deg"), std::string::npos);
  EXPECT_NE(error_of("swath = true\nhalf_cone_deg = 95.0\n").find("coverage.half_cone_deg"), std::string::npos);
  EXPECT_NE(error_of("grid_deg = 7.0\n").find("coverage.grid_deg"), std::string::npos);
}
