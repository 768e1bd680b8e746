#include "kinds/cr3bp/cr3bp_inputs.hpp"

#include <cmath>
#include <stdexcept>

#include "campaigns/key_table.hpp"
#include "kinds/cr3bp/cr3bp_kind.hpp"

namespace perilune::cr3bp {
namespace {

using KeyField = campaigns::KeyField<Cr3bpInputs>;

#define KEY(sec, k, unit, field) {sec "." k, unit, &Cr3bpInputs::field}
const KeyField kFields[] = {
    KEY("campaign", "max_days", "day", max_days),
    KEY("system", "mu", "1", mu),
    KEY("system", "du_km", "km", du_km),
    KEY("system", "gm_km3s2", "km^3/s^2", gm_km3s2),
    KEY("system", "r_earth_km", "km", r_earth_km),
    KEY("system", "r_moon_km", "km", r_moon_km),
    KEY("system", "escape_radius_du", "DU", escape_radius_du),
    KEY("initial", "x0", "DU", x0),
    KEY("initial", "c0", "DU^2/TU^2", c0),
    KEY("initial", "ydot_sign", "1", ydot_sign),
    KEY("initial", "x", "DU", x),
    KEY("initial", "y", "DU", y),
    KEY("initial", "z", "DU", z),
    KEY("initial", "vx", "DU/TU", vx),
    KEY("initial", "vy", "DU/TU", vy),
    KEY("initial", "vz", "DU/TU", vz),
    KEY("thrust", "a_lt", "DU/TU^2", a_lt),
    KEY("thrust", "alpha_deg", "degree", alpha_deg),
    KEY("thrust", "beta_deg", "degree", beta_deg),
    KEY("thrust", "exhaust_kms", "km/s", exhaust_kms),
    KEY("thrust", "mass_accel_mps2", "m/s^2", mass_accel_mps2),
    KEY("thrust", "flip_crossing", "1", flip_crossing),
    KEY("capture", "altitude_km", "km", capture_altitude_km),
    KEY("capture", "c_ballistic", "DU^2/TU^2", capture_c),
    KEY("capture", "angle_deg", "degree", capture_angle_deg),
    KEY("capture", "sense", "1", capture_sense),
    KEY("capture", "alpha_deg", "degree", capture_alpha_deg),
    KEY("capture", "days", "day", capture_days),
    KEY("escape", "alpha_deg", "degree", escape_alpha_deg),
    KEY("escape", "days", "day", escape_days),
    KEY("integrator", "tolerance", "1", tolerance),
    KEY("integrator", "max_steps", "1", max_steps),
    KEY("coverage", "radius_km", "km", coverage_radius_km),
    KEY("coverage", "mask_deg", "degree", coverage_mask_deg),
    KEY("coverage", "moon_orbit_inclination_deg", "degree", coverage_moon_orbit_inclination_deg),
    KEY("coverage", "obliquity_deg", "degree", coverage_obliquity_deg),
    KEY("coverage", "phase_deg", "degree", coverage_phase_deg),
    KEY("coverage", "step_tu", "TU", coverage_step_tu),
    KEY("coverage", "periods", "1", coverage_periods),
};
#undef KEY

}  // namespace

double Cr3bpInputs::tu_s() const { return std::sqrt(du_km * du_km * du_km / gm_km3s2); }

const std::vector<campaigns::NumericKey>& cr3bp_keys() {
  static const std::vector<campaigns::NumericKey> keys = campaigns::numeric_keys_of(kFields);
  return keys;
}

Cr3bpInputs cr3bp_inputs(const campaigns::Scenario& s) { return campaigns::inputs_of(kFields, s); }

std::size_t cr3bp_key_index(const std::string& dotted) { return campaigns::key_index_of(kFields, dotted); }

}  // namespace perilune::cr3bp
