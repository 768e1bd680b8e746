#include "kinds/cr3bp/cr3bp_kind.hpp"

#include "kinds/registry.hpp"

#include <cmath>
#include <ostream>
#include <sstream>

#include "campaigns/campaign_parser.hpp"
#include "kinds/cr3bp/cr3bp_coverage.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"
#include "kinds/cr3bp/periodic_orbits.hpp"

namespace perilune::cr3bp {

using campaigns::Campaign;
using campaigns::CampaignParser;
using campaigns::Scenario;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();


// The kind's column table: name, type, units, description, and how an outcome fills it.
struct Column {
  io::ResultColumn spec;
  std::function<void(const Cr3bpOutcome&, double*)> fill;
};

std::vector<Column> table(std::size_t n) {
  using io::ColumnType;
  const ColumnType F = ColumnType::kFloat64;
  std::vector<Column> t = {
      {io::make_column("lifetime_days", F, "day", "time the sample ended (last crossing, impact, escape or horizon)", kNaN, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.lifetime_days; }},
      {io::make_column("end_time_tu", F, "TU", "the same in canonical time units"), [](const Cr3bpOutcome& o, double* v) { v[0] = o.end_tu; }},
      {io::make_column("n_crossings", ColumnType::kInt32, "1", "x-axis crossings flown (every one, either direction)", 0.0, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = static_cast<double>(o.crossings.size()); }},
      {io::make_column("jacobi_c0", F, "DU^2/TU^2", "thrust-free Jacobi value 2 Omega - v^2 of the initial state", kNaN, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.c0; }},
      {io::make_column("jacobi_initial", F, "DU^2/TU^2", "modified Jacobi value 2 Omega + 2 a.r - v^2 of the initial state"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.jacobi_initial; }},
      {io::make_column("jacobi_error_max", F, "DU^2/TU^2", "largest departure of the modified Jacobi value from C0 plus the jumps at thrust changes, over the step ends"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.jacobi_error_max; }},
      {io::make_column("dmin_moon_km", F, "km", "closest approach to the Moon's surface (located)", kNaN, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.dmin_moon_km; }},
      {io::make_column("dmin_earth_km", F, "km", "closest approach to the Earth's surface (located)", kNaN, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.dmin_earth_km; }},
      {io::make_column("mass_ratio_final", F, "1", "m/m0 = exp(-a t / c) at the end (thrust on throughout)", kNaN, true),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.mass_ratio_final; }},
      {io::make_column("capture_dmin_moon_km", F, "km", "capture mode: closest approach to the Moon's surface while capturing"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.capture_dmin_moon_km; }},
      {io::make_column("capture_trapped", F, "1", "capture mode: 1 when the capture C lies above both gateway values (L1, L2 closed)"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.capture_trapped; }},
      {io::make_column("escape_jacobi", F, "DU^2/TU^2", "capture mode: C_ph3, the modified Jacobi value after the escape burn"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_jacobi; }},
      {io::make_column("escape_admissible", F, "1", "capture mode: 1 when C_L1 < C_ph3 < C_L2 at escape.alpha_deg (L2 open, L1 closed)"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_admissible; }},
      {io::make_column("escape_dmin_moon_km", F, "km", "capture mode: closest approach to the Moon's surface after the escape burn"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_dmin_moon_km; }},
      {io::make_column("escape_exit_days", F, "day", "capture mode: escape burn to the exit through L2 (NaN: no exit)"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_exit_days; }},
      {io::make_column("escape_cutoff_days", F, "day", "capture mode: escape burn to the cut-off line, where the thrust stops"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_cutoff_days; }},
      {io::make_column("escape_jacobi_after_cutoff", F, "DU^2/TU^2", "capture mode: C after the cut-off (the ballistic C_L2 at the line)"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.escape_jacobi_after_cutoff; }},
      {io::make_column("burn_days", F, "day", "capture mode: total thrusting time (capture and escape to the cut-off)"),
       [](const Cr3bpOutcome& o, double* v) { v[0] = o.burn_days; }},
      {io::make_column("n_steps", ColumnType::kInt64, "1", "accepted integration steps", 0.0),
       [](const Cr3bpOutcome& o, double* v) { v[0] = static_cast<double>(o.n_steps); }},
      {io::make_column("n_force_evals", ColumnType::kInt64, "1", "right-hand-side evaluations", 0.0),
       [](const Cr3bpOutcome& o, double* v) { v[0] = static_cast<double>(o.n_evals); }},
  };
  auto per_crossing = [&](const char* name, const char* units, const char* what, double models::Crossing::*field) {
    Column c{io::make_column(name, F, units, what), [field, n](const Cr3bpOutcome& o, double* v) {
               for (std::size_t k = 0; k < n && k < o.crossings.size(); ++k) v[k] = o.crossings[k].*field;
             }};
    c.spec.width = n;
    c.spec.scale = "crossing";
    t.push_back(c);
  };
  per_crossing("crossing_t_tu", "TU", "time of the k-th x-axis crossing (NaN after the last)", &models::Crossing::t);
  per_crossing("crossing_x", "DU", "x at the k-th crossing", &models::Crossing::x);
  per_crossing("crossing_xdot", "DU/TU", "x' at the k-th crossing (the Poincare map's ordinate)", &models::Crossing::xdot);
  per_crossing("crossing_ydot", "DU/TU", "y' at the k-th crossing", &models::Crossing::ydot);
  return t;
}

}  // namespace

