#pragma once
// Kind "analytic": a limit-state function of structural reliability evaluated at the sample's
// inputs (models/analytic/limit_states.hpp), with a known failure probability P(g < 0). It is
// how the risk estimators (events, stopping at a precision, subset simulation) are tested
// against exact answers, and the engine's cheapest kind (one evaluation per sample).
//
//   [function]
//   name = "linear" | "four_branch" | "parabolic"
//   dimension = n        # linear only (four_branch and parabolic are two-dimensional)
//   beta = 4.0           # linear; k = 7 (four_branch); b, kappa, e (parabolic)
//
// Inputs function.u1 ... function.u<n> (each 0 unless set or dispersed), and function.replicate:
// a key that changes nothing but the draws, so a grid over it replicates an estimate.
#include "campaigns/mission_kind.hpp"

namespace perilune::analytic {

enum class LimitState { kLinear, kFourBranch, kParabolic };

struct AnalyticSettings {
  LimitState function = LimitState::kLinear;
  std::size_t dimension = 2;
};

class AnalyticKind final : public campaigns::MissionKind {
 public:
  AnalyticKind();
  std::string name() const override { return "analytic"; }
  void shape(const toml::table& root, const campaigns::CampaignParser& p) override;
  const std::vector<campaigns::NumericKey>& keys() const override { return keys_; }
  std::vector<campaigns::KeyDoc> key_docs() const override;
  std::vector<std::string> sections() const override { return {"function"}; }
  void parse(const toml::table& root, campaigns::CampaignParser& p, campaigns::Scenario& base) override;
  void check(const campaigns::Scenario& s, const campaigns::CampaignParser& p) const override;
  io::ResultSchema schema(const campaigns::Campaign& c) const override;
  std::vector<std::string> default_trajectory() const override { return {}; }
  campaigns::StatisticsSpec statistics() const override;
  double relative_cost(const campaigns::Campaign&, const campaigns::Scenario&) const override { return 1.0; }
  double core_seconds(const campaigns::Campaign&, const campaigns::Scenario&) const override;
  std::string cost_assumptions(const campaigns::Campaign&) const override { return "one function evaluation per sample"; }
  std::unique_ptr<campaigns::KindModels> build_models(const campaigns::Campaign& c, const io::DataPath& data,
                                                      bool build) const override;
  io::SampleRow fly(const campaigns::Campaign& c, const campaigns::KindModels& m, const campaigns::Scenario& s,
                    std::size_t index, const std::atomic<bool>* cancel, bool trajectories) const override;

  const AnalyticSettings& settings() const { return settings_; }
  // g at the sample's inputs.
  double g(const campaigns::Scenario& s) const;

 private:
  void make_keys();
  AnalyticSettings settings_;
  std::vector<campaigns::NumericKey> keys_;
};

}  // namespace perilune::analytic
