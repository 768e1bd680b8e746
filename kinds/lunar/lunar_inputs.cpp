#include "kinds/lunar/lunar_inputs.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "campaigns/key_table.hpp"
#include "kinds/lunar/lunar_kind.hpp"

namespace perilune::lunar {
namespace {

using KeyField = campaigns::KeyField<LunarInputs>;

#define KEY(sec, k, unit, field) {sec "." k, unit, &LunarInputs::field}
const KeyField kFields[] = {
    KEY("campaign", "max_days", "day", max_days),
    KEY("orbit", "a_km", "km", a_km),
    KEY("orbit", "e", "1", e),
    KEY("orbit", "i_deg", "degree", i_deg),
    KEY("orbit", "raan_deg", "degree", raan_deg),
    KEY("orbit", "argp_deg", "degree", argp_deg),
    KEY("orbit", "mean_anomaly_deg", "degree", mean_anomaly_deg),
    KEY("orbit", "frozen", "1", frozen),
    KEY("gravity", "degree", "1", degree),
    KEY("gravity", "order", "1", order),
    KEY("integrator", "tolerance", "1", tolerance),
    KEY("integrator", "max_steps", "1", max_steps),
    KEY("integrator", "step_s", "s", step_s),
    KEY("integrator", "absolute_tolerance", "1", absolute_tolerance),
    KEY("integrator", "initial_step_s", "s", initial_step_s),
    KEY("integrator", "max_step_s", "s", max_step_s),
    KEY("perturbations", "love_k2", "1", love_k2),
    KEY("spacecraft", "mass_kg", "kg", mass_kg),
    KEY("spacecraft", "fuel_kg", "kg", fuel_kg),
    KEY("spacecraft", "thrust_mN", "mN", thrust_mN),
    KEY("spacecraft", "isp_s", "s", isp_s),
    KEY("spacecraft", "area_m2", "m^2", area_m2),
    KEY("spacecraft", "cr", "1", cr),
    KEY("control", "start_tolerance.a_km", "km", start_a_km),
    KEY("control", "start_tolerance.e", "1", start_e),
    KEY("control", "start_tolerance.i_deg", "degree", start_i_deg),
    KEY("control", "stop_tolerance.a_km", "km", stop_a_km),
    KEY("control", "stop_tolerance.e", "1", stop_e),
    KEY("control", "stop_tolerance.i_deg", "degree", stop_i_deg),
    KEY("control", "weights.a", "km^-2", weight_a),
    KEY("control", "weights.e", "1", weight_e),
    KEY("control", "weights.i", "rad^-2", weight_i),
    KEY("control", "h_ref_km", "km", h_ref_km),
    KEY("control", "band_km", "km", band_km),
    KEY("control", "altitude_radius_km", "km", altitude_radius_km),
    KEY("control", "goal_offset_km", "km", goal_offset_km),
    KEY("control", "corrector_tolerance_m", "m", corrector_tolerance_m),
    KEY("control", "corrector_perturbation_mps", "m/s", corrector_perturbation_mps),
    KEY("control", "corrector_max_iterations", "1", corrector_max_iterations),
    KEY("control", "burn_isp_s", "s", burn_isp_s),
    KEY("control", "burn_magnitude_sigma", "1", burn_magnitude_sigma),
    KEY("control", "burn_pointing_sigma_deg", "degree", burn_pointing_sigma_deg),
    KEY("output", "e_fraction_bound", "1", e_fraction_bound),
    KEY("coverage", "half_cone_deg", "degree", coverage_half_cone_deg),
    KEY("coverage", "radius_km", "km", coverage_radius_km),
    KEY("coverage", "mask_deg", "degree", coverage_mask_deg),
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