void Cr3bpKind::parse(const toml::table& root, CampaignParser& p, Scenario& s) {
  auto numeric = [&](const char* section, std::set<std::string> allowed, const std::vector<std::string>& leaves) {
    if (auto* t = root.get(section)) {
      const auto& tb = p.table(*t, section);
      for (const auto& l : leaves) allowed.insert(l);
      p.check_keys(tb, section, allowed);
      p.read_numerics(tb, section, leaves, s);
      return &tb;
    }
    return static_cast<const toml::table*>(nullptr);
  };
  numeric("system", {}, {"mu", "du_km", "gm_km3s2", "r_earth_km", "r_moon_km", "escape_radius_du"});
  if (const auto* tb = numeric("initial", {"mode"}, {"x0", "c0", "ydot_sign", "x", "y", "z", "vx", "vy", "vz"})) {
    if (auto* n = tb->get("mode")) settings_.initial_mode = p.string(*n, "initial.mode", {"poincare", "state", "capture"});
  }
  if (const auto* tb = numeric("thrust", {"rule"}, {"a_lt", "alpha_deg", "beta_deg", "exhaust_kms", "mass_accel_mps2", "flip_crossing"})) {
    if (auto* n = tb->get("rule")) {
      settings_.rule_name = p.string(*n, "thrust.rule", {"flip_every_crossing", "flip_once", "fixed"});
      settings_.rule = settings_.rule_name == "fixed"       ? models::ThrustRule::kFixed
                       : settings_.rule_name == "flip_once" ? models::ThrustRule::kFlipOnce
                                                            : models::ThrustRule::kFlipEveryCrossing;
    }
  }
  if (const auto* tb = numeric("integrator", {"method"}, {"tolerance", "max_steps"})) {
    if (auto* n = tb->get("method")) p.string(*n, "integrator.method", {"rkf78"});
  }
  numeric("capture", {}, {"altitude_km", "c_ballistic", "angle_deg", "sense", "alpha_deg", "days"});
  numeric("escape", {}, {"alpha_deg", "days"});
  if (auto* t = root.get("poincare")) {
    const auto& tb = p.table(*t, "poincare");
    p.check_keys(tb, "poincare", {"crossings"});
    if (auto* n = tb.get("crossings")) settings_.crossings = static_cast<int>(p.integer(*n, "poincare.crossings", 1, 1000));
  }
  if (auto* t = root.get("coverage")) {
    const auto& tb = p.table(*t, "coverage");
    const std::vector<std::string> leaves = {"radius_km", "mask_deg", "moon_orbit_inclination_deg", "obliquity_deg",
                                             "phase_deg", "step_tu", "periods"};
    kinds::parse_coverage_section(tb, p, settings_.coverage, leaves);
    p.read_numerics(tb, "coverage", leaves, s);
    if (settings_.initial_mode != "poincare")
      p.fail(t->source(), "coverage", "needs [initial] mode = \"poincare\": the orbit is the symmetric periodic one closed at the last [poincare] crossing");
  }
  if (auto* t = root.get("analysis")) {
    const auto& tb = p.table(*t, "analysis");
    p.check_keys(tb, "analysis", {"periodic_orbits", "periodic_tolerance", "periodic_mission_days"});
    if (auto* n = tb.get("periodic_orbits")) {
      settings_.periodic_orbits = p.boolean(*n, "analysis.periodic_orbits");
      if (settings_.periodic_orbits && settings_.initial_mode != "poincare")
        p.fail(n->source(), "analysis.periodic_orbits", "needs [initial] mode = \"poincare\" (the orbits are refined from a Poincare map)");
    }
    if (auto* n = tb.get("periodic_tolerance")) {
      settings_.periodic_tolerance = p.number(*n, "analysis.periodic_tolerance");
      if (!(settings_.periodic_tolerance > 0 && settings_.periodic_tolerance < 1e-3))
        p.fail(n->source(), "analysis.periodic_tolerance", "must be in (0, 1e-3): |x'_k| at the refined x0 (default 1e-10)");
    }
    if (auto* n = tb.get("periodic_mission_days")) {
      settings_.periodic_mission_days = p.number(*n, "analysis.periodic_mission_days");
      if (!(settings_.periodic_mission_days > 0))
        p.fail(n->source(), "analysis.periodic_mission_days", "must be > 0 days of thrust (default 1826.25, five years)");
    }
  }
}

