#pragma once
// Runs one sample end to end: initial state from the elements, dynamics, detectors,
// propagation to impact or max_days, and the recorder's statistics and trajectory.
// Thread-safe for distinct samples: all mutable state is local to the call.
#include <atomic>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_models.hpp"
#include "io/sample_row.hpp"
#include "engine/stormer_cowell.hpp"
#include "models/lunar_events.hpp"

#include <memory>
#include <vector>

namespace perilune::campaigns {

using SampleResult = io::SampleRow;
using io::SampleStatus;

// Everything one scenario flies with: dynamics (with the campaign's surrogate, if any), the
// initial state and mode, and the detectors (impact; shadow, switching and fuel when
// controlled), ready for a propagator. Benches fly the same set-up with other integrators.
struct ScenarioSetup {
  ScenarioSetup(const Campaign& c, const CampaignModels& m, const Scenario& s);
  ScenarioSetup(const ScenarioSetup&) = delete;
  ScenarioSetup& operator=(const ScenarioSetup&) = delete;

  struct InitialState {
    models::Vec3 r_km, v_kms;  // ICRF
  };

 private:
  ScenarioSetup(const Campaign& c, const CampaignModels& m, const Scenario& s, const InitialState& x0);

 public:
  models::LunarDynamics dyn;
  models::LunarDynamics::State y0;
  double t_end = 0.0;  // normalized time of max_days
  engine::PropagatorSettings settings;  // tolerance, 1 ms event time, 10 s first step, max_steps
  double fixed_step = 0.0;              // [integrator] step_s, normalized (method "stormer")
  models::EventLog log;
  std::vector<std::unique_ptr<models::LunarDetector>> owned;
  std::vector<models::LunarDetector*> detectors;
};

// [integrator] method = "stormer": explicit Stormer (positions) / Adams-Bashforth (the
// rest), 10 backward differences, fixed step (engine/stormer_cowell.hpp). Order 10 in PE
// mode had the fewest evaluations for 1 m after a day in bench/integrator_bench.
using StormerStepper = engine::StormerCowell<models::LunarDynamics, 10, false>;

// Flies y0 from t = 0 to t_end with the named method ("rkf78" or "stormer"; fixed_step in
// normalized time for the latter). Events are located and re-stepped exactly by either.
engine::PropagationOutcome<models::LunarDynamics::kDim> propagate(
    const std::string& method, engine::PropagatorSettings ps, double fixed_step, models::LunarDynamics& dyn,
    const models::LunarDynamics::State& y0, double t_end, std::span<models::LunarDetector* const> detectors,
    std::span<engine::StepHandler<models::LunarDynamics::kDim, models::LunarDynamics::kSecondOrderDim>* const> handlers);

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
