#pragma once
// Kind "hill": the frozen-orbit theory's non-averaged validation model (models/frozen/
// hill_zonal_dynamics.hpp: rotating Hill + zonal field, reference frozen-orbits.md sections 2
// and 5), flown from mean elements taken as osculating at l = h = 0 (or from a frozen orbit,
// [orbit] frozen = true), with the run's averaged elements, whether w stays librating, and
// the time the orbit leaves the frozen state or impacts.
#include "campaigns/mission_kind.hpp"

namespace perilune::hill {

struct HillSettings {
  std::string model = "LP150Q-zonals50.cof";
  std::string frozen_branch = "lowest_e";
};

class HillKind final : public campaigns::MissionKind {
 public:
  std::string name() const override { return "hill"; }
  const std::vector<campaigns::NumericKey>& keys() const override;
  std::vector<campaigns::KeyDoc> key_docs() const override;
  std::vector<std::string> sections() const override { return {"orbit", "model", "integrator"}; }
  void parse(const toml::table& root, campaigns::CampaignParser& p, campaigns::Scenario& base) override;
  void check(const campaigns::Scenario& s, const campaigns::CampaignParser& p) const override;
  std::string invalid_start(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  io::ResultSchema schema(const campaigns::Campaign& c) const override;
  std::vector<std::string> default_trajectory() const override { return {"a_km", "e", "i_deg", "argp_deg", "altitude_km"}; }
  campaigns::StatisticsSpec statistics() const override;
  double relative_cost(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  double core_seconds(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  std::unique_ptr<campaigns::KindModels> build_models(const campaigns::Campaign& c, const io::DataPath& data,
                                                      bool build) const override;
  std::vector<io::FixedDataset> prepare(campaigns::Campaign& c, const campaigns::KindModels& m, int threads,
                                        std::ostream& log, const std::atomic<bool>* cancel) const override;
  io::SampleRow fly(const campaigns::Campaign& c, const campaigns::KindModels& m, const campaigns::Scenario& s,
                    std::size_t index, const std::atomic<bool>* cancel, bool trajectories) const override;

 private:
  HillSettings settings_;
};

}  // namespace perilune::hill
