#pragma once
// Impulsive deadband station-keeping (Song et al. 2019; reference
// ../shared/reference/impulsive-station-keeping.md, section 3) as a maintenance strategy.
//
// Apsis events: r.v (Moon-centred inertial) falling through zero is an apoapsis, rising a
// periapsis, located like every event. Over mascons a near-circular orbit can show extra sign
// changes: apsis types are kept alternating and events closer than a quarter period to the
// last accepted apsis are merged (counted).
// Trigger "predicted" (the reference's reading, the default): at an apoapsis the engine burns
// when the predicted next periapsis altitude falls below h_ref - band; at a periapsis when the
// predicted next apoapsis rises above h_ref + band. Prediction: "osculating" (two-body
// a (1 -+ e) - R), "propagate" (the real next apsis on the full model) or "mean" (the
// osculating a (1 -+ e) - R averaged over the coming period on the full model, 64 samples
// evenly in time: the short-period wobble of a, ~0.5 km at 20 km, averaged out).
// Trigger "reached" (a stopping condition's reading): the altitude |r| - R at the located
// apsis itself is tested; a periapsis below h_ref - band schedules the burn at the next
// apoapsis, an apoapsis above h_ref + band the burn at the next periapsis.
// The burn is along the velocity, v+ = v + x V; x solves f(x) = altitude of the next apsis
// of the other type (full force model) - goal by a secant corrector started from vis-viva,
// goal = h_ref + goal_offset (periapsis raised) or h_ref - goal_offset (apoapsis lowered):
// offset 0 is the reference's h_ref, -band the edge the orbit crossed, +band the far edge;
// x0 = sqrt(2 mu r_t / (r_b (r_b + r_t))) - |v_b| (r_t = R + goal), with one forward-difference step (the
// perturbation) first; converged when |f| <= tolerance; no convergence within the iteration
// limit stops the sample as failed with the reason. With an Isp the mass drops by the rocket
// equation m+ = m exp(-|x| / (Isp g0)). Altitude: |r| - R with R a key (1737.4 km here).
//
// Execution errors (a Monte Carlo beyond the study): the engine delivers
// dv = x (1 + eps) (V + d1 N + d2 C) / |V + d1 N + d2 C| with eps ~ N(0, magnitude_sigma) and
// d1, d2 ~ N(0, pointing_sigma) (radians, small-angle pointing error about the velocity;
// VNC axes as in the reference), drawn from the Philox stream "control.burn_errors" at counter
// (sample, maneuver number): reproducible per sample and independent of thread count. The
// corrector does not know the errors; the logged dv is the delivered magnitude (signed as x),
// the logged altitude the one the delivered burn reaches.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "models/maintenance_strategy.hpp"

namespace perilune::models {

enum class ApsisTrigger { kPredicted, kReached };
enum class ApsisPrediction { kOsculating, kPropagate, kMean };

struct DeadbandSettings {
  double h_ref_km = 50.0, band_km = 5.0, radius_km = 1737.4;
  ApsisTrigger trigger = ApsisTrigger::kPredicted;
  ApsisPrediction prediction = ApsisPrediction::kOsculating;
  double goal_offset_km = 0.0;  // goal: h_ref + offset for a raised periapsis, h_ref - offset for a lowered apoapsis
  double tolerance_m = 1.0, perturbation_mps = 0.01;
  int max_iterations = 100;
  double isp_s = 0.0;  // 0: no mass model
  double magnitude_sigma = 0.0, pointing_sigma_rad = 0.0;  // execution errors, 1 sigma
  std::uint64_t error_seed = 0, error_sample = 0;          // their stream: campaign seed, sample index
};


class DeadbandStrategy final : public MaintenanceStrategy {
 public:
  // `next_apsis(t, y, type)`: propagates a copy of the dynamics from (t, y) on the full model
  // to the next apsis of `type` (+1 apo, -1 peri) and returns its altitude above R, km (NaN
  // if there is none before an impact). Supplied by the flight, which owns the propagator.
  using NextApsis = std::function<double(double t, const LunarState& y, int type)>;
  // `mean_apsis(t, y, type)`: the osculating altitude a (1 + e) - R (type +1) or a (1 - e) - R
  // (type -1) averaged over the period after (t, y) on the full model (NaN on an impact);
  // needed by prediction "mean" only.
  using MeanApsis = NextApsis;
  DeadbandStrategy(const DeadbandSettings& s, NextApsis next_apsis, MeanApsis mean_apsis = {})
      : s_(s), next_apsis_(std::move(next_apsis)), mean_apsis_(std::move(mean_apsis)) {}

  std::string name() const override { return "deadband"; }
  void attach(LunarDynamics& d, const LunarState& y0, EventLog& log, std::vector<std::unique_ptr<LunarDetector>>& detectors) override;
  bool maintains() const override { return true; }
  bool out_of_band(const OsculatingDetail& osc) const override;

  // The burns, merged apsides, whether burns spend mass and a corrector failure's reason.
  void report(StrategyReport& r) const override;

  // Used by the apsis detector.
  engine::EventAction on_apsis(double t, const LunarState& y, int type);
  LunarState after_burn() const { return post_; }

 private:
  DeadbandSettings s_;
  NextApsis next_apsis_;
  MeanApsis mean_apsis_;
  // Whether this apsis (type) violates the band under the trigger; for "reached" it also
  // schedules the burn at the next apsis of the other type.
  bool violates(double t, const LunarState& y, int type, const OsculatingDetail& osc);
  LunarDynamics* d_ = nullptr;
  int pending_ = 0;  // trigger "reached": the apsis type of the scheduled burn (0: none)
  std::vector<Maneuver> maneuvers_;
  long merged_ = 0;
  int last_type_ = 0;
  double last_t_ = -1e300;
  std::string failure_;
  LunarState post_;
};

}  // namespace perilune::models
