#pragma once
// Flies one lunar scenario end to end: initial state from the elements, dynamics, the
// maintenance strategy's detectors, propagation to impact or max_days, and the recorder's
// statistics and trajectory. Thread-safe for distinct samples: all mutable state is local.
#include <atomic>
#include <array>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "engine/propagator.hpp"
#include "engine/split_stormer.hpp"
#include "engine/stormer_cowell.hpp"
#include "io/sample_row.hpp"
#include "kinds/lunar/lunar_coverage.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "models/lunar_events.hpp"
#include "models/maintenance_strategy.hpp"

namespace perilune::lunar {

using io::SampleStatus;

// What one lunar sample produces, typed; lunar_columns.cpp turns it into a row.
struct LunarOutcome {
  std::size_t index = 0;
  SampleStatus status = SampleStatus::kPending;
  std::string stop_event;
  double lifetime_days = std::numeric_limits<double>::quiet_NaN();
  double fuel_depleted_days = std::numeric_limits<double>::quiet_NaN();
  double maintenance_days = 0.0;
  double fuel_used_kg = 0.0;
  double thrust_time_days = 0.0;
  std::int32_t burn_count = 0;
  double min_altitude_km = std::numeric_limits<double>::quiet_NaN();
  double max_altitude_km = std::numeric_limits<double>::quiet_NaN();
  double e_below_fraction = std::numeric_limits<double>::quiet_NaN();  // during maintenance
  // Time fraction of maintenance outside the strategy's band.
  double out_of_band_fraction = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> altitude_fraction;  // during maintenance, per histogram bin
  std::array<double, 3> control_weights = {0.0, 0.0, 0.0};
  // Day at which 1%, 2%, ..., 10% of the initial mass had been burnt (NaN if never).
  std::array<double, 10> days_at_fuel_fraction;
  std::int64_t n_steps = 0;
  std::int64_t n_force_evals = 0;
  double wall_seconds = 0.0;
  std::string message;
  std::vector<std::vector<float>> trajectory;  // [variable][n_out], NaN after the end
  // law "deadband": every burn (time in days), and the spurious apsides merged.
  struct Burn {
    double t_days, dv_mps, altitude_km;
    int apsis, iterations;
    double planned_dv_mps;
  };
  std::vector<Burn> burns;
  long apsis_merges = 0;
  LunarCoverageResult coverage;  // [coverage]

  LunarOutcome() { days_at_fuel_fraction.fill(std::numeric_limits<double>::quiet_NaN()); }
};

// Everything one scenario flies with: dynamics (with the campaign's surrogate, if any), the
// initial state and mode, the strategy and the detectors (impact, then the strategy's),
// ready for a propagator. Benches fly the same set-up with other integrators.
struct ScenarioSetup {
  // sample_index seeds the per-burn execution errors of law "deadband" (with the campaign seed);
  // coast: fly without the campaign's maintenance law (the frozen-orbit averaging flights).
  ScenarioSetup(const campaigns::Campaign& c, const LunarModels& m, const LunarInputs& s, std::size_t sample_index = 0,
                bool coast = false);
  ScenarioSetup(const ScenarioSetup&) = delete;
  ScenarioSetup& operator=(const ScenarioSetup&) = delete;

  struct InitialState {
    models::Vec3 r_km, v_kms;  // ICRF
  };

 private:
  ScenarioSetup(const campaigns::Campaign& c, const LunarModels& m, const LunarInputs& s, const InitialState& x0,
                std::size_t sample_index, bool coast);

 public:
  models::LunarDynamics dyn;
  models::LunarDynamics::State y0;
  double t_end = 0.0;  // normalized time of max_days
  engine::PropagatorSettings settings;  // tolerance, 1 ms event time, 10 s first step, max_steps
  double fixed_step = 0.0;              // [integrator] step_s, normalized (the multistep methods)
  models::EventLog log;
  std::unique_ptr<models::MaintenanceStrategy> strategy;
  std::vector<std::unique_ptr<models::LunarDetector>> owned;
  std::vector<models::LunarDetector*> detectors;  // detectors[0] is the impact detector

};

// The one factory of maintenance strategies: the one [control] law names for one scenario,
// "none", "liu2022" or "deadband" (whose corrector flies copies of the set-up's dynamics;
// sample_index seeds its per-burn execution errors).
std::unique_ptr<models::MaintenanceStrategy> make_strategy(const campaigns::Campaign& c, const LunarInputs& s,
                                                           const LunarModels& m, const ScenarioSetup& setup,
                                                           const models::Vec3& r0_icrf, const models::Vec3& v0_icrf,
                                                           std::size_t sample_index);

// [integrator] method = "stormer": explicit Stormer (positions) / Adams-Bashforth (the
// rest), 10 backward differences, fixed step (engine/stormer_cowell.hpp). Order 10 in PE
// mode had the fewest evaluations for 1 m after a day in bench/integrator_bench.
using StormerStepper = engine::StormerCowell<models::LunarDynamics, 10, false>;

// [integrator] method = "stormer_thrust": explicit Stormer / Adams formulas of the order
// `[integrator] order` (6, 8 or 10; kStormerThrustOrders) on gravity and third bodies, the
// thrust by quadrature along each step, so thrust arcs are flown at the fixed step too and
// thrust switches and shadow crossings keep the history (engine/split_stormer.hpp); only
// impulsive burns restart it. Order 6 is the default: at 15-20 s steps the field's high degrees
// vary within a few steps, and a lower-order extrapolation amplifies what it cannot resolve
// less (docs/validation.md, "The order of stormer_thrust").
template <int Order>
using SplitStormerStepper = engine::SplitStormer<models::LunarDynamics, Order>;

// Flies y0 from t = 0 to t_end with the method (rkf78, stormer or stormer_thrust of order
// `order`; fixed_step in normalized time for the multistep ones). Events are located and
// re-stepped exactly by either.
engine::PropagationOutcome<models::LunarDynamics::kDim> propagate(
    IntegratorMethod method, int order, engine::PropagatorSettings ps, double fixed_step, models::LunarDynamics& dyn,
    const models::LunarDynamics::State& y0, double t_end, std::span<models::LunarDetector* const> detectors,
    std::span<engine::StepHandler<models::LunarDynamics::kDim, models::LunarDynamics::kSecondOrderDim>* const> handlers);

// Flies explicit inputs (tuning evaluates candidate weights this way). Weights in the
// inputs are used when all three are positive, else the automatic 1/delta_start^2. A
// cancelled run returns status kPending.
LunarOutcome fly_scenario(const campaigns::Campaign& c, const LunarModels& m, const LunarInputs& s,
                          std::size_t index, const std::atomic<bool>* cancel, bool trajectories);
// Sample `index` of the campaign, with trajectories.
LunarOutcome fly_sample(const campaigns::Campaign& c, const LunarModels& m, std::size_t index,
                        const std::atomic<bool>* cancel = nullptr);

}  // namespace perilune::lunar
