#include "kinds/lunar/lunar_kind.hpp"

#include "kinds/registry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "campaigns/campaign_parser.hpp"
#include "engine/time_scales.hpp"
#include "io/results_file.hpp"
#include "kinds/lunar/frozen_averaging.hpp"
#include "kinds/lunar/lunar_columns.hpp"
#include "kinds/lunar/lunar_cost.hpp"
#include "kinds/lunar/degree_guidance.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_initial_state.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/common/frozen_seeding.hpp"
#include "kinds/lunar/tuning.hpp"
#include "models/constants.hpp"

namespace perilune::lunar {

using campaigns::Campaign;
using campaigns::CampaignParser;
using campaigns::Scenario;

std::vector<std::string> LunarKind::sections() const {
  return {"epoch", "orbit", "gravity", "perturbations", "integrator", "spacecraft", "control", "tuning", "coverage"};
}

std::vector<std::string> LunarKind::keys_in_section(const std::string& section) const {
  if (section == "output") return {"altitude_histogram_km", "e_fraction_bound"};
  return {};
}

namespace {

// [epoch]: the start (UTC) and what to do beyond ERFA's leap-second table.
void parse_epoch_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& /*s*/) {
  p.check_keys(tb, "epoch", {"utc", "leap_seconds"});
  if (auto* n = tb.get("utc")) {
    c.epoch_utc = p.string(*n, "epoch.utc");
    p.note("epoch.utc", n->source());
  }
  if (auto* n = tb.get("leap_seconds")) c.leap_seconds = p.string(*n, "epoch.leap_seconds", {"warn", "hold", "error"});
}

// [orbit]: the initial elements, their frame, and frozen seeding.
void parse_orbit_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  p.check_keys(tb, "orbit", {"frame", "a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg", "frozen",
                             "frozen_model", "frozen_degree", "frozen_branch", "frozen_correction", "frozen_average_days",
                             "altitude_km", "periapsis_altitude_km", "apoapsis_altitude_km"});
  if (auto* n = tb.get("frame")) c.frame = p.choice(*n, "orbit.frame", kElementsFrames);
  p.read_numerics(tb, "orbit", {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg", "altitude_km",
                                "periapsis_altitude_km", "apoapsis_altitude_km"}, s);
  if (auto* n = tb.get("frozen")) s[lunar_key_index("orbit.frozen")] = kinds::parse_frozen_flag(*n, p);
  if (auto* n = tb.get("frozen_model")) c.frozen_model = p.string(*n, "orbit.frozen_model");
  if (auto* n = tb.get("frozen_degree")) c.frozen_degree = static_cast<int>(p.integer(*n, "orbit.frozen_degree", 2, 3000));
  if (auto* n = tb.get("frozen_branch")) c.frozen_branch = p.string(*n, "orbit.frozen_branch", {"lowest_e", "argp_90", "argp_270"});
  if (auto* n = tb.get("frozen_correction")) c.frozen_correction = p.string(*n, "orbit.frozen_correction", {"none", "averaged"});
  if (auto* n = tb.get("frozen_average_days")) {
    c.frozen_average_days = p.number(*n, "orbit.frozen_average_days");
    if (!(c.frozen_average_days >= 1.0 && c.frozen_average_days <= 365.0))
      p.fail(n->source(), "orbit.frozen_average_days", "must be in [1, 365] days");
  }
}

// [gravity]: the field, its truncation, and the surrogate.
void parse_gravity_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  p.check_keys(tb, "gravity", {"model", "degree", "order", "surrogate", "surrogate_altitude_km", "surrogate_cache", "degree_check"});
  if (auto* n = tb.get("model")) c.gravity_model = p.string(*n, "gravity.model");
  if (auto* n = tb.get("degree_check")) c.degree_check = p.string(*n, "gravity.degree_check", {"warn", "accept"});
  if (auto* n = tb.get("surrogate")) c.surrogate = p.string(*n, "gravity.surrogate", {"none", "grid"});
  if (auto* n = tb.get("surrogate_cache")) c.surrogate_cache = p.string(*n, "gravity.surrogate_cache");
  if (auto* n = tb.get("surrogate_altitude_km")) {
    const toml::array* arr = n->as_array();
    if (!arr || arr->size() != 2)
      p.fail(n->source(), "gravity.surrogate_altitude_km", "expected [lowest, highest] altitude in km, e.g. [20.0, 90.0]");
    const double lo = p.number((*arr)[0], "gravity.surrogate_altitude_km");
    const double hi = p.number((*arr)[1], "gravity.surrogate_altitude_km");
    if (!(lo >= -50.0 && hi > lo && hi <= 5000.0))
      p.fail(n->source(), "gravity.surrogate_altitude_km", "need -50 <= lowest < highest <= 5000 km");
    c.surrogate_altitude_km = {lo, hi};
  }
  if (tb.get("degree")) p.read_numeric(tb, "gravity", "degree", s);
  if (tb.get("order")) {
    p.read_numeric(tb, "gravity", "order", s);
    c.order_given = true;
  }
}

