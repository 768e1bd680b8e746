#pragma once
// Flies one cr3bp scenario: initial state (Poincare-map start or a full state), the thrust
// rule, every x-axis crossing recorded up to the campaign's count, closest approaches,
// impact, escape, horizon; the modified Jacobi value checked against the jump rule at every
// step end. Thread-safe for distinct samples.
#include <atomic>
#include <limits>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "io/sample_row.hpp"
#include "kinds/cr3bp/cr3bp_inputs.hpp"
#include "models/cr3bp/cr3bp_events.hpp"

namespace perilune::cr3bp {

struct Cr3bpOutcome {
  io::SampleStatus status = io::SampleStatus::kPending;
  std::string stop_event, message;
  double end_tu = std::numeric_limits<double>::quiet_NaN();
  double lifetime_days = std::numeric_limits<double>::quiet_NaN();
  std::vector<models::Crossing> crossings;
  double c0 = std::numeric_limits<double>::quiet_NaN();              // thrust-free 2 Omega - v^2 at t = 0
  double jacobi_initial = std::numeric_limits<double>::quiet_NaN();  // modified, with the thrust
  double jacobi_error_max = std::numeric_limits<double>::quiet_NaN();
  double dmin_moon_km = std::numeric_limits<double>::quiet_NaN(), dmin_earth_km = std::numeric_limits<double>::quiet_NaN();
  double mass_ratio_final = std::numeric_limits<double>::quiet_NaN();
  long n_steps = 0, n_evals = 0;
  double wall_seconds = 0.0;
  models::Cr3bpState y0, y_end;
  std::vector<std::vector<float>> trajectory;
  // "capture" mode only (NaN otherwise).
  double capture_dmin_moon_km = std::numeric_limits<double>::quiet_NaN();
  double capture_trapped = std::numeric_limits<double>::quiet_NaN();    // 1: C above both gateway values
  double escape_admissible = std::numeric_limits<double>::quiet_NaN();  // 1: C_L1 < C_ph3 < C_L2 at alpha_out
  double escape_jacobi = std::numeric_limits<double>::quiet_NaN();      // C_ph3
  double escape_dmin_moon_km = std::numeric_limits<double>::quiet_NaN();
  double escape_exit_days = std::numeric_limits<double>::quiet_NaN();   // escape burn to the L2 exit
  double escape_cutoff_days = std::numeric_limits<double>::quiet_NaN(); // escape burn to the cut-off line
  double escape_jacobi_after_cutoff = std::numeric_limits<double>::quiet_NaN();
  double burn_days = std::numeric_limits<double>::quiet_NaN();
};

struct FlightOptions {
  int stop_after_crossings = 8;
  double t_end_tu = std::numeric_limits<double>::quiet_NaN();  // NaN: the scenario's max_days
  std::size_t n_out = 0;                                       // trajectory samples
  double out_step_tu = 0.0;
  std::vector<std::string> trajectory;                         // variable names
  // With n_out and out_step_tu: every sampled state in double precision too (coverage).
  std::vector<models::Cr3bpState>* states = nullptr;
};

// The start of a Poincare-map sample: y = z = 0, x' = 0, y' = sign sqrt(2 Omega(x0) - C0).
// Throws std::domain_error when x0 is inside a body or in the forbidden region of C0.
models::Cr3bpState poincare_start(const Cr3bpInputs& in);

Cr3bpOutcome fly_cr3bp(const Cr3bpSettings& settings, const Cr3bpInputs& in, const FlightOptions& o,
                       const std::atomic<bool>* cancel);

// Reference section 3 (kinds/cr3bp/capture_escape.cpp): capture at alpha, escape burn at
// alpha_out, exit through L2, cut-off on the line x cos alpha_out + y sin alpha_out =
// (C_ph3 - C_L2,ballistic) / (2 a_lt), then ballistic flight to the escape sphere.
Cr3bpOutcome fly_capture_escape(const Cr3bpInputs& in, const FlightOptions& o, const std::atomic<bool>* cancel);
// The periselene arrival state of capture mode; std::domain_error if C is not reachable there.
models::Cr3bpState capture_start(const Cr3bpInputs& in);

// The trajectory variables the kind can record: name, units, description.
struct Cr3bpTrajectoryVariable {
  const char* name;
  const char* units;
  const char* description;
};
const std::vector<Cr3bpTrajectoryVariable>& cr3bp_trajectory_table();

}  // namespace perilune::cr3bp
