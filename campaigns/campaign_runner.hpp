#pragma once
// Runs every sample of a campaign across threads and streams the rows into one results file.
//
// Shape (heyoka's ensembles): one immutable CampaignModels shared by all workers; each sample
// builds its own dynamics and workspace; workers never touch HDF5 - finished rows travel
// through a bounded queue to the single writer (this thread). Samples are started longest
// expected cost first so the last ones to finish are short. Results depend only on the
// sample's inputs, never on the thread count or order.
#include <filesystem>
#include <iosfwd>
#include <string>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_models.hpp"
#include "io/results_file.hpp"

namespace perilune::campaigns {

enum class ProgressMode { kAuto, kBar, kLog, kNone };

struct RunOptions {
  std::filesystem::path out;
  int threads = 0;  // 0: every CPU this process may use
  bool overwrite = false;
  ProgressMode progress = ProgressMode::kAuto;
};

struct RunSummary {
  std::size_t n_samples = 0;
  std::size_t n_failed = 0;
  std::size_t n_impact = 0;
  std::size_t n_max_duration = 0;
  double wall_seconds = 0.0;
  int threads = 0;
};

io::ResultsLayout make_layout(const Campaign& c, const CampaignModels& m);
RunSummary run_campaign(const Campaign& c, const CampaignModels& m, const RunOptions& o,
                        std::ostream& log);

// CPUs this process may run on (affinity mask and cgroup CPU quota).
int available_cpus();

// Rough cost of one sample relative to others (for ordering and estimates).
double expected_cost(const Scenario& s);

}  // namespace perilune::campaigns
