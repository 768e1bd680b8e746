// Sobol' sensitivity ([statistics] sensitivity = "sobol"): the Saltelli design's structure, and
// the Ishigami function's analytic indices through the whole campaign path (parser, design,
// runner, writer, /sensitivity), with a test kind registered like the built-in ones.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_parser.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/sensitivity.hpp"
#include "engine/random_streams.hpp"
#include "test_support.hpp"

using namespace perilune;
namespace fs = std::filesystem;

namespace {

// Kind "ishigami": y = sin x1 + a sin^2 x2 + b x3^4 sin x1 (Ishigami & Homma 1990), a = 7,
// b = 0.1, inputs [x] x1, x2, x3.
class IshigamiKind final : public campaigns::MissionKind {
 public:
  std::string name() const override { return "ishigami"; }
  const std::vector<campaigns::NumericKey>& keys() const override {
    static const std::vector<campaigns::NumericKey> k = {
        {campaigns::kHorizonKey, "day", 1.0}, {"x.x1", "1", 0.0}, {"x.x2", "1", 0.0}, {"x.x3", "1", 0.0}};
    return k;
  }
  std::vector<std::string> sections() const override { return {"x"}; }
  void parse(const toml::table& root, campaigns::CampaignParser& p, campaigns::Scenario& base) override {
    if (const toml::node* t = root.get("x")) p.read_numerics(p.table(*t, "x"), "x", {"x1", "x2", "x3"}, base);
  }
  void check(const campaigns::Scenario&, const campaigns::CampaignParser&) const override {}
  io::ResultSchema schema(const campaigns::Campaign&) const override {
    io::ResultSchema s;
    s.columns.push_back(io::make_column("y", io::ColumnType::kFloat64, "1", "the Ishigami function", NAN, true));
    return s;
  }
  std::vector<std::string> default_trajectory() const override { return {}; }
  campaigns::StatisticsSpec statistics() const override {
    campaigns::StatisticsSpec s;
    s.metrics = {"y"};
    return s;
  }
  double relative_cost(const campaigns::Campaign&, const campaigns::Scenario&) const override { return 1.0; }
  double core_seconds(const campaigns::Campaign&, const campaigns::Scenario&) const override { return 1e-6; }
  std::unique_ptr<campaigns::KindModels> build_models(const campaigns::Campaign&, const io::DataPath&, bool) const override {
    return std::make_unique<campaigns::KindModels>();
  }
  io::SampleRow fly(const campaigns::Campaign& c, const campaigns::KindModels&, const campaigns::Scenario& s,
                    std::size_t index, const std::atomic<bool>*, bool) const override {
    io::SampleRow r;
    r.index = index;
    r.status = io::SampleStatus::kMaxDuration;
    const double x1 = s[1], x2 = s[2], x3 = s[3];
    r.values = {std::sin(x1) + 7.0 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1)};
    (void)c;
    return r;
  }
};

const bool kRegistered = (kinds::registry().add("ishigami", [] { return std::make_unique<IshigamiKind>(); }), true);

// Analytic indices (Sobol' & Levitan 1999; Saltelli et al. 2010, sec. 4): a = 7, b = 0.1.
struct Truth {
  double S[3], ST[3];
};
Truth ishigami_truth() {
  const double a = 7.0, b = 0.1, pi4 = std::pow(M_PI, 4), pi8 = pi4 * pi4;
  const double V1 = 0.5 * std::pow(1.0 + b * pi4 / 5.0, 2), V2 = a * a / 8.0, V13 = 8.0 * b * b * pi8 / 225.0;
  const double V = V1 + V2 + V13;
  return {{V1 / V, V2 / V, 0.0}, {(V1 + V13) / V, V2 / V, V13 / V}};
}