void Cr3bpKind::finish(const Campaign& c, const std::filesystem::path& results, std::ostream& log) const {
  if (!settings_.periodic_orbits) return;
  PeriodicSearch search;
  search.tolerance = settings_.periodic_tolerance;
  search.mission_days = settings_.periodic_mission_days;
  log << "[analysis] periodic_orbits: refining the map's periodic orbits\n" << std::flush;
  const io::ResultsContents map = io::read_results(results, schema(c), false);
  // One line per candidate is `perilune periodic`'s report; after a run the table says it
  // all (perilune summary prints it), so only the count is logged.
  std::ostringstream per_candidate;
  const std::vector<PeriodicOrbit> orbits = find_periodic_orbits(c, settings_, map, search, per_candidate);
  write_periodic_orbits(results, orbits);
  log << "wrote /periodic_orbits (" << orbits.size() << " closed orbits) into " << results.string() << "\n";
}

// A state sample inside a primary, or with a non-finite component, never flies. A Poincare
// start inside a primary or in the forbidden region is a point of the map with no trajectory:
// it stays the map's zero-lifetime "forbidden_start" row (cr3bp_flight.cpp).
std::string Cr3bpKind::invalid_start(const Campaign& c, const Scenario& sc) const {
  const Cr3bpInputs in = cr3bp_inputs(sc);
  const bool state = settings_.initial_mode == "state";
  const std::vector<const char*> keys = state ? std::vector<const char*>{"initial.x", "initial.y", "initial.z", "initial.vx", "initial.vy", "initial.vz"}
                                              : std::vector<const char*>{"initial.x0", "initial.c0"};
  for (const char* k : keys)
    if (!std::isfinite(sc[cr3bp_key_index(k)])) return "initial state " + std::string(k) + " is not finite: " + c.value_origin(sc, k);
  if (!state) return "";
  const Eigen::Vector3d r(in.x, in.y, in.z);
  const double to_moon = (r - Eigen::Vector3d(1.0 - in.mu, 0, 0)).norm() * in.du_km, to_earth = (r - Eigen::Vector3d(-in.mu, 0, 0)).norm() * in.du_km;
  auto origin = [&] {
    std::string s;
    for (const char* k : {"initial.x", "initial.y", "initial.z"}) s += (s.empty() ? "" : ", ") + c.value_origin(sc, k);
    return s;
  };
  if (to_moon <= in.r_moon_km)
    return "initial position " + campaigns::number_text(to_moon - in.r_moon_km) + " km from the Moon's surface, inside it: " + origin();
  if (to_earth <= in.r_earth_km)
    return "initial position " + campaigns::number_text(to_earth - in.r_earth_km) + " km from the Earth's surface, inside it: " + origin();
  return "";
}

