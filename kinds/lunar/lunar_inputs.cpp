#include "kinds/lunar/lunar_inputs.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "campaigns/key_table.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "models/constants.hpp"

namespace perilune::lunar {
namespace {

using KeyField = campaigns::KeyField<LunarInputs>;

using campaigns::ValidRange;
const double kR = models::constants::kRadiusMoon;
#define KEY(sec, k, unit, field, range) {sec "." k, unit, &LunarInputs::field, range}
// Each key's valid range, checked for the base, every grid value and every dispersed draw
// (campaigns/valid_range.hpp); the checks across keys (order <= degree, fuel below mass, ...)
// and the initial state are LunarKind::check's and LunarKind::invalid_start's.
const KeyField kFields[] = {
    KEY("campaign", "max_days", "day", max_days, ValidRange::left_open(0, 36500)),
    KEY("orbit", "a_km", "km", a_km, ValidRange::open(kR, 1e6)),
    KEY("orbit", "e", "1", e, ValidRange::right_open(0, 1)),
    KEY("orbit", "i_deg", "degree", i_deg, ValidRange::closed(0, 180)),
    KEY("orbit", "raan_deg", "degree", raan_deg, ValidRange::closed(-1e6, 1e6)),
    KEY("orbit", "argp_deg", "degree", argp_deg, ValidRange::closed(-1e6, 1e6)),
    KEY("orbit", "mean_anomaly_deg", "degree", mean_anomaly_deg, ValidRange::closed(-1e6, 1e6)),
    KEY("orbit", "frozen", "1", frozen, ValidRange::closed(0, 1)),
    KEY("gravity", "degree", "1", degree, ValidRange::closed(0, 2000)),
    KEY("gravity", "order", "1", order, ValidRange::closed(0, 2000)),
    KEY("integrator", "tolerance", "1", tolerance, ValidRange::left_open(0, 1e-3)),
    KEY("integrator", "max_steps", "1", max_steps, ValidRange::closed(1, 1e12)),
    KEY("integrator", "step_s", "s", step_s, ValidRange::left_open(0, 600)),
    KEY("integrator", "absolute_tolerance", "1", absolute_tolerance, ValidRange::closed(0, 1e-3)),
    KEY("integrator", "initial_step_s", "s", initial_step_s, ValidRange::left_open(0, 86400)),
    KEY("integrator", "max_step_s", "s", max_step_s, ValidRange::closed(0, 86400)),
    KEY("perturbations", "love_k2", "1", love_k2, ValidRange::right_open(0, 2)),
    KEY("spacecraft", "mass_kg", "kg", mass_kg, ValidRange::above(0)),
    KEY("spacecraft", "fuel_kg", "kg", fuel_kg, ValidRange::at_least(0)),
    KEY("spacecraft", "thrust_mN", "mN", thrust_mN, ValidRange::at_least(0)),
    KEY("spacecraft", "isp_s", "s", isp_s, ValidRange::above(0)),
    KEY("spacecraft", "area_m2", "m^2", area_m2, ValidRange::at_least(0)),
    KEY("spacecraft", "cr", "1", cr, ValidRange::closed(0, 2)),
    KEY("control", "start_tolerance.a_km", "km", start_a_km, ValidRange::above(0)),
    KEY("control", "start_tolerance.e", "1", start_e, ValidRange::above(0)),
    KEY("control", "start_tolerance.i_deg", "degree", start_i_deg, ValidRange::above(0)),
    KEY("control", "stop_tolerance.a_km", "km", stop_a_km, ValidRange::above(0)),
    KEY("control", "stop_tolerance.e", "1", stop_e, ValidRange::above(0)),
    KEY("control", "stop_tolerance.i_deg", "degree", stop_i_deg, ValidRange::above(0)),
    KEY("control", "weights.a", "km^-2", weight_a, ValidRange::at_least(0)),
    KEY("control", "weights.e", "1", weight_e, ValidRange::at_least(0)),
    KEY("control", "weights.i", "rad^-2", weight_i, ValidRange::at_least(0)),
    KEY("control", "h_ref_km", "km", h_ref_km, ValidRange::open(0, 1e4)),
    KEY("control", "band_km", "km", band_km, ValidRange::above(0)),
    KEY("control", "altitude_radius_km", "km", altitude_radius_km, ValidRange::open(0, 1e4)),
    KEY("control", "goal_offset_km", "km", goal_offset_km, ValidRange::any()),
    KEY("control", "corrector_tolerance_m", "m", corrector_tolerance_m, ValidRange::above(0)),
    KEY("control", "corrector_perturbation_mps", "m/s", corrector_perturbation_mps, ValidRange::open(0, 100)),
    KEY("control", "corrector_max_iterations", "1", corrector_max_iterations, ValidRange::closed(2, 10000)),
    KEY("control", "burn_isp_s", "s", burn_isp_s, ValidRange::at_least(0)),
    KEY("control", "burn_magnitude_sigma", "1", burn_magnitude_sigma, ValidRange::right_open(0, 0.5)),
    KEY("control", "burn_pointing_sigma_deg", "degree", burn_pointing_sigma_deg, ValidRange::right_open(0, 30)),
    KEY("output", "e_fraction_bound", "1", e_fraction_bound, ValidRange::above(0)),
    KEY("coverage", "half_cone_deg", "degree", coverage_half_cone_deg, ValidRange::open(0, 90)),
    KEY("coverage", "radius_km", "km", coverage_radius_km, ValidRange::open(0, 1e5)),
    KEY("coverage", "mask_deg", "degree", coverage_mask_deg, ValidRange::right_open(-90, 90)),
    // Alternatives to a_km and e (optional: NaN until given; LunarKind::complete derives a, e).
    KEY("orbit", "altitude_km", "km", altitude_km, ValidRange::open(0, 1e6 - kR)),
    KEY("orbit", "periapsis_altitude_km", "km", periapsis_altitude_km, ValidRange::open(-kR, 1e6 - kR)),
    KEY("orbit", "apoapsis_altitude_km", "km", apoapsis_altitude_km, ValidRange::open(0, 1e6 - kR)),
};
#undef KEY

}  // namespace

const std::vector<campaigns::NumericKey>& lunar_keys() {
  static const std::vector<campaigns::NumericKey> keys = campaigns::numeric_keys_of(kFields);
  return keys;
}

LunarInputs lunar_inputs(const campaigns::Scenario& s) { return campaigns::inputs_of(kFields, s); }

std::size_t lunar_key_index(const std::string& dotted) { return campaigns::key_index_of(kFields, dotted); }

std::vector<double> HistogramSpec::edges() const {
  std::vector<double> e;
  e.push_back(-std::numeric_limits<double>::infinity());
  const long n = static_cast<long>(std::llround((stop_km - start_km) / step_km));
  for (long k = 0; k <= n; ++k) e.push_back(start_km + static_cast<double>(k) * step_km);
  e.push_back(std::numeric_limits<double>::infinity());
  return e;
}

const campaigns::Choices<ControlLaw> kControlLaws = {
    {"none", ControlLaw::kNone}, {"liu2022", ControlLaw::kLiu2022}, {"deadband", ControlLaw::kDeadband}};
const campaigns::Choices<IntegratorMethod> kIntegratorMethods = {
    {"rkf78", IntegratorMethod::kRkf78}, {"stormer", IntegratorMethod::kStormer}, {"stormer_thrust", IntegratorMethod::kStormerThrust}};
const campaigns::Choices<ElementsFrame> kElementsFrames = {{"moon_equator_epoch", ElementsFrame::kMoonEquatorEpoch},
                                                           {"icrf", ElementsFrame::kIcrf},
                                                           {"moon_equator_j2000", ElementsFrame::kMoonEquatorJ2000},
                                                           {"moon_fixed_epoch", ElementsFrame::kMoonFixedEpoch}};
const campaigns::Choices<engine::ErrorNorm> kErrorNorms = {{"mixed", engine::ErrorNorm::kMixed},
                                                           {"relative_state", engine::ErrorNorm::kStateRelative}};
const campaigns::Choices<models::ShadowModel> kShadowModels = {
    {"cylindrical", models::ShadowModel::kCylindrical}, {"conical", models::ShadowModel::kConical}, {"none", models::ShadowModel::kNone}};
const campaigns::Choices<models::ApsisTrigger> kApsisTriggers = {{"predicted", models::ApsisTrigger::kPredicted},
                                                                 {"reached", models::ApsisTrigger::kReached}};
const campaigns::Choices<models::ApsisPrediction> kApsisPredictions = {{"osculating", models::ApsisPrediction::kOsculating},
                                                                       {"propagate", models::ApsisPrediction::kPropagate},
                                                                       {"mean", models::ApsisPrediction::kMean}};

}  // namespace perilune::lunar
