#pragma once
// The lunar kind's numeric inputs (one sample's values of the keys in lunar_keys()) and its
// campaign-wide settings (model names, law, frame, ...), as the kind reads them from a
// campaign file (kinds/lunar/lunar_kind.cpp).
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_parser.hpp"
#include "engine/error_control.hpp"
#include "models/deadband_strategy.hpp"
#include "models/shadow.hpp"
#include "kinds/common/coverage_section.hpp"

namespace perilune::lunar {

struct LunarInputs {
  double max_days = 365.0;
  double a_km = 1788.0, e = 0.001, i_deg = 0.0, raan_deg = 0.0, argp_deg = 0.0, mean_anomaly_deg = 0.0;
  // 1: e and argp come from the averaged zonal + Hill theory at this a and i (frozen
  // seeding, models/frozen/); dispersions of e and argp are offsets around the frozen values.
  double frozen = 0.0;
  double degree = 165, order = 165;
  double tolerance = 1e-10;
  double max_steps = 5e7;  // a sample taking more steps ends as failed
  double step_s = 12.0;    // method "stormer": the fixed step (its accuracy; tolerance unused)
  // error_control "relative_state": floor of the error scale (normalized units; 0: none).
  double absolute_tolerance = 0.0;
  double initial_step_s = 10.0;  // first trial step of rkf78
  double max_step_s = 0.0;       // longest step of rkf78 (0: no limit)
  // [perturbations] srp / solid_tide: the degree-2 Love number (grgm900c.tide: 0.024116).
  double love_k2 = 0.024116;
  double mass_kg = 100.0, fuel_kg = 10.0, thrust_mN = 20.0, isp_s = 1000.0;
  // Cannonball SRP: cross-section and coefficient (1 absorber, 2 mirror); 2 m^2 on the
  // default 100 kg is the station-keeping study's choice A/m = 0.02 m^2/kg.
  double area_m2 = 2.0, cr = 1.0;
  double start_a_km = 3.0, start_e = 0.0015, start_i_deg = 0.5;
  double stop_a_km = 1.0, stop_e = 0.0005, stop_i_deg = 0.1;
  double weight_a = 0.0, weight_e = 0.0, weight_i = 0.0;  // 0: auto (1 / start_tol^2)
  double e_fraction_bound = 4e-3;
  // [coverage] (kinds/lunar/lunar_coverage.hpp): the nadir camera's half-cone, the sphere the
  // swath and the elevations are measured on, the elevation mask of the stations.
  double coverage_half_cone_deg = 30.0, coverage_radius_km = 1737.4, coverage_mask_deg = 0.0;
  // law "deadband" (models/deadband_strategy.hpp): reference altitude and half band above a
  // sphere of altitude_radius_km, the corrector's goal tolerance, first perturbation and
  // iteration limit, the corrector's goal offset from h_ref (0: h_ref; -band_km: the crossed
  // band edge) and the Isp of the burns (0: no mass model).
  double h_ref_km = 50.0, band_km = 5.0, altitude_radius_km = 1737.4, goal_offset_km = 0.0;
  double corrector_tolerance_m = 1.0, corrector_perturbation_mps = 0.01, corrector_max_iterations = 100;
  double burn_isp_s = 0.0;
  // Execution errors of each burn (1 sigma): relative magnitude error and pointing error off
  // the velocity direction (each of the two perpendicular components), drawn per maneuver.
  double burn_magnitude_sigma = 0.0, burn_pointing_sigma_deg = 0.0;
  // Orbit by altitude above the reference sphere (models::constants::kRadiusMoon), instead of
  // a_km and e: a circular orbit a = R + altitude_km, or a = R + (h_p + h_a) / 2 and
  // e = (h_a - h_p) / (2 a) from the periapsis and apoapsis altitudes. NaN: not given.
  double altitude_km = std::numeric_limits<double>::quiet_NaN();
  double periapsis_altitude_km = std::numeric_limits<double>::quiet_NaN();
  double apoapsis_altitude_km = std::numeric_limits<double>::quiet_NaN();
};

// The key table (name, unit, default) in /inputs order, and the typed view of a scenario.
const std::vector<campaigns::NumericKey>& lunar_keys();
LunarInputs lunar_inputs(const campaigns::Scenario& s);
// Index of a lunar key in the table (for overrides such as tuned weights).
std::size_t lunar_key_index(const std::string& dotted);

// [tuning]: used when [control] weights = "optimize" (kinds/lunar/tuning.hpp).
struct TuningSpec {
  bool enabled = false;
  // Objective: fuel used per day over this horizon; horizon_auto (the default, horizon_days =
  // "auto") takes it per orbit from its nodal cycle (kinds/lunar/tuning_horizon.hpp).
  bool horizon_auto = true;
  double horizon_days = 30.0;
  int budget = 60;             // candidate evaluations per tuned orbit
  std::string optimizer = "pso";  // "pso" (generations evaluated in parallel) or "cmaes"
  std::string per = "orbit";      // once per grid point ("orbit") or per "sample"
  double log10_range = 2.0;    // search log10(W_k / W_k,auto) in [-range, +range]
};

struct HistogramSpec {
  double start_km = 40.0, stop_km = 60.0, step_km = 2.0;
  // n_bins + 1 edges including -inf and +inf for under/overflow.
  std::vector<double> edges() const;
};


// The named choices of the lunar kind's settings: each key's enumerators and their names in the
// campaign file and the results file (campaigns::CampaignParser::choice, choice_name).
enum class ControlLaw { kNone, kLiu2022, kDeadband };
enum class IntegratorMethod { kRkf78, kStormer, kStormerThrust };
// [orbit] frame: the axes the initial elements are given in (LunarModels::elements_to_icrf).
enum class ElementsFrame { kMoonEquatorEpoch, kIcrf, kMoonEquatorJ2000, kMoonFixedEpoch };
extern const campaigns::Choices<ControlLaw> kControlLaws;
extern const campaigns::Choices<IntegratorMethod> kIntegratorMethods;
// The orders "stormer_thrust" is built for (kinds/lunar/lunar_flight.hpp).
inline constexpr int kStormerThrustOrders[] = {6, 8, 10};
extern const campaigns::Choices<ElementsFrame> kElementsFrames;
extern const campaigns::Choices<engine::ErrorNorm> kErrorNorms;
extern const campaigns::Choices<models::ShadowModel> kShadowModels;
extern const campaigns::Choices<models::ApsisTrigger> kApsisTriggers;
extern const campaigns::Choices<models::ApsisPrediction> kApsisPredictions;

struct LunarSettings {
  std::string epoch_utc = "2030-01-01T00:00:00";
  // An epoch beyond ERFA's leap-second table (the 2030s): "warn" holds the last TAI-UTC and
  // says so once per run, "hold" holds it silently (the campaign states the assumption),
  // "error" refuses the campaign. The file records the choice and the offset either way.
  std::string leap_seconds = "warn";
  kinds::CoverageSettings coverage;  // [coverage]
  ElementsFrame frame = ElementsFrame::kMoonEquatorEpoch;
  std::string gravity_model = "LP165P";
  // [gravity] degree_check: "warn" (validate warns when the degree is below the converged one for
  // the orbit's altitude, kinds/lunar/degree_guidance.hpp) or "accept" (the campaign means it).
  std::string degree_check = "warn";
  // [gravity] surrogate = "grid": models/gravity_surrogate.hpp over the altitude band
  // (default: 20 km to the highest initial apoapsis + 30 km), cached in surrogate_cache
  // (default io::default_surrogate_cache_dir()).
  std::string surrogate = "none";
  std::optional<std::array<double, 2>> surrogate_altitude_km;
  std::string surrogate_cache;
  bool earth = true, earth_j2 = true, sun = true;
  bool srp = false, solid_tide = false;  // models/solar_radiation_pressure.hpp, models/solid_tide.hpp
  std::string ephemeris = "erfa";
  std::string orientation = "iau2009";
  IntegratorMethod method = IntegratorMethod::kRkf78;
  // [integrator] order of "stormer_thrust": the backward differences of its explicit Stormer /
  // Adams formulas (kStormerThrustOrders; ignored by the other methods, like step_s).
  int stormer_order = 6;
  engine::ErrorNorm error_control = engine::ErrorNorm::kMixed;  // "mixed" or "relative_state"
  ControlLaw law = ControlLaw::kNone;
  bool weights_given = false;
  bool order_given = false;  // [gravity] order absent: order = degree
  TuningSpec tuning;
  models::ShadowModel shadow = models::ShadowModel::kCylindrical;
  HistogramSpec histogram;
  // Frozen seeding: the zonal field of the theory (default: the campaign's gravity model),
  // its truncation (0: every zonal) and the branch when an (a, i) has several frozen orbits.
  std::string frozen_model;
  int frozen_degree = 0;
  std::string frozen_branch = "lowest_e";  // or "argp_90", "argp_270"
  // "none" (mean elements flown as osculating) or "averaged" (kinds/lunar/frozen_averaging.hpp),
  // with the averaging window of each flight.
  std::string frozen_correction = "none";
  double frozen_average_days = 30.0;
  // law "deadband": the trigger ("predicted" or "reached"), the apsis prediction
  // ("osculating", "propagate" or "mean") and the most maneuvers a sample records in
  // /results/maneuver_* (and /maneuvers).
  models::ApsisTrigger trigger = models::ApsisTrigger::kPredicted;
  models::ApsisPrediction prediction = models::ApsisPrediction::kOsculating;
  bool a_follows_h_ref = false;  // law deadband without orbit.a_km: a = altitude_radius_km + h_ref_km
  int max_maneuvers = 200;
};

}  // namespace perilune::lunar
