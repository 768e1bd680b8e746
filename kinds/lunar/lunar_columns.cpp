#include "kinds/lunar/lunar_columns.hpp"

#include <algorithm>
#include <set>
#include <functional>
#include <stdexcept>
#include <tuple>
#include <cmath>

namespace perilune::lunar {
namespace {

using io::ColumnType;

// One entry per column: its declaration and how an outcome fills its `width` values (the
// width of a column that depends on the campaign - histogram bins, max_maneuvers - comes
// from the schema).
struct LunarColumn {
  io::ResultColumn spec;
  std::function<void(const LunarOutcome&, double*, std::size_t width)> fill;
};

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The kind's one column table, in file order. Longer than the ~80 lines a function is kept to
// because it is a table (two lines per column): split, the file order would be spread over
// several functions.
std::vector<LunarColumn> build_table() {
  const ColumnType F = ColumnType::kFloat64, I32 = ColumnType::kInt32, I64 = ColumnType::kInt64;
  std::vector<LunarColumn> t = {
      {io::make_column("lifetime_days", F, "day", "impact time; max_days when it did not impact", kNaN, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.lifetime_days; }},
      {io::make_column("fuel_depleted_days", F, "day", "time the fuel ran out; NaN while fuel remained"),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.fuel_depleted_days; }},
      {io::make_column("maintenance_days", F, "day", "start to fuel depletion, or to the end (0 for law none)", 0.0, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.maintenance_days; }},
      {io::make_column("fuel_used_kg", F, "kg", "propellant burnt", 0.0, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.fuel_used_kg; }},
      {io::make_column("thrust_time_days", F, "day", "time thrust was produced", 0.0, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.thrust_time_days; }},
      {io::make_column("burn_count", I32, "1", "number of thrust arcs", 0.0),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.burn_count; }},
      {io::make_column("min_altitude_km", F, "km", "lowest altitude above the 1738 km sphere", kNaN, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.min_altitude_km; }},
      {io::make_column("max_altitude_km", F, "km", "highest altitude above the 1738 km sphere", kNaN, true),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.max_altitude_km; }},
      {io::make_column("e_below_fraction", F, "1", "time fraction with e below [output] e_fraction_bound, during maintenance"),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.e_below_fraction; }},
      {io::make_column("out_of_band_fraction", F, "1", "time fraction of maintenance with some deviation abs(Delta_k) above its start tolerance"),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.out_of_band_fraction; }},
      {io::make_column("n_steps", I64, "1", "accepted integration steps", 0.0),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = static_cast<double>(o.n_steps); }},
      {io::make_column("n_force_evals", I64, "1", "force-model evaluations", 0.0),
       [](const LunarOutcome& o, double* v, std::size_t) { v[0] = static_cast<double>(o.n_force_evals); }},
  };
  // Impulsive budget (law "deadband"; zero maneuvers otherwise).
  auto dv_stat = [](const LunarOutcome& o, int which) {
    if (o.burns.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0, lo = 1e300, hi = 0;
    for (const auto& b : o.burns) sum += std::abs(b.dv_mps), lo = std::min(lo, std::abs(b.dv_mps)), hi = std::max(hi, std::abs(b.dv_mps));
    return which == 0 ? sum / static_cast<double>(o.burns.size()) : which == 1 ? lo : hi;
  };
  t.push_back({io::make_column("maneuver_count", I32, "1", "impulsive burns (law deadband)", 0.0),
               [](const LunarOutcome& o, double* v, std::size_t) { v[0] = static_cast<double>(o.burns.size()); }});
  t.push_back({io::make_column("total_delta_v_mps", F, "m/s", "sum of the burns' magnitudes (law deadband)", 0.0), [](const LunarOutcome& o, double* v, std::size_t) {
                 double sum = 0;
                 for (const auto& b : o.burns) sum += std::abs(b.dv_mps);
                 v[0] = sum;
               }});
  t.push_back({io::make_column("mean_delta_v_mps", F, "m/s", "mean burn magnitude"), [dv_stat](const LunarOutcome& o, double* v, std::size_t) { v[0] = dv_stat(o, 0); }});
  t.push_back({io::make_column("min_delta_v_mps", F, "m/s", "smallest burn magnitude"), [dv_stat](const LunarOutcome& o, double* v, std::size_t) { v[0] = dv_stat(o, 1); }});
  t.push_back({io::make_column("max_delta_v_mps", F, "m/s", "largest burn magnitude"), [dv_stat](const LunarOutcome& o, double* v, std::size_t) { v[0] = dv_stat(o, 2); }});
  t.push_back({io::make_column("first_maneuver_days", F, "day", "time of the first burn"),
               [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.burns.empty() ? std::nan("") : o.burns.front().t_days; }});
  t.push_back({io::make_column("last_maneuver_days", F, "day", "time of the last burn"),
               [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.burns.empty() ? std::nan("") : o.burns.back().t_days; }});
  t.push_back({io::make_column("cadence_days", F, "day", "flown time / maneuver_count (the study's cadence)"),
               [](const LunarOutcome& o, double* v, std::size_t) { v[0] = o.burns.empty() ? std::nan("") : o.lifetime_days / static_cast<double>(o.burns.size()); }});
  t.push_back({io::make_column("apsis_merges", I32, "1", "spurious apsides merged (closer than a quarter period, or same type)", 0.0),
               [](const LunarOutcome& o, double* v, std::size_t) { v[0] = static_cast<double>(o.apsis_merges); }});
  LunarColumn alt{io::make_column("altitude_fraction", F, "1", "time fraction per altitude bin during maintenance; one column per [output] altitude_histogram_km bin plus under- and overflow (attribute bin_edges_km)"),
                  [](const LunarOutcome& o, double* v, std::size_t width) {
                    if (o.altitude_fraction.size() != width) return;  // a sample that never flew keeps the blanks
                    for (std::size_t k = 0; k < width; ++k) v[k] = o.altitude_fraction[k];
                  }};
  alt.spec.scale = "altitude_bin";
  t.push_back(alt);
  LunarColumn w{io::make_column("control_weights", F, "km^-2, 1, rad^-2", "liu2022 weights W_a, W_e, W_i used (tuned or given)", 0.0),
                [](const LunarOutcome& o, double* v, std::size_t) {
                  for (int k = 0; k < 3; ++k) v[k] = o.control_weights[static_cast<std::size_t>(k)];
                }};
  w.spec.width = 3;
  w.spec.scale = "weight_component";
  t.push_back(w);
  LunarColumn f{io::make_column("days_at_fuel_fraction", F, "day", "column k: day at which (k+1)% of the initial mass had been burnt"),
                [](const LunarOutcome& o, double* v, std::size_t) {
                  for (int k = 0; k < 10; ++k) v[k] = o.days_at_fuel_fraction[static_cast<std::size_t>(k)];
                }};
  f.spec.width = 10;
  f.spec.scale = "fuel_fraction_pct";
  t.push_back(f);
  // Per burn (law deadband; lunar_schema keeps them and sets their width to max_maneuvers).
  auto per_burn = [&t](const char* name, const char* unit, const char* what, auto get) {
    LunarColumn c{io::make_column(name, F, unit, what), [get](const LunarOutcome& o, double* v, std::size_t width) {
                    for (std::size_t k = 0; k < width && k < o.burns.size(); ++k) v[k] = get(o.burns[k]);
                  }};
    c.spec.scale = "maneuver";
    t.push_back(c);
  };
  using Burn = LunarOutcome::Burn;
  per_burn("maneuver_t_days", "day", "time of the k-th burn (NaN after the last)", [](const Burn& b) { return b.t_days; });
  per_burn("maneuver_dv_mps", "m/s", "signed delta-V of the k-th burn along the velocity", [](const Burn& b) { return b.dv_mps; });
  per_burn("maneuver_planned_dv_mps", "m/s", "the corrector's k-th burn before execution errors", [](const Burn& b) { return b.planned_dv_mps; });
  per_burn("maneuver_apsis", "1", "+1 at an apoapsis, -1 at a periapsis", [](const Burn& b) { return static_cast<double>(b.apsis); });
  per_burn("maneuver_iterations", "1", "corrector iterations of the k-th burn", [](const Burn& b) { return static_cast<double>(b.iterations); });
  per_burn("maneuver_altitude_km", "km", "altitude reached at the targeted apsis", [](const Burn& b) { return b.altitude_km; });
  return t;
}