void Cr3bpKind::check(const Scenario& sc, const CampaignParser& p) const {
  const Cr3bpInputs x = cr3bp_inputs(sc);
  auto req = [&](bool ok, const char* key, const std::string& msg) { p.require(ok, key, msg); };
  req(x.max_days > 0 && x.max_days <= 36500, "campaign.max_days", "must be in (0, 36500] days");
  req(x.mu > 0 && x.mu < 0.5, "system.mu", "must be in (0, 0.5): the smaller primary's mass fraction (study 0.0121550991)");
  req(x.du_km > 0 && x.gm_km3s2 > 0 && std::isfinite(x.du_km) && std::isfinite(x.gm_km3s2), "system.du_km", "DU and GM must be positive");
  req(x.r_earth_km >= 0 && x.r_moon_km >= 0 && x.r_earth_km < x.du_km && x.r_moon_km < x.du_km, "system.r_moon_km", "radii must be in [0, DU)");
  req(x.escape_radius_du > 1.0 && x.escape_radius_du <= 1e3, "system.escape_radius_du", "must be in (1, 1000] DU");
  req(std::isfinite(x.x0) && std::abs(x.x0) < 100, "initial.x0", "must be a finite position in DU");
  req(std::isfinite(x.c0) && std::abs(x.c0) < 1e3, "initial.c0", "must be a finite Jacobi value");
  req(x.ydot_sign == 1.0 || x.ydot_sign == -1.0, "initial.ydot_sign", "must be +1 or -1");
  for (const char* k : {"initial.x", "initial.y", "initial.z", "initial.vx", "initial.vy", "initial.vz"})
    req(std::isfinite(sc[cr3bp_key_index(k)]) && std::abs(sc[cr3bp_key_index(k)]) < 1e3, k, "must be finite (canonical units)");
  req(x.a_lt >= 0 && x.a_lt < 10, "thrust.a_lt", "must be in [0, 10) DU/TU^2 (the study: 0.07)");
  req(std::isfinite(x.alpha_deg) && std::abs(x.alpha_deg) <= 720, "thrust.alpha_deg", "must be an angle in [-720, 720] degrees");
  req(std::isfinite(x.beta_deg) && std::abs(x.beta_deg) <= 90, "thrust.beta_deg", "must be in [-90, 90] degrees");
  req(x.exhaust_kms > 0 && std::isfinite(x.exhaust_kms), "thrust.exhaust_kms", "must be positive");
  req(x.mass_accel_mps2 >= 0 && std::isfinite(x.mass_accel_mps2), "thrust.mass_accel_mps2", "must be >= 0 (0: a_lt in m/s^2)");
  req(x.flip_crossing >= 1 && x.flip_crossing == std::floor(x.flip_crossing) && x.flip_crossing <= 1000, "thrust.flip_crossing", "must be an integer crossing number >= 1");
  req(x.capture_altitude_km > 0 && x.capture_altitude_km < 1e5, "capture.altitude_km", "must be in (0, 1e5) km");
  req(std::isfinite(x.capture_c) && std::abs(x.capture_c) < 1e3, "capture.c_ballistic", "must be a finite Jacobi value");
  req(x.capture_sense == 1.0 || x.capture_sense == -1.0, "capture.sense", "must be +1 (counterclockwise) or -1");
  for (const char* k : {"capture.angle_deg", "capture.alpha_deg", "escape.alpha_deg"})
    req(std::isfinite(sc[cr3bp_key_index(k)]) && std::abs(sc[cr3bp_key_index(k)]) <= 720, k, "must be an angle in [-720, 720] degrees");
  req(x.capture_days >= 0 && x.capture_days <= 36500, "capture.days", "must be in [0, 36500]");
  req(x.escape_days > 0 && x.escape_days <= 36500, "escape.days", "must be in (0, 36500]");
  req(x.tolerance > 0 && x.tolerance <= 1e-3, "integrator.tolerance", "must be in (0, 1e-3]");
  req(x.max_steps >= 1 && x.max_steps <= 1e12, "integrator.max_steps", "must be in [1, 1e12]");
  req(x.coverage_radius_km > 0 && x.coverage_radius_km < x.du_km, "coverage.radius_km", "must be in (0, DU) km");
  req(x.coverage_mask_deg >= -90 && x.coverage_mask_deg < 90, "coverage.mask_deg", "must be in [-90, 90) deg");
  for (const char* k : {"coverage.moon_orbit_inclination_deg", "coverage.obliquity_deg", "coverage.phase_deg"})
    req(std::isfinite(sc[cr3bp_key_index(k)]) && std::abs(sc[cr3bp_key_index(k)]) <= 720, k, "must be an angle in [-720, 720] degrees");
  req(x.coverage_step_tu > 0 && x.coverage_step_tu <= 0.1, "coverage.step_tu", "must be in (0, 0.1] TU (the reference: 2e-4, about 75 s)");
  req(x.coverage_periods >= 1 && x.coverage_periods <= 100 && x.coverage_periods == std::floor(x.coverage_periods), "coverage.periods",
      "must be a whole number of periods in [1, 100]");
}

