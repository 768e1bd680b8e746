#pragma once
// Runs one sample end to end: initial state from the elements, dynamics, detectors,
// propagation to impact or max_days, and the recorder's statistics and trajectory.
// Thread-safe for distinct samples: all mutable state is local to the call.
#include <atomic>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_models.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

using SampleResult = io::SampleRow;
using io::SampleStatus;

// Number of trajectory output times for a campaign (0 when trajectories are off).
std::size_t trajectory_length(const Campaign& c);

// A cancelled run (cancel set while it flies) returns status kPending: not a result.
SampleResult run_sample(const Campaign& c, const CampaignModels& models, std::size_t index,
                        const std::atomic<bool>* cancel = nullptr);

// The same for explicit inputs (tuning evaluates candidate weights this way). Weights in the
// scenario are used when all three are positive, else the automatic 1/delta_start^2.
SampleResult run_scenario(const Campaign& c, const CampaignModels& models, const Scenario& s,
                          std::size_t index, const std::atomic<bool>* cancel, bool trajectories);

}  // namespace perilune::campaigns