// [perturbations]: third bodies, their ephemeris and orientation, SRP and the solid tide.
void parse_perturbations_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  p.check_keys(tb, "perturbations", {"earth", "earth_j2", "sun", "ephemeris", "orientation", "srp", "solid_tide", "love_k2"});
  if (auto* n = tb.get("earth")) c.earth = p.boolean(*n, "perturbations.earth");
  if (auto* n = tb.get("srp")) c.srp = p.boolean(*n, "perturbations.srp");
  if (auto* n = tb.get("solid_tide")) c.solid_tide = p.boolean(*n, "perturbations.solid_tide");
  p.read_numerics(tb, "perturbations", {"love_k2"}, s);
  if (auto* n = tb.get("earth_j2")) c.earth_j2 = p.boolean(*n, "perturbations.earth_j2");
  if (auto* n = tb.get("sun")) c.sun = p.boolean(*n, "perturbations.sun");
  if (auto* n = tb.get("ephemeris")) c.ephemeris = p.string(*n, "perturbations.ephemeris", {"erfa", "de405"});
  if (auto* n = tb.get("orientation")) c.orientation = p.string(*n, "perturbations.orientation", {"iau2009", "de405"});
}

// [integrator]: method, tolerances and steps.
void parse_integrator_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  p.check_keys(tb, "integrator", {"method", "tolerance", "max_steps", "step_s", "error_control", "absolute_tolerance",
                                  "initial_step_s", "max_step_s", "order"});
  if (auto* n = tb.get("method")) c.method = p.choice(*n, "integrator.method", kIntegratorMethods);
  if (auto* n = tb.get("order")) {
    c.stormer_order = static_cast<int>(p.integer(*n, "integrator.order", 6, 10));
    if (std::find(std::begin(kStormerThrustOrders), std::end(kStormerThrustOrders), c.stormer_order) == std::end(kStormerThrustOrders))
      p.fail(n->source(), "integrator.order", "must be 6, 8 or 10 (the orders \"stormer_thrust\" is built for)");
  }
  if (auto* n = tb.get("error_control")) c.error_control = p.choice(*n, "integrator.error_control", kErrorNorms);
  p.read_numerics(tb, "integrator", {"tolerance", "max_steps", "step_s", "absolute_tolerance", "initial_step_s", "max_step_s"}, s);
}

// [spacecraft]: mass, fuel, thrust, Isp and the SRP cross-section.
void parse_spacecraft_section(const toml::table& tb, CampaignParser& p, LunarSettings& /*c*/, Scenario& s) {
  p.check_keys(tb, "spacecraft", {"mass_kg", "fuel_kg", "thrust_mN", "isp_s", "area_m2", "cr"});
  p.read_numerics(tb, "spacecraft", {"mass_kg", "fuel_kg", "thrust_mN", "isp_s", "area_m2", "cr"}, s);
}