io::ResultSchema Cr3bpKind::schema(const Campaign&) const {
  io::ResultSchema s;
  const std::size_t n = static_cast<std::size_t>(settings_.crossings);
  io::ColumnScale crossing{"crossing", {}, "1", {}, {}};
  for (std::size_t k = 1; k <= n; ++k) crossing.values.push_back(static_cast<double>(k));
  s.scales = {crossing};
  for (const Column& c : table(n)) s.columns.push_back(c.spec);
  kinds::add_coverage_columns(settings_.coverage, s);
  for (const auto& v : cr3bp_trajectory_table()) s.trajectory.push_back({v.name, v.units, v.description});
  s.stop_events = {{"crossings", "flew the [poincare] crossings count (a complete map sample)"},
                   {"impact_moon", "reached the Moon's surface"},
                   {"impact_earth", "reached the Earth's surface"},
                   {"escape", "left the sphere of system.escape_radius_du (capture mode: the escape succeeded, status max_duration)"},
                   {"escape_during_capture", "capture mode: left the escape sphere while capturing"},
                   {"max_days", "flew to the campaign horizon"},
                   {"forbidden_start", "x0 inside a body or in the forbidden region of C0: nothing flown"},
                   {"failed", "the propagation failed (step limit, step underflow, non-finite state)"},
                   {"error", "the sample could not be set up or flown (message says why)"},
                   {"invalid_input", "its initial state or a drawn input is not valid (message says which); never flown"}};
  return s;
}

campaigns::StatisticsSpec Cr3bpKind::statistics() const {
  campaigns::StatisticsSpec s;
  s.metrics = {"lifetime_days", "dmin_moon_km", "dmin_earth_km"};
  for (const std::string& m : kinds::coverage_metrics(settings_.coverage)) s.metrics.push_back(m);
  // The outcomes by the horizon: a primary's surface reached, the escape sphere crossed, or
  // neither (flown to max_days or to the crossing count). The terminal events share the
  // status "impact"; a surface impact ends with its closest approach at the surface (the
  // detector locates it to 1e-11 TU, micrometres), an escape far from both, after t = 0 (a
  // Poincare start in the forbidden region ends at t = 0 and is neither).
  auto at_surface = [](const io::SampleRow& r, const io::ResultSchema& sc) {
    return r.get(sc, "dmin_moon_km") <= 1e-3 || r.get(sc, "dmin_earth_km") <= 1e-3;
  };
  s.proportions.push_back({"impacted", [at_surface](const io::SampleRow& r, const io::ResultSchema& sc) {
                             return r.status == io::SampleStatus::kImpact && at_surface(r, sc);
                           }, true});
  s.proportions.push_back({"escaped", [at_surface](const io::SampleRow& r, const io::ResultSchema& sc) {
                             return r.status == io::SampleStatus::kImpact && !at_surface(r, sc) && r.get(sc, "lifetime_days") > 0;
                           }, true});
  s.proportions.push_back({"bounded", [](const io::SampleRow& r, const io::ResultSchema&) {
                             return r.status == io::SampleStatus::kMaxDuration;
                           }, true});
  s.survival_column = "lifetime_days";
  return s;
}

double Cr3bpKind::relative_cost(const Campaign&, const Scenario& s) const {
  const Cr3bpInputs in = cr3bp_inputs(s);
  return in.max_days * std::pow(1e-12 / in.tolerance, 0.125);
}