// altitude_fraction is as wide as the campaign's histogram: lunar_schema sets its width.
const std::vector<LunarColumn>& table() {
  static const std::vector<LunarColumn> t = build_table();
  return t;
}

}  // namespace

const std::vector<LunarTrajectoryVariable>& lunar_trajectory_table() {
  static const std::vector<LunarTrajectoryVariable> t = {
      {"altitude_km", "km", "altitude above the 1738 km sphere", TrajectoryVar::kAltitude},
      {"a_km", "km", "osculating semi-major axis, lunar equator of epoch", TrajectoryVar::kA},
      {"e", "1", "osculating eccentricity", TrajectoryVar::kE},
      {"i_deg", "degree", "osculating inclination, lunar equator of epoch", TrajectoryVar::kI},
      {"raan_deg", "degree", "osculating right ascension of the ascending node", TrajectoryVar::kRaan},
      {"argp_deg", "degree", "osculating argument of periapsis", TrajectoryVar::kArgp},
      {"mass_kg", "kg", "spacecraft mass", TrajectoryVar::kMass},
      {"thrusting", "1", "0 engine off, 1 thrusting, 2 commanded on but in shadow", TrajectoryVar::kThrusting},
      {"x_km", "km", "position x, ICRF axes, Moon-centred", TrajectoryVar::kX},
      {"y_km", "km", "position y, ICRF axes, Moon-centred", TrajectoryVar::kY},
      {"z_km", "km", "position z, ICRF axes, Moon-centred", TrajectoryVar::kZ},
      {"lit_fraction", "1", "lit fraction of the Sun's disc", TrajectoryVar::kLit},
      {"periapsis_altitude_km", "km", "osculating a (1 - e) above the 1738 km sphere", TrajectoryVar::kPeriapsisAlt},
      {"apoapsis_altitude_km", "km", "osculating a (1 + e) above the 1738 km sphere", TrajectoryVar::kApoapsisAlt},
  };
  return t;
}