std::string ishigami_campaign(const std::string& sampler, int n) {
  std::ostringstream o;
  o << "[campaign]\nkind = \"ishigami\"\nseed = 7\n[dispersion]\nsamples_per_point = " << n << "\nsampler = \"" << sampler
    << "\"\n\"x.x1\" = { uniform = [-3.141592653589793, 3.141592653589793] }\n"
       "\"x.x2\" = { uniform = [-3.141592653589793, 3.141592653589793] }\n"
       "\"x.x3\" = { uniform = [-3.141592653589793, 3.141592653589793] }\n"
       "[statistics]\nsensitivity = \"sobol\"\nbootstrap_resamples = 500\n";
  return o.str();
}

campaigns::SensitivityContents run_ishigami(const std::string& sampler, int n, const std::string& tag) {
  const fs::path dir = perilune::testing::temp_dir("sobol-" + tag);
  const campaigns::Campaign c = kinds::parse_campaign(ishigami_campaign(sampler, n), dir / "ishigami.toml");
  const auto models = c.kind->build_models(c, io::DataPath(), true);
  campaigns::RunOptions o;
  o.out = dir / "ishigami.h5";
  o.threads = 2;
  o.progress = campaigns::ProgressMode::kNone;
  std::ostringstream log;
  const campaigns::RunSummary sum = campaigns::run_campaign(c, *models, o, log);
  EXPECT_EQ(sum.n_run, static_cast<std::size_t>(n) * 5);
  return campaigns::read_sensitivity(o.out);
}

}  // namespace

TEST(Sensitivity, SaltelliDesignSwapsOneColumnFromB) {
  ASSERT_TRUE(kRegistered);
  const int N = 16;
  const campaigns::Campaign c = kinds::parse_campaign(ishigami_campaign("random", N), "design.toml");
  ASSERT_EQ(c.sample_count(), static_cast<std::size_t>(N * 5));
  ASSERT_EQ(c.sensitivity.base_samples, static_cast<std::size_t>(N));
  for (int r = 0; r < N; ++r) {
    const campaigns::Scenario A = c.sample(r), B = c.sample(N + r);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NE(A[i + 1], B[i + 1]);  // independent draws
      const campaigns::Scenario ABi = c.sample((i + 2) * N + r);
      for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(ABi[k + 1], k == i ? B[k + 1] : A[k + 1]) << "A_B^" << i << " row " << r;
      EXPECT_EQ(campaigns::saltelli_role(c, (i + 2) * N + r), (std::pair<int, std::size_t>{static_cast<int>(i) + 2, r}));
    }
  }
  // A is the plain dispersion of the same keys: turning sensitivity on adds B and the A_B^(i).
  std::string plain = ishigami_campaign("random", N);
  plain = plain.substr(0, plain.find("[statistics]"));
  const campaigns::Campaign p = kinds::parse_campaign(plain, "plain.toml");
  for (int r = 0; r < N; ++r) EXPECT_EQ(p.sample(r).values, c.sample(r).values);
}

