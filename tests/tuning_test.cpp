// Weight tuning on a cheap configuration (degree 8, 1.5-day horizon): never worse than the
// starting point on its own objective, reproducible from the seed, and recorded in the file.
#include <gtest/gtest.h>

#include <fstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/tuned_campaign.hpp"
#include "kinds/lunar/tuning.hpp"
#include "io/results_file.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;

namespace {

const char* kCheap = R"([campaign]
name = "tune-cheap"
seed = 3
max_days = 3.0
[orbit]
a_km = 1788.0
e = 0.0005
i_deg = 27.0
raan_deg = 240.0
[gravity]
degree = 8
[control]
law = "liu2022"
weights = "optimize"
[tuning]
horizon_days = 1.5
budget = 16
[output]
trajectory_step_min = 0.0
)";

}  // namespace

TEST(Tuning, NeverWorseThanStartAndReproducible) {
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(kCheap, "cheap.toml");
  const lunar::LunarModels m(c, io::DataPath());
  const auto a = lunar::tune_sample(c, m, 0, 2);
  ASSERT_GE(a.history.size(), 12u);
  EXPECT_LE(a.history.size(), 16u);  // the budget
  // The first evaluation is the default weights (x = 0).
  EXPECT_EQ(a.history[0][0], 0.0);
  EXPECT_DOUBLE_EQ(a.default_objective, a.history[0][3]);
  EXPECT_LE(a.best_objective, a.default_objective);
  const auto b = lunar::tune_sample(c, m, 0, 1);  // other thread count, same seed
  EXPECT_EQ(a.best_weights, b.best_weights);
  EXPECT_EQ(a.best_objective, b.best_objective);
}

TEST(Tuning, RunWithOptimizeRecordsTunedWeightsAndHistory) {
  const auto dir = perilune::testing::temp_dir("tune");
  std::ofstream(dir / "c.toml") << kCheap;
  ASSERT_EQ(perilune::testing::run_perilune({"run", dir / "c.toml", "--out", dir / "t.h5"}).exit_status, 0);
  const auto rows = perilune::testing::read_file(dir / "t.h5");
  ASSERT_EQ(rows.finals().size(), 1u);
  bool horizon_recorded = false;  // /tuning/horizon_days: the campaign's fixed 1.5 days
  for (const auto& d : rows.contents.fixed)
    if (d.group == "tuning" && d.name == "horizon_days") horizon_recorded = d.values == std::vector<double>{1.5};
  EXPECT_TRUE(horizon_recorded);
  ASSERT_EQ(perilune::testing::run_perilune({"tune", dir / "c.toml", "--out", dir / "tuned.toml"}).exit_status, 0);
  const lunar::LunarCampaign tuned = lunar::load_lunar_campaign(dir / "tuned.toml");
  ASSERT_TRUE(tuned.settings().weights_given);
  EXPECT_FALSE(tuned.settings().tuning.enabled);
  // The run's weights are the ones `perilune tune` writes.
  const lunar::LunarInputs w = lunar::lunar_inputs(tuned.base);
  const std::size_t cw = rows.schema.offset("control_weights");
  EXPECT_NEAR(rows.contents.rows[0].values[cw], w.weight_a, 1e-9 * w.weight_a);
  EXPECT_NEAR(rows.contents.rows[0].values[cw + 2], w.weight_i, 1e-9 * w.weight_i);
}

// perilune tune's rewrite (kinds/lunar/tuned_campaign.hpp): the weights' value replaced where
// toml++ located it and the [tuning] section's lines removed, comments and everything else
// kept byte for byte; the result parses with the weights given.
TEST(Tuning, TunedCampaignKeepsTheUsersText) {
  const std::string text =
      "# my campaign\n[campaign]\nmax_days = 1.0\n\n[control]\nlaw = \"liu2022\"\nweights = \"optimize\"   # tuned below\n\n"
      "[tuning]\nbudget = 8  # cheap\n\n[output]\ntrajectory_step_min = 0\n";
  const std::string out = lunar::campaign_with_weights(text, "c.toml", {0.5, 2.0, 300.0});
  EXPECT_EQ(out,
            "# my campaign\n[campaign]\nmax_days = 1.0\n\n[control]\nlaw = \"liu2022\"\nweights = { a = 0.5, e = 2, i = 300 }   # tuned below\n\n"
            "[output]\ntrajectory_step_min = 0\n");
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(out, "tuned.toml");
  EXPECT_TRUE(c.settings().weights_given);
  EXPECT_DOUBLE_EQ(lunar::lunar_inputs(c.base).weight_i, 300.0);
  // [tuning] last in the file: removed to the end.
  EXPECT_EQ(lunar::campaign_with_weights("[control]\nweights = \"optimize\"\n[tuning]\nbudget = 8\n", "c.toml", {1, 2, 3}),
            "[control]\nweights = { a = 1, e = 2, i = 3 }\n");
  EXPECT_THROW(lunar::campaign_with_weights("[control]\nlaw = \"liu2022\"\n", "c.toml", {1, 2, 3}), campaigns::CampaignError);
}