// [control]: the maintenance law and its keys (liu2022 tolerances and weights, deadband band and corrector).
void parse_control_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  p.check_keys(tb, "control", {"law", "start_tolerance", "stop_tolerance", "weights", "shadow", "h_ref_km", "band_km",
                               "altitude_radius_km", "corrector_tolerance_m", "corrector_perturbation_mps",
                               "corrector_max_iterations", "burn_isp_s", "burn_magnitude_sigma", "burn_pointing_sigma_deg",
                               "prediction", "trigger", "goal_offset_km", "max_maneuvers"});
  if (auto* n = tb.get("law")) c.law = p.choice(*n, "control.law", kControlLaws);
  p.read_numerics(tb, "control", {"h_ref_km", "band_km", "altitude_radius_km", "goal_offset_km", "corrector_tolerance_m",
                                  "corrector_perturbation_mps", "corrector_max_iterations", "burn_isp_s",
                                  "burn_magnitude_sigma", "burn_pointing_sigma_deg"}, s);
  if (auto* n = tb.get("prediction")) c.prediction = p.choice(*n, "control.prediction", kApsisPredictions);
  if (auto* n = tb.get("trigger")) c.trigger = p.choice(*n, "control.trigger", kApsisTriggers);
  if (auto* n = tb.get("max_maneuvers")) c.max_maneuvers = static_cast<int>(p.integer(*n, "control.max_maneuvers", 1, 100000));
  if (auto* n = tb.get("shadow")) c.shadow = p.choice(*n, "control.shadow", kShadowModels);
  for (const char* tol : {"start_tolerance", "stop_tolerance"}) {
    if (auto* n = tb.get(tol)) {
      const std::string sec = std::string("control.") + tol;
      const auto& tt = p.table(*n, sec);
      p.check_keys(tt, sec, {"a_km", "e", "i_deg"});
      for (const char* k : {"a_km", "e", "i_deg"})
        if (tt.get(k)) p.read_numeric(tt, "control", k, s, std::string(tol) + "." + k);
    }
  }
  if (auto* n = tb.get("weights")) {
    if (n->is_string()) {
      c.tuning.enabled = p.string(*n, "control.weights", {"auto", "optimize"}) == "optimize";
    } else {
      const auto& tt = p.table(*n, "control.weights");
      p.check_keys(tt, "control.weights", {"a", "e", "i"});
      for (const char* k : {"a", "e", "i"}) {
        if (!tt.get(k)) p.fail(n->source(), "control.weights", "give all of a, e, i (or \"auto\")");
        p.read_numeric(tt, "control", k, s, std::string("weights.") + k);
      }
      c.weights_given = true;
    }
  }
}

// [tuning]: the liu2022 weight optimizer (needs weights = "optimize").
void parse_tuning_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& /*s*/) {
  p.check_keys(tb, "tuning", {"horizon_days", "budget", "optimizer", "per", "log10_range"});
  if (auto* n = tb.get("horizon_days")) {
    if (n->is_string()) {
      if (p.string(*n, "tuning.horizon_days") != "auto")
        p.fail(n->source(), "tuning.horizon_days", "must be \"auto\" or a number of days in (0, 36500]");
    } else {
      c.tuning.horizon_auto = false;
      c.tuning.horizon_days = p.number(*n, "tuning.horizon_days");
      if (!(c.tuning.horizon_days > 0 && c.tuning.horizon_days <= 36500))
        p.fail(n->source(), "tuning.horizon_days", "must be \"auto\" or a number of days in (0, 36500]");
    }
  }
  if (auto* n = tb.get("budget")) {
    if (!n->is_integer() || *n->value<int64_t>() < 4 || *n->value<int64_t>() > 100000)
      p.fail(n->source(), "tuning.budget", "expected an integer number of evaluations in [4, 100000]");
    c.tuning.budget = static_cast<int>(*n->value<int64_t>());
  }
  if (auto* n = tb.get("optimizer")) c.tuning.optimizer = p.string(*n, "tuning.optimizer", {"pso", "cmaes"});
  if (auto* n = tb.get("per")) c.tuning.per = p.string(*n, "tuning.per", {"orbit", "sample"});
  if (auto* n = tb.get("log10_range")) {
    c.tuning.log10_range = p.number(*n, "tuning.log10_range");
    if (!(c.tuning.log10_range > 0 && c.tuning.log10_range <= 6)) p.fail(n->source(), "tuning.log10_range", "must be in (0, 6]");
  }
  if (!c.tuning.enabled) p.fail(tb.source(), "tuning", "[tuning] needs [control] weights = \"optimize\"");
}