double Cr3bpKind::core_seconds(const Campaign&, const Scenario& s) const {
  // Measured on the quick map, capture and constellation presets (tests/python/cost_estimate.py):
  // about 560 RKF7(8) evaluations per TU flown at 1e-12 (fewer far from the primaries, more near
  // them), 0.2 us each with the recorder, ~0.05 ms of set-up a sample. A Poincare-map or state
  // sample stops at its crossing count: about 1 TU a crossing from a start nearer the Moon (3-5
  // days on the quick presets), 2.3 TU from one nearer the Earth (10 days: the Earth-side loops
  // are larger). A capture sample flies its capture phase and about a third of its escape phase
  // (most leave through L2 or impact before escape.days: 67 of 145 days on the quick preset).
  const Cr3bpInputs in = cr3bp_inputs(s);
  const double to_tu = 86400.0 / in.tu_s();
  double tu = in.max_days * to_tu;
  if (settings_.initial_mode != "capture") {
    const double x = settings_.initial_mode == "state" ? in.x : in.x0;
    const bool earth_side = std::abs(x + in.mu) < std::abs(x - (1.0 - in.mu));
    tu = std::min(tu, (earth_side ? 2.3 : 1.0) * static_cast<double>(settings_.crossings));
  } else {
    tu = std::min(tu, (in.capture_days + 0.35 * in.escape_days) * to_tu);
  }
  return tu * 560.0 * std::pow(1e-12 / in.tolerance, 0.125) * 0.2e-6 + 0.05e-3;
}

std::string Cr3bpKind::cost_assumptions(const Campaign&) const {
  return settings_.initial_mode == "capture" ? "RKF7(8), each sample flown through capture.days and a third of escape.days"
                                             : "RKF7(8), each sample flown to its crossing count (1 TU a crossing near the Moon, 2.3 near the Earth)";
}

std::unique_ptr<campaigns::KindModels> Cr3bpKind::build_models(const Campaign& c, const io::DataPath&, bool) const {
  auto m = std::make_unique<campaigns::KindModels>();
  const Cr3bpInputs base = cr3bp_inputs(c.base);
  m->string_attrs = {{"thrust_rule", settings_.rule_name}, {"initial_mode", settings_.initial_mode}};
  m->number_attrs = {{"mu", base.mu}, {"du_km", base.du_km}, {"tu_s", base.tu_s()}, {"a_lt", base.a_lt},
                     {"poincare_crossings", static_cast<double>(settings_.crossings)}};
  return m;
}

io::SampleRow Cr3bpKind::fly(const Campaign& c, const campaigns::KindModels&, const Scenario& s, std::size_t index,
                             const std::atomic<bool>* cancel, bool trajectories) const {
  const Cr3bpInputs in = cr3bp_inputs(s);
  FlightOptions o;
  o.stop_after_crossings = settings_.crossings;
  if (trajectories) {
    o.n_out = c.trajectory_length();
    o.out_step_tu = c.trajectory_step_min * 60.0 / in.tu_s();
    o.trajectory = c.trajectory;
  }
  const Cr3bpOutcome out =
      settings_.initial_mode == "capture" ? fly_capture_escape(in, o, cancel) : fly_cr3bp(settings_, in, o, cancel);
  const io::ResultSchema sc = schema(c);
  io::SampleRow r;
  r.index = index;
  r.status = out.status;
  r.stop_event = out.stop_event;
  r.message = out.message;
  r.wall_seconds = out.wall_seconds;
  r.values = sc.blank_values();
  std::size_t off = 0;
  for (const Column& col : table(static_cast<std::size_t>(settings_.crossings))) {
    col.fill(out, r.values.data() + off);
    off += col.spec.width;
  }
  if (settings_.coverage.enabled && out.status != io::SampleStatus::kPending) {
    if (auto con = cr3bp_constellation(settings_, in, out, cancel)) {
      const models::coverage::VisibilityRule rule{in.coverage_radius_km, settings_.coverage.elevation, in.coverage_mask_deg,
                                                  settings_.coverage.wrap};
      kinds::fill_coverage(settings_.coverage, *con, rule, sc, r.values.data());
    }
  }
  r.trajectory = out.trajectory;
  if (r.trajectory.empty() && trajectories) r.trajectory.assign(c.trajectory.size(), std::vector<float>(o.n_out, std::nanf("")));
  return r;
}

}  // namespace perilune::cr3bp

// Registers the kind under [campaign] kind = "cr3bp" (kinds/registry.hpp).
PERILUNE_REGISTER_KIND(registered_cr3bp_kind, "cr3bp", perilune::cr3bp::Cr3bpKind)