TEST(Sensitivity, RefusesWithoutDispersedInputs) {
  ASSERT_TRUE(kRegistered);
  EXPECT_THROW(kinds::parse_campaign("[campaign]\nkind = \"ishigami\"\n[statistics]\nsensitivity = \"sobol\"\n", "x.toml"),
               campaigns::CampaignError);
  try {
    kinds::parse_campaign(ishigami_campaign("random", 8) + "sensitivity_columns = [\"z\"]\n", "cols.toml");
    FAIL() << "an unknown column was accepted";
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("statistics.sensitivity_columns"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'y'"), std::string::npos) << e.what();
  }
}

// Sobol' points, N = 4096 (20,480 samples): the estimators' error is a few 1e-3 (Saltelli
// 2010, fig. 3 at this N), so 0.02 on every index.
TEST(Sensitivity, IshigamiIndicesWithSobolPoints) {
  ASSERT_TRUE(kRegistered);
  const campaigns::SensitivityContents s = run_ishigami("sobol", 4096, "qmc");
  ASSERT_EQ(s.inputs, (std::vector<std::string>{"x.x1", "x.x2", "x.x3"}));
  const Truth t = ishigami_truth();
  const auto& S = s.values.at("y/first_order");
  const auto& ST = s.values.at("y/total_order");
  ASSERT_EQ(S.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(S[i], t.S[i], 0.02) << "S_" << i + 1;
    EXPECT_NEAR(ST[i], t.ST[i], 0.02) << "ST_" << i + 1;
  }
  EXPECT_EQ(s.values.at("y/rows_used")[0], 4096.0);
}

// Random points, N = 4096: the bootstrap intervals must be of the estimators' real size
// (half-widths between 0.002 and 0.06) and hold the analytic value within two half-widths.
TEST(Sensitivity, IshigamiBootstrapIntervalsWithRandomPoints) {
  ASSERT_TRUE(kRegistered);
  const campaigns::SensitivityContents s = run_ishigami("random", 4096, "mc");
  const Truth t = ishigami_truth();
  for (const char* which : {"first_order", "total_order"}) {
    const std::string w = which;
    const auto& est = s.values.at("y/" + w);
    const auto& lo = s.values.at("y/" + w + "_ci_low");
    const auto& hi = s.values.at("y/" + w + "_ci_high");
    for (int i = 0; i < 3; ++i) {
      const double truth = w == "first_order" ? t.S[i] : t.ST[i];
      const double half = 0.5 * (hi[i] - lo[i]);
      EXPECT_LT(lo[i], est[i]);
      EXPECT_GT(hi[i], est[i]);
      EXPECT_GT(half, 0.002) << w << " " << i;
      EXPECT_LT(half, 0.06) << w << " " << i;
      EXPECT_LT(std::abs(est[i] - truth), 2.0 * half) << w << " " << i << ": " << est[i] << " vs " << truth;
    }
  }
}

// The estimators on a design where the answer is exact: f = x1 + 2 x2 on identical rows of
// A and B except the swapped column gives V_i / V from the swapped column only.
TEST(Sensitivity, EstimatorsOfAnAdditiveFunction) {
  // Independent standard normal x1, x2 on a Philox stream: S = ST = (1/5, 4/5) for f = x1 + 2 x2.
  const engine::RandomStream rs(3, 4);
  const std::size_t n = 200000;
  std::vector<double> fA(n), fB(n);
  std::vector<std::vector<double>> fAB(2, std::vector<double>(n));
  auto normal = [&](std::uint64_t a, std::uint64_t b) {
    return std::sqrt(-2.0 * std::log(rs.uniform(a, b, 0))) * std::cos(2.0 * M_PI * rs.uniform(a, b, 1));
  };
  for (std::size_t j = 0; j < n; ++j) {
    const double a1 = normal(j, 0), a2 = normal(j, 1), b1 = normal(j, 2), b2 = normal(j, 3);
    fA[j] = a1 + 2 * a2;
    fB[j] = b1 + 2 * b2;
    fAB[0][j] = b1 + 2 * a2;
    fAB[1][j] = a1 + 2 * b2;
  }
  const campaigns::SobolIndices s = campaigns::sobol_indices(fA, fB, fAB);
  // Standard errors at n = 2e5 are about 2e-3; 1e-2 is five of them.
  EXPECT_NEAR(s.first[0], 0.2, 1e-2);
  EXPECT_NEAR(s.first[1], 0.8, 1e-2);
  EXPECT_NEAR(s.total[0], 0.2, 1e-2);
  EXPECT_NEAR(s.total[1], 0.8, 1e-2);
}

// A column that does not vary has no indices (NaN), not rounding noise divided by rounding noise.
TEST(Sensitivity, ConstantColumnHasNoIndices) {
  std::vector<double> fA(64, 10.0), fB(64, 10.0);
  std::vector<std::vector<double>> fAB(2, std::vector<double>(64, 10.0));
  fB[3] = std::nextafter(10.0, 11.0);  // one ulp
  const campaigns::SobolIndices s = campaigns::sobol_indices(fA, fB, fAB);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(std::isnan(s.first[i]));
    EXPECT_TRUE(std::isnan(s.total[i]));
  }
}