// [output]: the altitude histogram and the e-fraction bound (the generic keys are the engine's).
void parse_output_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  if (auto* n = tb.get("altitude_histogram_km")) {
    const auto& tt = p.table(*n, "output.altitude_histogram_km");
    p.check_keys(tt, "output.altitude_histogram_km", {"start", "stop", "step"});
    if (auto* v = tt.get("start")) c.histogram.start_km = p.number(*v, "output.altitude_histogram_km.start");
    if (auto* v = tt.get("stop")) c.histogram.stop_km = p.number(*v, "output.altitude_histogram_km.stop");
    if (auto* v = tt.get("step")) c.histogram.step_km = p.number(*v, "output.altitude_histogram_km.step");
    const double nb = (c.histogram.stop_km - c.histogram.start_km) / c.histogram.step_km;
    if (!(c.histogram.step_km > 0) || !(nb >= 1) || std::abs(nb - std::round(nb)) > 1e-9 || nb > 10000)
      p.fail(n->source(), "output.altitude_histogram_km", "needs step > 0 and (stop - start) a whole multiple of step (1..10000 bins)");
  }
  if (tb.get("e_fraction_bound")) p.read_numeric(tb, "output", "e_fraction_bound", s);
}

// [coverage]: the swath and ground-station visibility of the flown orbit.
void parse_coverage_section(const toml::table& tb, CampaignParser& p, LunarSettings& c, Scenario& s) {
  const std::vector<std::string> leaves = {"half_cone_deg", "radius_km", "mask_deg"};
  kinds::parse_coverage_section(tb, p, c.coverage, leaves);
  p.read_numerics(tb, "coverage", leaves, s);
  if (c.coverage.satellites != 1)
    p.fail(tb.get("satellites")->source(), "coverage.satellites",
           "must be 1 for kind lunar: a flown orbit is not periodic, so no constellation is phased on it");
  if (!c.coverage.swath && !c.coverage.visibility())
    p.fail(tb.source(), "coverage", "asks for nothing: set swath = true, stations or grid_deg");
}

}  // namespace

void LunarKind::parse(const toml::table& root, CampaignParser& p, Scenario& s) {
  LunarSettings& c = settings_;
  if (auto* t = root.get("epoch")) parse_epoch_section(p.table(*t, "epoch"), p, c, s);
  if (auto* t = root.get("orbit")) parse_orbit_section(p.table(*t, "orbit"), p, c, s);
  // A circular orbit by altitude, given in [orbit], [grid] or [dispersion]: its base e is 0.
  auto names_key = [&](const char* section, const char* key) {
    const toml::node* t = root.get(section);
    return t && t->is_table() && t->as_table()->get(key);
  };
  if (names_key("orbit", "altitude_km") || names_key("grid", "orbit.altitude_km") || names_key("dispersion", "orbit.altitude_km"))
    if (!p.was_read("orbit.e")) s[lunar_key_index("orbit.e")] = 0.0;

  const std::size_t degree = lunar_key_index("gravity.degree"), order = lunar_key_index("gravity.order");
  if (auto* t = root.get("gravity")) parse_gravity_section(p.table(*t, "gravity"), p, c, s);
  if (!c.order_given) s[order] = s[degree];

  if (auto* t = root.get("perturbations")) parse_perturbations_section(p.table(*t, "perturbations"), p, c, s);
  if (auto* t = root.get("integrator")) parse_integrator_section(p.table(*t, "integrator"), p, c, s);
  if (auto* t = root.get("spacecraft")) parse_spacecraft_section(p.table(*t, "spacecraft"), p, c, s);
  if (auto* t = root.get("control")) parse_control_section(p.table(*t, "control"), p, c, s);
  if (auto* t = root.get("tuning")) parse_tuning_section(p.table(*t, "tuning"), p, c, s);
  if (c.tuning.enabled && c.law != ControlLaw::kLiu2022) p.fail({}, "control.weights", "\"optimize\" needs law = \"liu2022\"");
  // Deadband orbits start on their reference altitude: a follows h_ref (and the sphere's
  // radius) unless orbit.a_km is given, so a [grid] over control.h_ref_km moves the orbit.
  c.a_follows_h_ref = c.law == ControlLaw::kDeadband && !p.was_read("orbit.a_km") && !p.was_read("orbit.altitude_km") &&
                      !p.was_read("orbit.periapsis_altitude_km");

  if (auto* t = root.get("output")) parse_output_section(p.table(*t, "output"), p, c, s);
  if (auto* t = root.get("coverage")) parse_coverage_section(p.table(*t, "coverage"), p, c, s);
  complete(s);
  // Built once: every sample's row is laid out by it (building it per sample cost more than
  // flying a short sample).
  io::ResultSchema schema = lunar_schema(settings_.histogram, settings_.law == ControlLaw::kDeadband ? settings_.max_maneuvers : 0, settings_.law);
  kinds::add_coverage_columns(c.coverage, schema, s[lunar_key_index("campaign.max_days")]);
  schema_ = std::make_shared<const io::ResultSchema>(std::move(schema));
}

