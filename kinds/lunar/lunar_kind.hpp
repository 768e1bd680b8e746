#pragma once
// Kind "lunar" (the default): a spacecraft about the Moon on the full force model
// (models/lunar_dynamics.hpp), kept by a maintenance strategy ([control] law: "none",
// "liu2022"), flown to impact or max_days. The adapter between the generic campaign engine
// and the lunar models: keys and sections, column table, cost, models, fly.
#include <memory>

#include "campaigns/mission_kind.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/registry.hpp"

namespace perilune::lunar {

class LunarKind final : public campaigns::MissionKind {
 public:
  std::string name() const override { return "lunar"; }
  const std::vector<campaigns::NumericKey>& keys() const override { return lunar_keys(); }
  std::vector<std::string> sections() const override;
  std::vector<std::string> keys_in_section(const std::string& section) const override;
  std::vector<campaigns::KeyDoc> key_docs() const override;  // kinds/lunar/lunar_key_docs.cpp
  void parse(const toml::table& root, campaigns::CampaignParser& p, campaigns::Scenario& base) override;
  void complete(campaigns::Scenario& s) const override;
  void check(const campaigns::Scenario& s, const campaigns::CampaignParser& p) const override;
  void check_campaign(const campaigns::Campaign& c, const campaigns::CampaignParser& p) const override;
  std::vector<std::string> linked_keys() const override;
  std::string invalid_start(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;

  io::ResultSchema schema(const campaigns::Campaign& c) const override;
  io::ResultSchema every_column_schema(const campaigns::Campaign& c) const override;
  std::vector<std::string> default_trajectory() const override;
  campaigns::StatisticsSpec statistics() const override;

  double relative_cost(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  double core_seconds(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  std::string cost_assumptions(const campaigns::Campaign& c) const override;
  std::vector<std::string> campaign_warnings(const campaigns::Campaign& c) const override;

  std::unique_ptr<campaigns::KindModels> build_models(const campaigns::Campaign& c, const io::DataPath& data,
                                                      bool build) const override;
  std::vector<io::FixedDataset> prepare(campaigns::Campaign& c, const campaigns::KindModels& m, int threads,
                                        std::ostream& log, const std::atomic<bool>* cancel) const override;
  void finish(const campaigns::Campaign& c, const std::filesystem::path& results, std::ostream& /*log*/) const override;
  io::SampleRow fly(const campaigns::Campaign& c, const campaigns::KindModels& m, const campaigns::Scenario& s,
                    std::size_t index, const std::atomic<bool>* cancel, bool trajectories) const override;

  const LunarSettings& settings() const { return settings_; }

 private:
  LunarSettings settings_;
  std::shared_ptr<const io::ResultSchema> schema_;  // of settings_, set by parse
};

// A campaign parsed as kind "lunar" with its settings typed (kinds/registry.hpp): what callers
// that hold no models use (perilune tune, tests, benches).
using LunarCampaign = kinds::CampaignOf<LunarKind>;
inline LunarCampaign parse_lunar_campaign(const std::string& text, const std::filesystem::path& name_for_errors) {
  return kinds::parse_campaign_as<LunarKind>(text, name_for_errors);
}
inline LunarCampaign load_lunar_campaign(const std::filesystem::path& path) { return kinds::load_campaign_as<LunarKind>(path); }

}  // namespace perilune::lunar