TrajectoryVar trajectory_var(const std::string& name) {
  for (const auto& v : lunar_trajectory_table())
    if (name == v.name) return v.var;
  throw std::out_of_range("unknown lunar trajectory variable " + name);
}

bool column_applies(const std::string& column, ControlLaw law) {
  static const std::set<std::string> maintenance = {"fuel_depleted_days", "maintenance_days", "fuel_used_kg", "e_below_fraction",
                                                    "altitude_fraction", "days_at_fuel_fraction"};
  static const std::set<std::string> thrust_law = {"thrust_time_days", "burn_count", "out_of_band_fraction", "control_weights"};
  static const std::set<std::string> impulsive = {"maneuver_count", "total_delta_v_mps", "mean_delta_v_mps", "min_delta_v_mps",
                                                  "max_delta_v_mps", "first_maneuver_days", "last_maneuver_days", "cadence_days",
                                                  "apsis_merges"};
  if (maintenance.count(column)) return law != ControlLaw::kNone;
  if (thrust_law.count(column)) return law == ControlLaw::kLiu2022;
  if (impulsive.count(column)) return law == ControlLaw::kDeadband;
  return true;
}

namespace {
io::ResultSchema schema_of(const HistogramSpec& h, int max_maneuvers, ControlLaw law, bool every_law);
}

io::ResultSchema lunar_schema(const HistogramSpec& h, int max_maneuvers, ControlLaw law) { return schema_of(h, max_maneuvers, law, false); }

