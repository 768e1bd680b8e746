// The lunar kind's key reference (campaigns/key_reference.hpp): the numeric keys' meanings
// beside their table (kinds/lunar/lunar_inputs.cpp), the other keys with their defaults from
// a default LunarSettings and their names from the parser's choice tables.
#include "campaigns/key_reference.hpp"
#include "kinds/common/coverage_section.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/lunar/lunar_kind.hpp"

namespace perilune::lunar {
namespace {

using campaigns::KeyDoc;

const std::map<std::string, std::string>& numeric_meanings() {
  static const std::map<std::string, std::string> m = {
      {"orbit.a_km", "initial osculating semi-major axis"},
      {"orbit.e", "initial osculating eccentricity"},
      {"orbit.i_deg", "initial inclination to the frame's equator"},
      {"orbit.raan_deg", "initial right ascension of the ascending node"},
      {"orbit.argp_deg", "initial argument of periapsis"},
      {"orbit.mean_anomaly_deg", "initial mean anomaly"},
      {"orbit.frozen", "true (1): e and argp come from the frozen-orbit theory at the sample's a and i"},
      {"orbit.altitude_km", "a circular orbit's altitude above the mean radius, instead of a_km and e"},
      {"orbit.periapsis_altitude_km", "periapsis altitude, with apoapsis_altitude_km instead of a_km and e"},
      {"orbit.apoapsis_altitude_km", "apoapsis altitude, with periapsis_altitude_km instead of a_km and e"},
      {"gravity.degree", "the field's truncation degree (perilune validate warns below the degree the altitude needs)"},
      {"gravity.order", "the field's truncation order (default: the degree)"},
      {"integrator.tolerance", "rkf78's relative error tolerance per step (normalized units)"},
      {"integrator.max_steps", "a sample taking more steps ends as failed"},
      {"integrator.step_s", "the fixed step of the methods stormer and stormer_thrust"},
      {"integrator.absolute_tolerance", "error_control relative_state: the floor of the error scale (normalized units; 0: none)"},
      {"integrator.initial_step_s", "rkf78's first trial step"},
      {"integrator.max_step_s", "rkf78's longest step (0: no limit)"},
      {"perturbations.love_k2", "the degree-2 Love number of the solid tide"},
      {"spacecraft.mass_kg", "initial wet mass"},
      {"spacecraft.fuel_kg", "usable propellant"},
      {"spacecraft.thrust_mN", "low-thrust engine thrust (law liu2022)"},
      {"spacecraft.isp_s", "low-thrust engine specific impulse"},
      {"spacecraft.area_m2", "cannonball cross-section for solar radiation pressure"},
      {"spacecraft.cr", "radiation-pressure coefficient (1 absorber, 2 mirror)"},
      {"control.start_tolerance.a_km", "liu2022: thrusting starts when a leaves the reference by this much"},
      {"control.start_tolerance.e", "liu2022: thrusting starts when e leaves the reference by this much"},
      {"control.start_tolerance.i_deg", "liu2022: thrusting starts when i leaves the reference by this much"},
      {"control.stop_tolerance.a_km", "liu2022: thrusting stops when a is back within this"},
      {"control.stop_tolerance.e", "liu2022: thrusting stops when e is back within this"},
      {"control.stop_tolerance.i_deg", "liu2022: thrusting stops when i is back within this"},
      {"control.weights.a", "liu2022: weight of the a error in the thrust direction (0: 1 / start tolerance^2)"},
      {"control.weights.e", "liu2022: weight of the e error (0: 1 / start tolerance^2)"},
      {"control.weights.i", "liu2022: weight of the i error (0: 1 / start tolerance^2)"},
      {"control.h_ref_km", "deadband: the reference altitude (orbit.a_km follows it unless given)"},
      {"control.band_km", "deadband: the half band around h_ref_km"},
      {"control.altitude_radius_km", "deadband: the sphere altitudes are measured from"},
      {"control.goal_offset_km", "deadband: the corrector's goal is h_ref + offset (raised periapsis) or h_ref - offset (lowered apoapsis)"},
      {"control.corrector_tolerance_m", "deadband: the corrector's goal tolerance"},
      {"control.corrector_perturbation_mps", "deadband: the corrector's first finite-difference perturbation"},
      {"control.corrector_max_iterations", "deadband: the corrector's iteration limit"},
      {"control.burn_isp_s", "deadband: Isp of the impulsive burns (0: the mass does not change)"},
      {"control.burn_magnitude_sigma", "deadband: relative magnitude error of each burn (1 sigma)"},
      {"control.burn_pointing_sigma_deg", "deadband: pointing error of each burn off the velocity, per perpendicular axis (1 sigma)"},
      {"output.e_fraction_bound", "the bound of the e_below_fraction column (time with e below it, during maintenance)"},
      {"coverage.half_cone_deg", "the nadir sensor's half-cone (the swath)"},
      {"coverage.radius_km", "the sphere the swath and the station elevations are measured on"},
      {"coverage.mask_deg", "the stations' elevation mask"},
  };
  return m;
}

}  // namespace

std::vector<KeyDoc> LunarKind::key_docs() const {
  const LunarSettings d;
  auto yes_no = [](bool b) { return std::string(b ? "true" : "false"); };
  std::vector<KeyDoc> docs = campaigns::numeric_key_docs(keys(), numeric_meanings());
  const std::vector<KeyDoc> other = {
      {"epoch.utc", "string", "", d.epoch_utc, "ISO 8601 UTC, e.g. 2030-01-01T00:00:00", false, "the start of every flight"},
      {"epoch.leap_seconds", "string", "", d.leap_seconds, "warn, hold, error", false,
       "beyond ERFA's leap-second table: warn and hold the last TAI-UTC, hold silently, or refuse"},
      {"orbit.frame", "string", "", campaigns::choice_name(d.frame, kElementsFrames), campaigns::choice_list(kElementsFrames), false,
       "the frame the initial elements are given in"},
      {"orbit.frozen_model", "string", "", "the gravity model", "a zonal model file in the data path", false,
       "frozen = true: the field whose zonals the frozen-orbit theory uses"},
      {"orbit.frozen_degree", "integer", "", "every zonal", "[2, 3000]", false, "frozen = true: the theory's zonal truncation"},
      {"orbit.frozen_branch", "string", "", d.frozen_branch, "lowest_e, argp_90, argp_270", false,
       "frozen = true: which frozen orbit when an (a, i) has several"},
      {"orbit.frozen_correction", "string", "", d.frozen_correction, "none, averaged", false,
       "frozen = true: fly the theory's mean elements as osculating, or correct them by an averaging flight"},
      {"orbit.frozen_average_days", "number", "day", campaigns::number_text(d.frozen_average_days), "[1, 365]", false,
       "frozen_correction averaged: the window of each averaging flight"},
      {"gravity.model", "string", "", d.gravity_model, "a model in the data path (LP165P, GRGM900C, ...) or a file path", false,
       "the lunar gravity field"},
      {"gravity.surrogate", "string", "", d.surrogate, "none, grid", false,
       "grid: the field tabulated on a radial/angular grid over an altitude band and interpolated (much cheaper per step)"},
      {"gravity.surrogate_altitude_km", "array of 2 numbers", "km", "20 km to the highest initial apoapsis + 30 km",
       "[lowest, highest], -50 <= lowest < highest <= 5000", false, "the surrogate's altitude band"},
      {"gravity.surrogate_cache", "string", "", "$PERILUNE_CACHE, $XDG_CACHE_HOME/perilune, ~/.cache/perilune", "a directory", false,
       "where built surrogate tables are kept for the next campaign"},
      {"gravity.degree_check", "string", "", d.degree_check, "warn, accept", false,
       "accept: the degree is deliberately below what the altitude needs (no warning)"},
      {"perturbations.earth", "boolean", "", yes_no(d.earth), "true, false", false, "the Earth's point-mass third-body attraction"},
      {"perturbations.earth_j2", "boolean", "", yes_no(d.earth_j2), "true, false", false, "the Earth's J2 on the third-body term"},
      {"perturbations.sun", "boolean", "", yes_no(d.sun), "true, false", false, "the Sun's third-body attraction"},
      {"perturbations.ephemeris", "string", "", d.ephemeris, "erfa, de405", false, "where the Earth's and the Sun's positions come from"},
      {"perturbations.orientation", "string", "", d.orientation, "iau2009, de405", false, "the Moon's orientation model (body-fixed frame)"},
      {"perturbations.srp", "boolean", "", yes_no(d.srp), "true, false", false, "cannonball solar radiation pressure with the shadow model"},
      {"perturbations.solid_tide", "boolean", "", yes_no(d.solid_tide), "true, false", false, "the degree-2 solid tide raised by the Earth and the Sun"},
      {"integrator.method", "string", "", campaigns::choice_name(d.method, kIntegratorMethods), campaigns::choice_list(kIntegratorMethods),
       false, "adaptive Runge-Kutta-Fehlberg 7(8), or a fixed-step Stormer-Cowell multistep (stormer_thrust: with the thrust term)"},
      {"integrator.order", "integer", "", std::to_string(d.stormer_order), "6, 8, 10", false, "stormer_thrust: the multistep order"},
      {"integrator.error_control", "string", "", campaigns::choice_name(d.error_control, kErrorNorms), campaigns::choice_list(kErrorNorms),
       false, "rkf78's error norm"},
      {"control.law", "string", "", campaigns::choice_name(d.law, kControlLaws), campaigns::choice_list(kControlLaws), false,
       "the maintenance: none, low-thrust Lyapunov-style (liu2022), or impulsive apsis burns that keep an altitude band (deadband)"},
      {"control.weights", "string or table", "", "auto", "auto, optimize, or { a, e, i }", false,
       "liu2022's error weights: from the start tolerances, tuned ([tuning]), or given"},
      {"control.shadow", "string", "", campaigns::choice_name(d.shadow, kShadowModels), campaigns::choice_list(kShadowModels), false,
       "the eclipse model (no thrust in shadow; SRP off)"},
      {"control.prediction", "string", "", campaigns::choice_name(d.prediction, kApsisPredictions), campaigns::choice_list(kApsisPredictions),
       false, "deadband, trigger predicted: how the next apsis altitude is predicted"},
      {"control.trigger", "string", "", campaigns::choice_name(d.trigger, kApsisTriggers), campaigns::choice_list(kApsisTriggers), false,
       "deadband: test the predicted apsis altitude, or the one reached at the apsis"},
      {"control.max_maneuvers", "integer", "", std::to_string(d.max_maneuvers), "[1, 100000]", false,
       "deadband: the width of the per-burn result columns (more burns end the sample as failed)"},
      {"tuning.horizon_days", "number or string", "day", "auto", "auto, or (0, 36500]", false,
       "the objective's horizon: fuel used per maintained day over this flight"},
      {"tuning.budget", "integer", "", std::to_string(d.tuning.budget), "[4, 100000]", false, "candidate evaluations per tuned orbit"},
      {"tuning.optimizer", "string", "", d.tuning.optimizer, "pso, cmaes", false, "the pagmo optimizer"},
      {"tuning.per", "string", "", d.tuning.per, "orbit, sample", false, "tune once per distinct orbit, or for every sample"},
      {"tuning.log10_range", "number", "", campaigns::number_text(d.tuning.log10_range), "(0, 6]", false,
       "the search box: each weight within this many decades of its auto value"},
      {"output.altitude_histogram_km", "table", "km", "", "{ start, stop, step }, 1 to 10000 bins", false,
       "the bins of altitude_fraction (plus under- and overflow)"},
      {"output.altitude_histogram_km.start", "number", "km", campaigns::number_text(d.histogram.start_km), "finite", false, "the lowest edge"},
      {"output.altitude_histogram_km.stop", "number", "km", campaigns::number_text(d.histogram.stop_km), "> start", false, "the highest edge"},
      {"output.altitude_histogram_km.step", "number", "km", campaigns::number_text(d.histogram.step_km), "> 0, dividing stop - start", false,
       "the bin width"},
  };
  docs.insert(docs.end(), other.begin(), other.end());
  const std::vector<KeyDoc> coverage = kinds::coverage_key_docs();
  docs.insert(docs.end(), coverage.begin(), coverage.end());
  return docs;
}

}  // namespace perilune::lunar
