#pragma once
// A maintenance strategy on the lunar dynamics: how a spacecraft is kept in its band. It
// brings its own detectors (switching laws, apsis events, fuel) and, when it thrusts
// continuously, a ThrustDirection it attaches to the dynamics; the dynamics never knows
// which strategy it flies. Strategies: "none" (uncontrolled) and "liu2022" (the low-thrust
// feedback law, models/liu2022_strategy.hpp); an impulsive one resets the state from its
// own apsis detectors (engine::EventAction::kResetState).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/lunar_events.hpp"

namespace perilune::models {

// One impulsive burn of a strategy that resets the state (the deadband strategy).
struct Maneuver {
  double t = 0;          // normalized time of the burn
  int apsis = 0;         // +1 apoapsis, -1 periapsis
  double dv_mps = 0;     // signed delivered magnitude (along the velocity without pointing errors)
  double planned_dv_mps = 0;  // the corrector's solution (= dv_mps without execution errors)
  int iterations = 0;
  double achieved_km = 0;  // altitude reached at the targeted apsis
};

// What a strategy tells the results file about its flight, read once the flight has ended
// (the kind maps it onto its columns): the steering weights it flew, its impulsive burns and
// merged apsis events, whether the burns spent propellant, why it stopped the flight.
struct StrategyReport {
  std::optional<std::array<double, 3>> control_weights;  // a_km, e, i_rad weights of a steering law
  std::vector<Maneuver> maneuvers;
  long apsis_merges = 0;
  bool burns_spend_mass = false;
  std::string failure;
};

class MaintenanceStrategy {
 public:
  virtual ~MaintenanceStrategy() = default;
  virtual std::string name() const = 0;
  // Sets the initial mode from y0 and appends the strategy's detectors, after the impact
  // detector and in the order they must be checked. `d` and `log` outlive the detectors.
  virtual void attach(LunarDynamics& d, const LunarState& y0, EventLog& log,
                      std::vector<std::unique_ptr<LunarDetector>>& detectors) = 0;
  // True when the sample is maintained at all (false: uncontrolled).
  virtual bool maintains() const = 0;
  // Outside the band the strategy keeps (its time fraction is out_of_band_fraction). Reads
  // a, e, i, radius and mean motion only: callers may pass cartesian_to_shape_with_vectors' shape.
  virtual bool out_of_band(const OsculatingDetail& /*osc*/) const { return false; }
  // Fills what this strategy reports (nothing, by default).
  virtual void report(StrategyReport& /*r*/) const {}
};

// law = "none": nothing attached, never maintained.
class NoMaintenance final : public MaintenanceStrategy {
 public:
  std::string name() const override { return "none"; }
  void attach(LunarDynamics&, const LunarState&, EventLog&, std::vector<std::unique_ptr<LunarDetector>>&) override {}
  bool maintains() const override { return false; }
};

// The shadow detectors of the dynamics' shadow model, with the initial light mode set from
// y0 (a thrusting strategy needs them: the thrust is scaled by the lit fraction).
void attach_shadow_detectors(LunarDynamics& d, const LunarState& y0, EventLog& log,
                             std::vector<std::unique_ptr<LunarDetector>>& detectors);

}  // namespace perilune::models