void LunarKind::complete(Scenario& s) const {
  if (!settings_.order_given) s[lunar_key_index("gravity.order")] = s[lunar_key_index("gravity.degree")];
  if (settings_.a_follows_h_ref)
    s[lunar_key_index("orbit.a_km")] = s[lunar_key_index("control.altitude_radius_km")] + s[lunar_key_index("control.h_ref_km")];
  orbit_from_altitudes(s);
}

std::vector<std::string> LunarKind::linked_keys() const {
  std::vector<std::string> k(std::begin(kAltitudeKeys), std::end(kAltitudeKeys));
  k.push_back("gravity.degree");
  if (settings_.a_follows_h_ref) k.insert(k.end(), {"control.h_ref_km", "control.altitude_radius_km"});
  return k;
}

std::string LunarKind::invalid_start(const Campaign& c, const Scenario& s) const {
  return lunar_start_problem(
      lunar_inputs(s), [&](const std::string& key) { return c.value_origin(s, key); },
      [&](const std::string& key) { return c.is_dispersed(key); });
}

// The checks across keys and of integrality; each key's own range is in its table
// (lunar_inputs.cpp) and checked by the parser before this.
void LunarKind::check(const Scenario& sc, const CampaignParser& p) const {
  const LunarInputs x = lunar_inputs(sc);
  auto req = [&](bool ok, const char* key, const std::string& msg) { p.require(ok, key, msg); };
  auto integral = [](double v) { return v == std::floor(v); };
  const std::string start = lunar_start_problem(
      x, [&](const std::string& key) { return key + " = " + campaigns::number_text(sc[lunar_key_index(key)]); },
      [](const std::string&) { return false; });
  req(start.empty(), std::isnan(x.altitude_km) ? (std::isnan(x.periapsis_altitude_km) ? "orbit.a_km" : "orbit.periapsis_altitude_km") : "orbit.altitude_km", start);
  req(std::isnan(x.periapsis_altitude_km) == std::isnan(x.apoapsis_altitude_km), "orbit.periapsis_altitude_km",
      "give orbit.periapsis_altitude_km and orbit.apoapsis_altitude_km together");
  req(std::isnan(x.periapsis_altitude_km) || x.apoapsis_altitude_km >= x.periapsis_altitude_km, "orbit.apoapsis_altitude_km",
      "must be at or above orbit.periapsis_altitude_km");
  req(x.frozen == 0.0 || x.frozen == 1.0, "orbit.frozen", "must be true/false (or 1/0)");
  req(x.frozen == 0.0 || (x.i_deg > 0.0 && x.i_deg < 180.0), "orbit.frozen", "frozen seeding needs 0 < i_deg < 180");
  req(integral(x.degree), "gravity.degree", "must be an integer in [0, 2000]");
  req(x.order <= x.degree && integral(x.order), "gravity.order", "must be an integer in [0, degree]");
  req(x.max_step_s == 0 || x.max_step_s >= x.initial_step_s, "integrator.max_step_s",
      "must be 0 (no limit) or in [initial_step_s, 86400] seconds");
  req(x.fuel_kg < x.mass_kg, "spacecraft.fuel_kg", "must be >= 0 and below mass_kg");
  req(x.stop_a_km <= x.start_a_km && x.stop_e <= x.start_e && x.stop_i_deg <= x.start_i_deg, "control.stop_tolerance",
      "each stop tolerance must not exceed its start tolerance (hysteresis)");
  req(!settings_.weights_given || (x.weight_a > 0 && x.weight_e > 0 && x.weight_i > 0), "control.weights", "weights must be positive");
  req(x.band_km < x.h_ref_km + x.altitude_radius_km, "control.band_km", "must be positive and below h_ref_km + altitude_radius_km");
  req(std::abs(x.goal_offset_km) <= x.band_km, "control.goal_offset_km", "must be within [-band_km, band_km] (0: h_ref; -band_km: the crossed edge)");
  req(integral(x.corrector_max_iterations), "control.corrector_max_iterations", "must be an integer in [2, 10000]");
}

