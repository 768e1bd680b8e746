// Named events: the expression language parsed against a kind's columns, errors with the
// file, line, key and position, evaluation on rows (NaN compares false), and the proportions
// /statistics holds for them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "campaigns/campaign.hpp"
#include "campaigns/event_expression.hpp"
#include "campaigns/statistics.hpp"
#include "test_support.hpp"

using namespace perilune;
using campaigns::EventError;
using campaigns::EventExpression;

namespace {

const campaigns::Campaign& liu2022() {
  static const campaigns::Campaign c = kinds::parse_campaign("[control]\nlaw = \"liu2022\"\n", "e.toml");
  return c;
}

io::SampleRow row_of(const io::ResultSchema& s, io::SampleStatus status, double lifetime, double fuel) {
  io::SampleRow r;
  r.status = status;
  r.values = s.blank_values();
  r.values[s.offset("lifetime_days")] = lifetime;
  r.values[s.offset("fuel_used_kg")] = fuel;
  return r;
}

std::size_t error_position(const std::string& text) {
  try {
    EventExpression(text, liu2022().kind->schema(liu2022()));
  } catch (const EventError& e) {
    return e.position();
  }
  return std::string::npos;
}

}  // namespace

TEST(Events, ExpressionsEvaluateOnRows) {
  const io::ResultSchema s = liu2022().kind->schema(liu2022());
  const EventExpression early("lifetime_days < 20", s);
  const EventExpression fuel_out("status == 'impact' and fuel_used_kg >= 9.99", s);
  const EventExpression either("not (lifetime_days >= 20) or (status != 'impact')", s);
  const io::SampleRow a = row_of(s, io::SampleStatus::kImpact, 12.0, 10.0), b = row_of(s, io::SampleStatus::kMaxDuration, 365.0, 3.0);
  EXPECT_TRUE(early(a));
  EXPECT_FALSE(early(b));
  EXPECT_TRUE(fuel_out(a));
  EXPECT_FALSE(fuel_out(b));
  EXPECT_TRUE(either(a));
  EXPECT_TRUE(either(b));
  // A comparison with NaN is false, != included.
  const io::SampleRow n = row_of(s, io::SampleStatus::kImpact, std::nan(""), 1.0);
  EXPECT_FALSE(early(n));
  EXPECT_FALSE(EventExpression("lifetime_days != 3", s)(n));
  EXPECT_TRUE(EventExpression("not lifetime_days < 20", s)(n));
}

TEST(Events, ErrorsSayWhereAndWhatIsValid) {
  EXPECT_EQ(error_position("lifetime_days <"), 15u);
  EXPECT_EQ(error_position("lifetime_dayz < 3"), 0u);
  EXPECT_EQ(error_position("lifetime_days < 3 and"), 21u);
  EXPECT_EQ(error_position("(lifetime_days < 3"), 18u);
  EXPECT_EQ(error_position("status == 'crashed'"), 10u);
  EXPECT_EQ(error_position("status < 'impact'"), 7u);
  EXPECT_EQ(error_position("lifetime_days = 3"), 14u);
  // In a campaign file: the file, line, key, the position and the valid columns.
  const std::string e = perilune::testing::campaign_error_of("[control]\nlaw = \"liu2022\"\n[events]\nearly = \"lifetime_dayz < 20\"\n");
  EXPECT_NE(e.find("bad.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("events.early"), std::string::npos) << e;
  EXPECT_NE(e.find("position 0"), std::string::npos) << e;
  EXPECT_NE(e.find("lifetime_days"), std::string::npos) << e;
  // An uncontrolled campaign has no fuel column to ask about.
  EXPECT_NE(perilune::testing::campaign_error_of("[events]\nf = \"fuel_used_kg > 1\"\n").find("not a result column"), std::string::npos);
  EXPECT_NE(perilune::testing::campaign_error_of("[events]\nimpacted = \"lifetime_days < 1\"\n").find("already"), std::string::npos);
  EXPECT_NE(perilune::testing::campaign_error_of("[events]\n\"1x\" = \"lifetime_days < 1\"\n").find("letters, digits"), std::string::npos);
}

TEST(Events, StatisticsHoldEachEventsProportionAndIntervals) {
  const campaigns::Campaign c = kinds::parse_campaign(
      "[control]\nlaw = \"liu2022\"\n[dispersion]\nsamples_per_point = 4\n\"orbit.i_deg\" = { uniform = [0.0, 1.0] }\n"
      "[events]\nearly = \"lifetime_days < 20\"\n",
      "e.toml");
  const io::ResultSchema s = c.kind->schema(c);
  std::vector<io::SampleRow> rows;
  const double lifetimes[] = {5.0, 30.0, 10.0, 40.0};
  for (std::size_t k = 0; k < 4; ++k) {
    rows.push_back(row_of(s, io::SampleStatus::kImpact, lifetimes[k], 1.0));
    rows.back().index = k;
  }
  const auto stats = campaigns::compute_statistics(c, s, rows);
  EXPECT_DOUBLE_EQ(stats.at("early")[0], 0.5);
  const campaigns::Interval cp = campaigns::clopper_pearson_interval(2, 4), w = campaigns::wilson_interval(2, 4);
  EXPECT_DOUBLE_EQ(stats.at("early_cp_low")[0], cp.low);
  EXPECT_DOUBLE_EQ(stats.at("early_cp_high")[0], cp.high);
  EXPECT_DOUBLE_EQ(stats.at("early_wilson_low")[0], w.low);
  EXPECT_DOUBLE_EQ(stats.at("early_wilson_high")[0], w.high);
}
