// The cr3bp kind's key reference (campaigns/key_reference.hpp): the numeric keys' meanings
// beside their table (kinds/cr3bp/cr3bp_inputs.cpp) and the other keys with their defaults
// from a default Cr3bpSettings.
#include "campaigns/key_reference.hpp"
#include "kinds/common/coverage_section.hpp"
#include "kinds/cr3bp/cr3bp_kind.hpp"

namespace perilune::cr3bp {
namespace {

const std::map<std::string, std::string>& numeric_meanings() {
  static const std::map<std::string, std::string> m = {
      {"system.mu", "the mass ratio m_Moon / (m_Earth + m_Moon)"},
      {"system.du_km", "the distance unit DU (the Earth-Moon distance)"},
      {"system.gm_km3s2", "G (m_Earth + m_Moon): with du_km it sets the time unit TU = sqrt(DU^3 / GM)"},
      {"system.r_earth_km", "the Earth's radius: reaching it is an impact"},
      {"system.r_moon_km", "the Moon's radius: reaching it is an impact"},
      {"system.escape_radius_du", "the distance from the barycentre beyond which a sample has escaped"},
      {"initial.x0", "mode poincare: the start on the x axis (y = z = 0, x' = 0)"},
      {"initial.c0", "mode poincare: the Jacobi value that sets y' = sign sqrt(2 Omega - C0)"},
      {"initial.ydot_sign", "mode poincare: the sign of y' (+1 or -1)"},
      {"initial.x", "mode state: x"},
      {"initial.y", "mode state: y"},
      {"initial.z", "mode state: z"},
      {"initial.vx", "mode state: x'"},
      {"initial.vy", "mode state: y'"},
      {"initial.vz", "mode state: z'"},
      {"thrust.a_lt", "the low-thrust acceleration in canonical units (0: ballistic)"},
      {"thrust.alpha_deg", "the thrust's in-plane angle in the rotating frame"},
      {"thrust.beta_deg", "the thrust's out-of-plane angle"},
      {"thrust.exhaust_kms", "the exhaust speed, for the mass ratio"},
      {"thrust.mass_accel_mps2", "the physical acceleration the mass ratio is computed from (0: a_lt in m/s^2)"},
      {"thrust.flip_crossing", "rule flip_once: the x-axis crossing at which alpha becomes -alpha"},
      {"capture.altitude_km", "mode capture: the arrival periselene's altitude"},
      {"capture.c_ballistic", "mode capture: the arrival's ballistic Jacobi value"},
      {"capture.angle_deg", "mode capture: the periselene's position angle about the Moon, from +x"},
      {"capture.sense", "mode capture: +1 counterclockwise in the synodic frame, -1 clockwise"},
      {"capture.alpha_deg", "mode capture: the capture thrust angle"},
      {"capture.days", "mode capture: how long the capture thrust lasts"},
      {"escape.alpha_deg", "mode capture: the escape burn's angle, flown to the cut-off line"},
      {"escape.days", "mode capture: the flight beyond the cut-off line that decides escape"},
      {"integrator.tolerance", "rkf78's relative error tolerance per step"},
      {"integrator.max_steps", "a sample taking more steps ends as failed"},
      {"coverage.radius_km", "the sphere the sites lie on"},
      {"coverage.mask_deg", "the sites' elevation mask"},
      {"coverage.moon_orbit_inclination_deg", "the Moon orbit's inclination to the Earth's equator"},
      {"coverage.obliquity_deg", "the tilt of the lunar spin axis (from the ecliptic pole)"},
      {"coverage.phase_deg", "the phase of the Earth-Moon line at t = 0"},
      {"coverage.step_tu", "the visibility sampling step"},
      {"coverage.periods", "how many orbit periods the visibility covers"},
  };
  return m;
}

}  // namespace

std::vector<campaigns::KeyDoc> Cr3bpKind::key_docs() const {
  const Cr3bpSettings d;
  std::vector<campaigns::KeyDoc> docs = campaigns::numeric_key_docs(keys(), numeric_meanings());
  const std::vector<campaigns::KeyDoc> other = {
      {"initial.mode", "string", "", d.initial_mode, "poincare, state, capture", false,
       "how the initial state is given: a Poincare-map start, a full state, or the capture-escape sequence"},
      {"thrust.rule", "string", "", d.rule_name, "flip_every_crossing, flip_once, fixed", false,
       "how the thrust angle changes along the flight"},
      {"integrator.method", "string", "", "rkf78", "rkf78", false, "the integrator (adaptive Runge-Kutta-Fehlberg 7(8))"},
      {"poincare.crossings", "integer", "", std::to_string(d.crossings), "[1, 1000]", false,
       "record (and stop after) this many x-axis crossings"},
      {"analysis.periodic_orbits", "boolean", "", d.periodic_orbits ? "true" : "false", "true, false", false,
       "mode poincare: refine the map's periodic orbits into /periodic_orbits at the end of the run"},
      {"analysis.periodic_tolerance", "number", "", campaigns::number_text(d.periodic_tolerance), "(0, 1e-3)", false,
       "|x'_k| at a refined x0"},
      {"analysis.periodic_mission_days", "number", "day", campaigns::number_text(d.periodic_mission_days), "> 0", false,
       "the thrust time the periodic orbits' mass ratio is given for"},
  };
  docs.insert(docs.end(), other.begin(), other.end());
  const std::vector<campaigns::KeyDoc> coverage = kinds::coverage_key_docs();
  docs.insert(docs.end(), coverage.begin(), coverage.end());
  return docs;
}

}  // namespace perilune::cr3bp