// The orbit is given one way: a and e, the circular altitude, or the apsis altitudes; two
// forms are refused naming both keys.
void LunarKind::check_campaign(const Campaign& c, const CampaignParser& p) const {
  // Read in [orbit] or [grid] (grid keys are noted as read), or dispersed.
  auto given = [&](const std::string& key) { return p.was_read(key) || c.is_dispersed(key); };
  const bool frozen = c.base[lunar_key_index("orbit.frozen")] == 1.0;
  const char* apsis = given("orbit.periapsis_altitude_km") ? "orbit.periapsis_altitude_km"
                      : given("orbit.apoapsis_altitude_km") ? "orbit.apoapsis_altitude_km" : nullptr;
  const char* circular = given("orbit.altitude_km") ? "orbit.altitude_km" : nullptr;
  auto refuse = [&](const char* a, const char* b) {
    p.fail_at(b, std::string(a) + " and " + b + " both give the orbit: give a_km and e, or altitude_km (circular), or "
                                                "periapsis_altitude_km and apoapsis_altitude_km");
  };
  if (circular && apsis) refuse(circular, apsis);
  for (const char* by_altitude : {circular, apsis}) {
    if (!by_altitude) continue;
    if (given("orbit.a_km")) refuse("orbit.a_km", by_altitude);
    // A circular altitude sets e = 0: a dispersion of e adds eccentricity around it.
    if (by_altitude == circular ? p.was_read("orbit.e") : given("orbit.e")) refuse("orbit.e", by_altitude);
  }
  if (apsis && frozen) p.fail_at(apsis, "frozen seeding sets e itself: give orbit.altitude_km (or orbit.a_km) with frozen = true");
  if (settings_.a_follows_h_ref && c.is_dispersed("orbit.a_km") && (c.is_dispersed("control.h_ref_km") || c.is_dispersed("control.altitude_radius_km")))
    p.fail_at("orbit.a_km", "orbit.a_km follows control.h_ref_km here (law deadband without orbit.a_km): disperse one of them, not both");
}


io::ResultSchema LunarKind::schema(const Campaign& c) const {
  if (schema_) return *schema_;
  io::ResultSchema s = lunar_schema(settings_.histogram, settings_.law == ControlLaw::kDeadband ? settings_.max_maneuvers : 0, settings_.law);
  kinds::add_coverage_columns(settings_.coverage, s, c.horizon_days);
  return s;
}

io::ResultSchema LunarKind::every_column_schema(const Campaign& c) const {
  io::ResultSchema s = lunar_schema_of_every_law(settings_.histogram, settings_.max_maneuvers);
  kinds::add_coverage_columns(settings_.coverage, s, c.horizon_days);
  return s;
}

std::vector<std::string> LunarKind::default_trajectory() const {
  return {"altitude_km", "a_km", "e", "i_deg", "raan_deg", "argp_deg"};
}

campaigns::StatisticsSpec LunarKind::statistics() const {
  campaigns::StatisticsSpec s;
  s.metrics = {"lifetime_days"};
  if (settings_.law != ControlLaw::kNone) s.metrics.insert(s.metrics.end(), {"maintenance_days", "fuel_used_kg"});
  // Impulsive maintenance: the budget is the quantity a dispersion campaign asks about.
  if (settings_.law == ControlLaw::kDeadband) s.metrics.insert(s.metrics.end(), {"total_delta_v_mps", "maneuver_count"});
  for (const std::string& m : kinds::coverage_metrics(settings_.coverage)) s.metrics.push_back(m);
  s.proportions.push_back({"impacted", [](const io::SampleRow& r, const io::ResultSchema&) { return r.status == io::SampleStatus::kImpact; }, true});
  if (settings_.law != ControlLaw::kNone)
    s.proportions.push_back({"impacted_with_fuel_left", [](const io::SampleRow& r, const io::ResultSchema& sc) {
                               return r.status == io::SampleStatus::kImpact && r.get(sc, "maintenance_days") > 0 &&
                                      std::isnan(r.get(sc, "fuel_depleted_days"));
                             }});
  s.survival_column = "lifetime_days";
  s.group_key = "spacecraft.thrust_mN";
  s.group_scale = "thrust_level_mN";
  s.group_dataset = "survival_by_thrust";
  return s;
}

double LunarKind::relative_cost(const Campaign&, const Scenario& sc) const {
  const LunarInputs s = lunar_inputs(sc);
  return s.max_days * (s.degree + 2.0) * (s.degree + 2.0) * std::pow(1e-10 / s.tolerance, 0.125);
}

