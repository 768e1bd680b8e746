#pragma once
// Kind "cr3bp": the Earth-Moon restricted three-body problem with a constant low-thrust
// acceleration fixed in the rotating frame (models/cr3bp/), flown from a Poincare-map start
// or a full state, every x-axis crossing recorded, or the capture-and-escape sequence
// (reference ../shared/reference/cr3bp-low-thrust.md). Sections: [system], [initial],
// [thrust], [integrator], [poincare], [capture], [escape], [analysis], [coverage].
#include "campaigns/mission_kind.hpp"
#include "kinds/cr3bp/cr3bp_inputs.hpp"
#include "kinds/registry.hpp"

namespace perilune::cr3bp {

class Cr3bpKind final : public campaigns::MissionKind {
 public:
  std::string name() const override { return "cr3bp"; }
  const std::vector<campaigns::NumericKey>& keys() const override { return cr3bp_keys(); }
  std::vector<campaigns::KeyDoc> key_docs() const override;
  std::vector<std::string> sections() const override {
    return {"system", "initial", "thrust", "integrator", "poincare", "capture", "escape", "analysis", "coverage"};
  }
  void parse(const toml::table& root, campaigns::CampaignParser& p, campaigns::Scenario& base) override;
  void check(const campaigns::Scenario& s, const campaigns::CampaignParser& p) const override;
  std::string invalid_start(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;

  io::ResultSchema schema(const campaigns::Campaign& c) const override;
  std::vector<std::string> default_trajectory() const override { return {"x", "y", "jacobi"}; }
  campaigns::StatisticsSpec statistics() const override;

  double relative_cost(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  double core_seconds(const campaigns::Campaign& c, const campaigns::Scenario& s) const override;
  std::string cost_assumptions(const campaigns::Campaign& c) const override;

  std::unique_ptr<campaigns::KindModels> build_models(const campaigns::Campaign& c, const io::DataPath& data,
                                                      bool build) const override;
  // [analysis] periodic_orbits = true: /periodic_orbits refined from the finished map.
  void finish(const campaigns::Campaign& c, const std::filesystem::path& results, std::ostream& log) const override;
  io::SampleRow fly(const campaigns::Campaign& c, const campaigns::KindModels& m, const campaigns::Scenario& s,
                    std::size_t index, const std::atomic<bool>* cancel, bool trajectories) const override;

  const Cr3bpSettings& settings() const { return settings_; }

 private:
  Cr3bpSettings settings_;
};

}  // namespace perilune::cr3bp