io::ResultSchema lunar_schema_of_every_law(const HistogramSpec& h, int max_maneuvers) {
  io::ResultSchema s = schema_of(h, max_maneuvers, ControlLaw::kDeadband, true);
  for (io::ResultColumn& c : s.columns) {
    if (c.scale == "maneuver" || (!column_applies(c.name, ControlLaw::kLiu2022) && column_applies(c.name, ControlLaw::kDeadband))) {
      c.description += " (law deadband)";
    } else if (!column_applies(c.name, ControlLaw::kNone)) {
      c.description += column_applies(c.name, ControlLaw::kDeadband) ? " (laws liu2022, deadband)" : " (law liu2022)";
    }
  }
  return s;
}

namespace {
io::ResultSchema schema_of(const HistogramSpec& h, int max_maneuvers, ControlLaw law, bool every_law) {
  io::ResultSchema s;
  const std::vector<double> edges = h.edges();
  io::ColumnScale bins{"altitude_bin", {}, "", {}, {{"bin_edges_km", edges}}};
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) bins.values.push_back(static_cast<double>(b));
  s.scales = {bins,
              {"weight_component", {0, 1, 2}, "", {"W_a", "W_e", "W_i"}, {}},
              {"fuel_fraction_pct", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, "percent", {}, {}}};
  const std::size_t M = static_cast<std::size_t>(std::max(max_maneuvers, 0));
  for (const LunarColumn& c : table()) {
    if (c.spec.scale == "maneuver" && M == 0) continue;
    if (!every_law && c.spec.scale != "maneuver" && !column_applies(c.spec.name, law)) continue;
    s.columns.push_back(c.spec);
    if (c.spec.name == "altitude_fraction") {
      s.columns.back().width = edges.size() - 1;
      s.columns.back().double_attrs = {{"bin_edges_km", edges}};
    }
    if (c.spec.scale == "maneuver") s.columns.back().width = M;
  }
  if (M > 0) {
    // The impulsive budget is what `perilune summary` shows for law deadband.
    for (io::ResultColumn& c : s.columns)
      if (c.name == "maneuver_count" || c.name == "total_delta_v_mps" || c.name == "mean_delta_v_mps" || c.name == "cadence_days") c.summary = true;
    io::ColumnScale burn{"maneuver", {}, "1", {}, {}};
    for (std::size_t k = 1; k <= M; ++k) burn.values.push_back(static_cast<double>(k));
    s.scales.push_back(burn);
  }
  // A scale only beside a column that uses it.
  std::erase_if(s.scales, [&](const io::ColumnScale& sc) {
    return std::none_of(s.columns.begin(), s.columns.end(), [&](const io::ResultColumn& c) { return c.scale == sc.name; });
  });
  for (const auto& v : lunar_trajectory_table()) s.trajectory.push_back({v.name, v.units, v.description});
  s.stop_events = {{"impact", "reached the 1738 km sphere"},
                   {"max_days", "flew to the campaign horizon"},
                   {"failed", "the propagation failed (step limit, step underflow, non-finite state)"},
                   {"error", "the sample could not be set up or flown (message says why)"},
                   {"invalid_input", "its initial state or a drawn input is not valid (message says which); never flown"}};
  return s;
}
}  // namespace

io::SampleRow to_row(const LunarOutcome& o, const io::ResultSchema& schema) {
  io::SampleRow r;
  r.index = o.index;
  r.status = o.status;
  r.stop_event = o.stop_event;
  r.message = o.message;
  r.wall_seconds = o.wall_seconds;
  r.trajectory = o.trajectory;
  r.values = schema.blank_values();
  // The schema's columns are the table's, in its order, some left out: walk both together.
  std::size_t off = 0, next = 0;
  for (const io::ResultColumn& spec : schema.columns) {
    while (next < table().size() && table()[next].spec.name != spec.name) ++next;
    if (next == table().size()) break;  // the [coverage] columns, appended after the table's (LunarKind::fly fills them)
    table()[next].fill(o, r.values.data() + off, spec.width);
    off += spec.width;
  }
  return r;
}

}  // namespace perilune::lunar