double LunarKind::core_seconds(const Campaign& c, const Scenario& sc) const {
  const LunarInputs s = lunar_inputs(sc);
  const double flight = flight_core_seconds(settings_, s);
  // Weight tuning: `budget` propagations of the horizon per tuned orbit, shared out over the
  // orbit's samples. The "auto" horizon (tuning_horizon.hpp) is at most 33 days for prograde
  // and polar orbits below ~130 km; retrograde ones are bounded by its 365-day cap.
  double tuning = 0.0;
  if (settings_.tuning.enabled) {
    const double horizon = !settings_.tuning.horizon_auto ? settings_.tuning.horizon_days : s.i_deg <= 90.0 ? 33.0 : 365.0;
    const double share = settings_.tuning.per == "sample" ? 1.0 : 1.0 / static_cast<double>(c.dispersion.samples_per_point);
    tuning = settings_.tuning.budget * horizon / s.max_days * flight * share;
  }
  return flight + tuning;
}

std::vector<std::string> LunarKind::campaign_warnings(const Campaign& c) const {
  // The lowest initial periapsis altitude of the campaign's grid points (a dispersion moves
  // samples around it).
  double lowest = std::numeric_limits<double>::infinity();
  int degree = 0;
  for (std::size_t g = 0; g < c.grid_point_count(); ++g) {
    const LunarInputs x = lunar_inputs(c.grid_point(g));
    lowest = std::min(lowest, x.a_km * (1.0 - x.e) - models::constants::kRadiusMoon);
    degree = std::max(degree, static_cast<int>(x.degree));
  }
  if (!std::isfinite(lowest) || settings_.degree_check == "accept") return {};
  const DegreeGuidance& g = degree_guidance_for(lowest);
  const bool maintained = settings_.law != ControlLaw::kNone;
  const int needed = maintained ? g.maintained : g.uncontrolled;
  if (degree >= needed) return {};
  std::ostringstream o;
  o.precision(3);
  o << "gravity degree " << degree << " is below " << needed << ", the degree from which the "
    << (maintained ? "maintained time" : "uncontrolled lifetime") << " of orbits at " << g.altitude_km
    << " km changes by at most 5 % against degree 165 (docs/models.md, \"Which degree an altitude needs\"); this campaign starts as low as "
    << lowest << " km" << (lowest < kDegreeGuidance[0].altitude_km ? ", below the table's lowest altitude" : "")
    << " (state [gravity] degree_check = \"accept\" when the lower degree is meant)";
  return {o.str()};
}

std::string LunarKind::cost_assumptions(const Campaign& c) const {
  const LunarInputs s = lunar_inputs(c.base);
  std::string a = "degree " + campaigns::number_text(s.degree) + ", " + campaigns::choice_name(settings_.method, kIntegratorMethods) +
                  (settings_.surrogate == "grid" ? ", gravity surrogate" : ", exact field") + ", law " +
                  campaigns::choice_name(settings_.law, kControlLaws) + "; ";
  a += settings_.law == ControlLaw::kNone
           ? "each sample flies the typical lifetime of an uncontrolled orbit of its periapsis altitude and inclination (at "
             "most max_days; one orbit's lifetime can differ by a factor 3)"
           : "each sample flies to its max_days (impacts before it are not predicted)";
  if (settings_.tuning.enabled) a += "; weight tuning included";
  return a + "; samples that fail without flying cost nothing (kinds/lunar/lunar_cost.hpp)";
}

std::unique_ptr<campaigns::KindModels> LunarKind::build_models(const Campaign& c, const io::DataPath& data, bool build) const {
  return std::make_unique<LunarModels>(c, settings_, data, build);
}

std::vector<io::FixedDataset> LunarKind::prepare(Campaign& c, const campaigns::KindModels& m, int threads, std::ostream& log,
                                                 const std::atomic<bool>* cancel) const {
  const LunarModels& lm = dynamic_cast<const LunarModels&>(m);
  if (lm.frozen_theory()) {
    kinds::seed_frozen(c, *lm.frozen_theory(), settings_.frozen_branch, log);
    if (settings_.frozen_correction == "averaged")
      correct_frozen_by_averaging(c, lm, *lm.frozen_theory(), settings_.frozen_branch, {settings_.frozen_average_days, 6, 1e-6},
                                  log, cancel);
  }
  if (!settings_.tuning.enabled) return {};
  return tuning_datasets(tune_campaign(c, lm, threads, log, cancel));
}

