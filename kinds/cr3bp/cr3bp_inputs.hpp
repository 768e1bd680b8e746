#pragma once
// The cr3bp kind's numeric inputs (one sample's values of cr3bp_keys()) and its
// campaign-wide settings, as read from a campaign file with [campaign] kind = "cr3bp".
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "kinds/common/coverage_section.hpp"
#include "models/cr3bp/cr3bp_events.hpp"

namespace perilune::cr3bp {

struct Cr3bpInputs {
  double max_days = 400.0;
  // System (reference section 1; the study's mu 1/82.27 by default, modern 0.012150585609624).
  double mu = 0.0121550991;
  double du_km = 384400.0, gm_km3s2 = 403503.24;  // TU = sqrt(DU^3 / GM) (choice)
  double r_earth_km = 6378.1366, r_moon_km = 1737.4;
  double escape_radius_du = 5.0;  // |r| beyond which the sample has escaped
  // Initial state: "poincare" mode (y = z = 0, x' = 0, y' = sign sqrt(2 Omega - C0)) ...
  double x0 = 0.99505, c0 = 3.17, ydot_sign = 1.0;
  // ... or "state" mode: the full state in canonical units.
  double x = 0.0, y = 0.0, z = 0.0, vx = 0.0, vy = 0.0, vz = 0.0;
  // Thrust: canonical acceleration, angles in the rotating frame, exhaust speed, and the
  // physical acceleration the mass ratio is computed from (0: a_lt in m/s^2).
  double a_lt = 0.07, alpha_deg = 0.0, beta_deg = 0.0, exhaust_kms = 30.0, mass_accel_mps2 = 1.96e-4;
  double flip_crossing = 1;  // rule "flip_once": the crossing at which alpha -> -alpha
  // "capture" mode (reference section 3): arrival at a periselene of the given altitude and
  // ballistic Jacobi value, position angle about the Moon (from +x) and sense (+1
  // counterclockwise in the synodic frame); capture thrust at alpha for `days`; then the
  // escape burn at escape.alpha_deg, flown until the cut-off line and beyond for escape.days.
  double capture_altitude_km = 2255.0, capture_c = 3.184, capture_angle_deg = 0.0, capture_sense = 1.0;
  double capture_alpha_deg = 70.0, capture_days = 25.4;
  double escape_alpha_deg = 0.0, escape_days = 120.0;
  double tolerance = 1e-12, max_steps = 1e7;
  // [coverage] (kinds/cr3bp/cr3bp_coverage.hpp, reference coverage-visibility.md): the body's
  // sphere and the elevation mask, the Moon orbit's inclination to the Earth equator, the lunar
  // spin axis's tilt (the ecliptic pole, eps), the phase th0 of the Earth-Moon line at t = 0, and
  // the sampling step (2e-4 TU, about 75 s: close passes set the window edges).
  double coverage_radius_km = 1737.4, coverage_mask_deg = 0.0;
  double coverage_moon_orbit_inclination_deg = 23.4, coverage_obliquity_deg = 23.4, coverage_phase_deg = 180.0;
  double coverage_step_tu = 2e-4, coverage_periods = 1.0;

  double tu_s() const;  // time unit in seconds
};

const std::vector<campaigns::NumericKey>& cr3bp_keys();
Cr3bpInputs cr3bp_inputs(const campaigns::Scenario& s);
std::size_t cr3bp_key_index(const std::string& dotted);

struct Cr3bpSettings {
  std::string initial_mode = "poincare";  // or "state", "capture"
  models::ThrustRule rule = models::ThrustRule::kFlipEveryCrossing;
  std::string rule_name = "flip_every_crossing";
  int crossings = 8;  // record (and stop after) this many x-axis crossings
  kinds::CoverageSettings coverage;  // [coverage]: the half period is the last crossing's time
  // [analysis] periodic_orbits = true: at the end of a Poincare-map run (and of its resume or
  // merge) the periodic orbits are refined into /periodic_orbits, as `perilune periodic` does.
  bool periodic_orbits = false;
  double periodic_tolerance = 1e-10;         // |x'_k| at the refined x0
  double periodic_mission_days = 1826.25;    // the mass ratio after this much thrust (5 years)
};

}  // namespace perilune::cr3bp
