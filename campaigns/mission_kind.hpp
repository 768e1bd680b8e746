#pragma once
// A mission kind: what the generic campaign engine (parser, scheduler, writer, resume,
// shards/merge, dispersions, statistics, progress) needs to know about one model, and
// nothing more. The engine calls a kind once per campaign (parse, schema, models) and once
// per sample (fly); inside fly the kind runs its own propagation with its own compile-time
// state dimension, so no dispatch reaches the right-hand side.
//
// Adding a kind: kinds/<name>/ with a class deriving from MissionKind that registers itself
// (PERILUNE_REGISTER_KIND, kinds/registry.hpp) and a CMakeLists.txt adding its sources, plus one
// add_subdirectory line in kinds/CMakeLists.txt (docs/architecture.md).
#include <atomic>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "campaigns/campaign.hpp"
#include "campaigns/key_reference.hpp"
#include "io/data_path.hpp"
#include "io/result_schema.hpp"
#include "io/results_file.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

class CampaignParser;

// The immutable models a campaign shares across all its samples and threads (gravity
// fields, ephemerides, ...), built once by the kind.
class KindModels {
 public:
  virtual ~KindModels() = default;
  std::vector<std::string> warnings;  // printed before a run
  std::vector<std::string> notes;     // what set-up did
  // Root attributes of the results file that describe these models.
  std::map<std::string, std::string> string_attrs;
  std::map<std::string, double> number_attrs;
};

// The reductions /statistics holds for a kind (campaigns/statistics.hpp computes them).
struct StatisticsSpec {
  // Result columns reduced per grid point: mean, and with dispersions std, quantiles and
  // intervals (name, name_std, name_q05, ...).
  std::vector<std::string> metrics;
  // Fractions of the finished samples per grid point (failed samples are not in the
  // denominator), with Wilson and Clopper-Pearson intervals. `by_horizon`: the event is one
  // that happens by the campaign's horizon (the summary says "impacted by day 60").
  struct Proportion {
    std::string name;
    std::function<bool(const io::SampleRow&, const io::ResultSchema&)> test;
    bool by_horizon = false;
  };
  std::vector<Proportion> proportions;
  // Kaplan-Meier survival of this time column (status impact = event, max_duration = censored).
  std::string survival_column;
  // Survival split by the distinct values of this input key (when it takes more than one),
  // as dataset `group_dataset` over the scale `group_scale`.
  std::string group_key, group_scale, group_dataset;
};

class MissionKind {
 public:
  virtual ~MissionKind() = default;
  virtual std::string name() const = 0;

  // --- campaign file
  // Settings that decide the key table itself, read before keys() (the analytic kind's
  // [function] dimension: how many inputs function.u1 ... function.u<n> there are). Errors
  // through p (it has no numeric keys yet).
  virtual void shape(const toml::table& /*root*/, const CampaignParser& /*p*/) {}
  // The numeric keys (must include kHorizonKey), in /inputs order.
  virtual const std::vector<NumericKey>& keys() const = 0;
  // Top-level sections the kind reads, and the keys it reads in the generic sections
  // ("campaign", "output").
  virtual std::vector<std::string> sections() const = 0;
  virtual std::vector<std::string> keys_in_section(const std::string& /*section*/) const { return {}; }
  // The key reference of the kind's sections and of its keys in the generic ones
  // (campaigns/key_reference.hpp): `perilune keys` prints it, a test holds the parser to it.
  virtual std::vector<KeyDoc> key_docs() const { return {}; }
  // Reads the kind's sections (and its keys of the generic ones) into its settings and `base`.
  virtual void parse(const toml::table& root, CampaignParser& p, Scenario& base) = 0;
  // Linked keys after grid or dispersion values were set (lunar: order follows degree).
  virtual void complete(Scenario& /*s*/) const {}
  // The keys complete() reads: when one is dispersed, every sample is completed after its draws.
  virtual std::vector<std::string> linked_keys() const { return {}; }
  // Why the state sample `s` starts from is not a physical one (lunar: below the surface, e
  // outside [0, 1); cr3bp: inside a primary), or "" when it can fly. Worded for a user: what
  // the state is and which input (dispersion) made it (Campaign::value_origin). Such a sample
  // ends failed with this reason without flying (campaigns::invalid_sample).
  virtual std::string invalid_start(const Campaign& /*c*/, const Scenario& /*s*/) const { return ""; }
  // Physical checks of one scenario's values: p.require(ok, key, message).
  virtual void check(const Scenario& s, const CampaignParser& p) const = 0;
  // Checks across settings once the whole file is read.
  virtual void check_campaign(const Campaign& /*c*/, const CampaignParser& /*p*/) const {}

  // --- results
  virtual io::ResultSchema schema(const Campaign& c) const = 0;
  // Every column the kind can write, whatever the settings (`perilune columns --kind`): the
  // campaign's own schema unless the columns depend on settings (lunar: the law).
  virtual io::ResultSchema every_column_schema(const Campaign& c) const { return schema(c); }
  virtual std::vector<std::string> default_trajectory() const = 0;
  virtual StatisticsSpec statistics() const = 0;

  // --- cost: relative units for longest-first scheduling and shards; CPU seconds for validate
  virtual double relative_cost(const Campaign& c, const Scenario& s) const = 0;
  virtual double core_seconds(const Campaign& c, const Scenario& s) const = 0;
  // What core_seconds assumes, in one line for `perilune validate` ("degree 20, rkf78, no
  // surrogate, every sample to its max_days: early impacts not predicted").
  virtual std::string cost_assumptions(const Campaign& /*c*/) const { return "every sample flown to its max_days"; }
  // Warnings about the campaign's fidelity for `perilune validate` (lunar: a gravity degree
  // below the converged one for the orbit's altitude).
  virtual std::vector<std::string> campaign_warnings(const Campaign& /*c*/) const { return {}; }

  // --- running
  // build = false (perilune validate): check data and describe what a run would build.
  virtual std::unique_ptr<KindModels> build_models(const Campaign& c, const io::DataPath& data, bool build) const = 0;
  // Before the samples fly: may set c.overrides (lunar: tuned weights, frozen seeding) and
  // return datasets for the results file (lunar: /tuning). It must change the campaign through
  // c.overrides only: MPI worker ranks receive those, not a rerun of prepare.
  virtual std::vector<io::FixedDataset> prepare(Campaign& /*c*/, const KindModels& /*m*/, int /*threads*/,
                                                std::ostream& /*log*/, const std::atomic<bool>* /*cancel*/) const {
    return {};
  }
  // After the results file is closed (run, resume, merge): the kind may add analysis tables
  // to it (io::write_table; the lunar kind's deadband /maneuvers log, the cr3bp kind's
  // /periodic_orbits). `log` takes what the analysis reports.
  virtual void finish(const Campaign& /*c*/, const std::filesystem::path& /*results*/, std::ostream& /*log*/) const {}
  // Flies one scenario to one row of the schema. Thread-safe for distinct samples. A
  // cancelled run returns status kPending (not a result).
  virtual io::SampleRow fly(const Campaign& c, const KindModels& m, const Scenario& s, std::size_t index,
                            const std::atomic<bool>* cancel, bool trajectories) const = 0;
};

}  // namespace perilune::campaigns