void LunarKind::finish(const Campaign& c, const std::filesystem::path& results, std::ostream& /*log*/) const {
  if (settings_.law != ControlLaw::kDeadband) return;
  // The maneuver log: one row per burn of every final sample, pandas reads it in one call
  // (pd.DataFrame({k: f["maneuvers"][k][...] for k in f["maneuvers"]})).
  const io::ResultSchema sc = schema(c);
  const io::ResultsContents rc = io::read_results(results, sc, false);
  engine::Epoch epoch = engine::epoch_from_utc_iso(settings_.epoch_utc);
  io::TableColumn sample{"sample", "1", "sample index", false, {}, {}}, utc{"epoch_utc", "", "UTC epoch of the burn", true, {}, {}};
  io::TableColumn apsis{"apsis", "", "apoapsis or periapsis", true, {}, {}}, dv{"delta_v_mps", "m/s", "signed, along the velocity", false, {}, {}};
  io::TableColumn it{"iterations", "1", "corrector iterations", false, {}, {}}, alt{"achieved_altitude_km", "km", "altitude reached at the targeted apsis", false, {}, {}};
  io::TableColumn day{"t_days", "day", "days since the campaign epoch", false, {}, {}};
  io::TableColumn planned{"planned_delta_v_mps", "m/s", "the corrector's burn before execution errors", false, {}, {}};
  const std::size_t ot = sc.offset("maneuver_t_days"), od = sc.offset("maneuver_dv_mps"), oa = sc.offset("maneuver_apsis");
  const std::size_t oi = sc.offset("maneuver_iterations"), oh = sc.offset("maneuver_altitude_km");
  const std::size_t op = sc.offset("maneuver_planned_dv_mps");
  const std::size_t M = static_cast<std::size_t>(settings_.max_maneuvers);
  for (const io::SampleRow& r : rc.rows) {
    if (r.status == io::SampleStatus::kPending) continue;
    for (std::size_t k = 0; k < M && std::isfinite(r.values[ot + k]); ++k) {
      sample.values.push_back(static_cast<double>(r.index));
      day.values.push_back(r.values[ot + k]);
      utc.strings.push_back(engine::epoch_to_iso_utc(epoch.plus_seconds(r.values[ot + k] * 86400.0)));
      apsis.strings.push_back(r.values[oa + k] > 0 ? "apoapsis" : "periapsis");
      dv.values.push_back(r.values[od + k]);
      it.values.push_back(r.values[oi + k]);
      alt.values.push_back(r.values[oh + k]);
      planned.values.push_back(r.values[op + k]);
    }
  }
  io::write_table(results, "maneuvers", {sample, utc, day, apsis, dv, planned, it, alt});
}

io::SampleRow LunarKind::fly(const Campaign& c, const campaigns::KindModels& m, const Scenario& s, std::size_t index,
                             const std::atomic<bool>* cancel, bool trajectories) const {
  const LunarInputs in = lunar_inputs(s);
  const LunarOutcome o = fly_scenario(c, dynamic_cast<const LunarModels&>(m), in, index, cancel, trajectories);
  const io::ResultSchema local = schema_ ? io::ResultSchema{} : schema(c);
  const io::ResultSchema& sc = schema_ ? *schema_ : local;
  io::SampleRow row = to_row(o, sc);
  if (settings_.coverage.enabled && o.status != io::SampleStatus::kPending) {
    if (settings_.coverage.swath)
      kinds::fill_swath(o.coverage.swath_fraction, o.coverage.swath_final, o.coverage.swath_days_to_99, sc, row.values.data());
    if (o.coverage.track && o.coverage.track->samples() > 0) {
      const models::coverage::VisibilityRule rule{in.coverage_radius_km, settings_.coverage.elevation, in.coverage_mask_deg,
                                                  settings_.coverage.wrap};
      kinds::fill_coverage(settings_.coverage, *o.coverage.track, rule, sc, row.values.data());
    }
  }
  return row;
}

}  // namespace perilune::lunar

// Registers the kind under [campaign] kind = "lunar" (kinds/registry.hpp).
PERILUNE_REGISTER_KIND(registered_lunar_kind, "lunar", perilune::lunar::LunarKind)
