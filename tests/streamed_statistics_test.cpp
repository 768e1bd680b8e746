// /statistics and /sensitivity are computed from rows read back in blocks (campaigns/
// row_source.hpp), so memory does not grow with the sample count. They must equal, bit for bit,
// the same estimators over every row in memory: checked on the quick Sobol' preset (a grid of
// two dispersed points, proportions, the Kaplan-Meier curve, Sobol' indices) for the file's
// own statistics (written by the run from the writer's blocks) and for blocks of 65,536, 7 and
// 1 samples read from the finished file (grid points split across blocks, and blocks across
// grid points).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>

#include "kinds/registry.hpp"
#include "campaigns/sensitivity.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/row_source.hpp"
#include "campaigns/statistics.hpp"
#include "io/results_file.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;
namespace fs = std::filesystem;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::vector<double> stored_statistic(const fs::path& file, const std::string& name, std::size_t n) {
  std::vector<double> v(n);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, ("statistics/" + name).c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  if (d >= 0) {
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
  }
  H5Fclose(f);
  return v;
}

}  // namespace

TEST(StreamedStatistics, EqualTheInMemoryOnesBitForBit) {
  const fs::path dir = perilune::testing::temp_dir("streamed-stats");
  const fs::path file = dir / "s.h5";
  const fs::path preset = perilune::testing::source_root() / "campaigns/presets/sensitivity-quick.toml";
  const int rc = perilune::testing::run_perilune({"run", preset, "--out", file, "--threads", "2"}).exit_status;
  ASSERT_TRUE(rc == 0 || rc == 3) << rc;
  const campaigns::Campaign c = kinds::campaign_of_file(io::read_root_attributes(file), file);
  const io::ResultSchema schema = c.kind->schema(c);
  const io::ResultsContents contents = io::read_results(file, schema, false);
  const auto in_memory = campaigns::compute_statistics(c, schema, contents.rows);
  ASSERT_GT(in_memory.size(), 10u);
  ASSERT_TRUE(in_memory.count("survival"));
  ASSERT_TRUE(in_memory.count("sensitivity/min_altitude_km/first_order"));

  const io::ResultsReader reader(file, schema);
  const campaigns::FileRowSource source(reader, schema);
  for (std::size_t block : {campaigns::kRowBlock, std::size_t{7}, std::size_t{1}}) {
    const auto streamed = campaigns::compute_statistics(c, schema, source, block);
    ASSERT_EQ(streamed.size(), in_memory.size());
    for (const auto& [name, v] : in_memory) EXPECT_TRUE(same_bits(streamed.at(name), v)) << name << ", blocks of " << block;
  }
  const campaigns::SensitivityContents sens = campaigns::read_sensitivity(file);
  for (const auto& [name, v] : in_memory) {
    if (name.rfind("sensitivity/", 0) == 0) {
      EXPECT_TRUE(same_bits(sens.values.at(name.substr(12)), v)) << name << " as stored by the run";
    } else {
      EXPECT_TRUE(same_bits(stored_statistic(file, name, v.size()), v)) << name << " as stored by the run";
    }
  }
  fs::remove_all(dir);
}
