#include "campaigns/campaign.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "io/sha256.hpp"

namespace perilune::campaigns {
namespace {

#define KEY(sec, k, unit, field) {sec "." k, unit, &Scenario::field}
const std::vector<NumericKey> kKeys = {
    KEY("campaign", "max_days", "day", max_days),
    KEY("orbit", "a_km", "km", a_km),
    KEY("orbit", "e", "1", e),
    KEY("orbit", "i_deg", "degree", i_deg),
    KEY("orbit", "raan_deg", "degree", raan_deg),
    KEY("orbit", "argp_deg", "degree", argp_deg),
    KEY("orbit", "mean_anomaly_deg", "degree", mean_anomaly_deg),
    KEY("gravity", "degree", "1", degree),
    KEY("gravity", "order", "1", order),
    KEY("integrator", "tolerance", "1", tolerance),
    KEY("integrator", "max_steps", "1", max_steps),
    KEY("integrator", "step_s", "s", step_s),
    KEY("spacecraft", "mass_kg", "kg", mass_kg),
    KEY("spacecraft", "fuel_kg", "kg", fuel_kg),
    KEY("spacecraft", "thrust_mN", "mN", thrust_mN),
    KEY("spacecraft", "isp_s", "s", isp_s),
    KEY("control", "start_tolerance.a_km", "km", start_a_km),
    KEY("control", "start_tolerance.e", "1", start_e),
    KEY("control", "start_tolerance.i_deg", "degree", start_i_deg),
    KEY("control", "stop_tolerance.a_km", "km", stop_a_km),
    KEY("control", "stop_tolerance.e", "1", stop_e),
    KEY("control", "stop_tolerance.i_deg", "degree", stop_i_deg),
    KEY("control", "weights.a", "km^-2", weight_a),
    KEY("control", "weights.e", "1", weight_e),
    KEY("control", "weights.i", "rad^-2", weight_i),
    KEY("output", "e_fraction_bound", "1", e_fraction_bound),
};
#undef KEY

const std::vector<std::string> kTrajectoryVars = {
    "altitude_km", "a_km", "e", "i_deg", "raan_deg", "argp_deg", "mass_kg", "thrusting",
    "x_km", "y_km", "z_km", "lit_fraction"};

class Parser {
 public:
  Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& loc, const std::string& key,
                         const std::string& msg) const {
    std::ostringstream o;
    o << file_;
    if (loc.begin.line > 0) o << ":" << loc.begin.line;
    o << ": ";
    if (!key.empty()) o << "key '" << key << "': ";
    o << msg;
    throw CampaignError(o.str());
  }

  void check_keys(const toml::table& t, const std::string& section,
                  const std::set<std::string>& allowed) const {
    for (auto&& [k, v] : t) {
      if (!allowed.count(std::string(k.str()))) {
        std::string valid;
        for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        fail(k.source(), section.empty() ? std::string(k.str()) : section + "." + std::string(k.str()),
             "unknown key" + std::string(section.empty() ? " (unknown section)" : "") +
                 "; valid " + (section.empty() ? "sections" : "keys") + ": " + valid);
      }
      (void)v;
    }
  }

  double number(const toml::node& n, const std::string& key) const {
    if (auto d = n.value<double>(); d && (n.is_floating_point() || n.is_integer())) return *d;
    fail(n.source(), key, "expected a number");
  }

  std::string string(const toml::node& n, const std::string& key,
                     const std::set<std::string>& valid = {}) const {
    if (!n.is_string()) fail(n.source(), key, "expected a string");
    std::string s = *n.value<std::string>();
    if (!valid.empty() && !valid.count(s)) {
      std::string v;
      for (const auto& a : valid) v += (v.empty() ? "'" : ", '") + a + "'";
      fail(n.source(), key, "'" + s + "' is not valid; expected one of " + v);
    }
    return s;
  }

  bool boolean(const toml::node& n, const std::string& key) const {
    if (!n.is_boolean()) fail(n.source(), key, "expected true or false");
    return *n.value<bool>();
  }

  const toml::table& table(const toml::node& n, const std::string& key) const {
    if (!n.is_table()) fail(n.source(), key, "expected a table");
    return *n.as_table();
  }

  std::map<std::string, toml::source_region> where;  // dotted key -> location
  std::string file_;
};

// Reads t[leaf] into the scenario field registered as `section.name` (name defaults to leaf;
// nested tables such as start_tolerance pass "start_tolerance.a_km").
void read_numeric(Parser& p, const toml::table& t, const std::string& section,
                  const std::string& leaf, Scenario& s, const std::string& name = "") {
  const std::string dotted = section + "." + (name.empty() ? leaf : name);
  const NumericKey* nk = find_numeric_key(dotted);
  const toml::node& n = *t.get(leaf);
  s.*(nk->field) = p.number(n, dotted);
  p.where[dotted] = n.source();
}

std::vector<double> range_values(Parser& p, const toml::node& n, const std::string& key) {
  std::vector<double> out;
  if (const toml::array* arr = n.as_array()) {
    for (const toml::node& v : *arr) out.push_back(p.number(v, key));
    if (out.empty()) p.fail(n.source(), key, "empty list of values");
    return out;
  }
  if (const toml::table* t = n.as_table()) {
    p.check_keys(*t, key, {"start", "stop", "step"});
    if (!t->get("start") || !t->get("stop") || !t->get("step")) {
      p.fail(n.source(), key, "a range needs start, stop and step");
    }
    const double a = p.number(*t->get("start"), key + ".start");
    const double b = p.number(*t->get("stop"), key + ".stop");
    const double h = p.number(*t->get("step"), key + ".step");
    if (!(h > 0.0) || b < a) p.fail(n.source(), key, "range needs step > 0 and stop >= start");
    const long count = static_cast<long>(std::floor((b - a) / h + 1e-9)) + 1;
    if (count > 10'000'000) p.fail(n.source(), key, "range has more than 1e7 values");
    for (long k = 0; k < count; ++k) out.push_back(a + static_cast<double>(k) * h);
    return out;
  }
  p.fail(n.source(), key, "expected a list of values or { start, stop, step }");
}

void require(Parser& p, bool ok, const std::string& key, const std::string& msg) {
  if (ok) return;
  auto it = p.where.find(key);
  p.fail(it != p.where.end() ? it->second : toml::source_region{}, key, msg);
}

}  // namespace

const std::vector<NumericKey>& numeric_keys() { return kKeys; }

const NumericKey* find_numeric_key(const std::string& dotted) {
  for (const NumericKey& k : kKeys)
    if (dotted == k.name) return &k;
  return nullptr;
}

const std::vector<std::string>& trajectory_variables() { return kTrajectoryVars; }

std::vector<double> HistogramSpec::edges() const {
  std::vector<double> e;
  e.push_back(-std::numeric_limits<double>::infinity());
  const long n = static_cast<long>(std::llround((stop_km - start_km) / step_km));
  for (long k = 0; k <= n; ++k) e.push_back(start_km + static_cast<double>(k) * step_km);
  e.push_back(std::numeric_limits<double>::infinity());
  return e;
}

std::size_t Campaign::grid_point_count() const {
  std::size_t n = 1;
  for (const GridAxis& a : grid) n *= a.values.size();
  return n;
}

std::vector<int> Campaign::grid_index(std::size_t k) const {
  k /= dispersion.samples_per_point;
  std::vector<int> idx(grid.size());
  for (std::size_t ax = grid.size(); ax-- > 0;) {
    idx[ax] = static_cast<int>(k % grid[ax].values.size());
    k /= grid[ax].values.size();
  }
  return idx;
}

Scenario Campaign::sample(std::size_t k) const {
  Scenario s = grid_point(k / dispersion.samples_per_point);
  const std::size_t nk = dispersion.keys.size();
  for (std::size_t d = 0; d < nk; ++d) s.*(find_numeric_key(dispersion.keys[d].key)->field) = dispersed[k * nk + d];
  if (!tuned_weights.empty()) {
    s.weight_a = tuned_weights[k][0];
    s.weight_e = tuned_weights[k][1];
    s.weight_i = tuned_weights[k][2];
  }
  return s;
}

Scenario Campaign::grid_point(std::size_t g) const {
  Scenario s = base;
  const std::vector<int> idx = grid_index(g * dispersion.samples_per_point);
  for (std::size_t ax = 0; ax < grid.size(); ++ax) {
    s.*(find_numeric_key(grid[ax].key)->field) = grid[ax].values[idx[ax]];
    if (grid[ax].key == "gravity.degree" && order_follows_degree) s.order = s.degree;
  }
  return s;
}

Campaign parse_campaign(const std::string& text, const std::filesystem::path& name) {
  Parser p(name.string());
  toml::table root;
  try {
    root = toml::parse(text, name.string());
  } catch (const toml::parse_error& e) {
    p.fail(e.source(), "", std::string("TOML syntax error: ") + std::string(e.description()));
  }
  Campaign c;
  c.path = name;
  c.text = text;
  c.sha256 = io::sha256_hex(text);
  Scenario& s = c.base;

  p.check_keys(root, "", {"campaign", "epoch", "orbit", "gravity", "perturbations", "integrator",
                          "spacecraft", "control", "tuning", "output", "grid", "dispersion"});

  if (auto* t = root.get("campaign")) {
    const auto& tb = p.table(*t, "campaign");
    p.check_keys(tb, "campaign", {"name", "seed", "max_days"});
    if (auto* n = tb.get("name")) c.name = p.string(*n, "campaign.name");
    if (auto* n = tb.get("seed")) {
      if (!n->is_integer() || *n->value<int64_t>() < 0) p.fail(n->source(), "campaign.seed", "expected a non-negative integer");
      c.seed = static_cast<std::uint64_t>(*n->value<int64_t>());
    }
    if (tb.get("max_days")) read_numeric(p, tb, "campaign", "max_days", s);
  }
  if (c.name.empty()) c.name = name.stem().string();

  if (auto* t = root.get("epoch")) {
    const auto& tb = p.table(*t, "epoch");
    p.check_keys(tb, "epoch", {"utc"});
    if (auto* n = tb.get("utc")) {
      c.epoch_utc = p.string(*n, "epoch.utc");
      p.where["epoch.utc"] = n->source();
    }
  }

  if (auto* t = root.get("orbit")) {
    const auto& tb = p.table(*t, "orbit");
    p.check_keys(tb, "orbit", {"frame", "a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg"});
    if (auto* n = tb.get("frame")) c.frame = p.string(*n, "orbit.frame", {"moon_equator_epoch", "icrf"});
    for (const char* k : {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg"})
      if (tb.get(k)) read_numeric(p, tb, "orbit", k, s);
  }

  if (auto* t = root.get("gravity")) {
    const auto& tb = p.table(*t, "gravity");
    p.check_keys(tb, "gravity", {"model", "degree", "order", "surrogate", "surrogate_altitude_km", "surrogate_cache"});
    if (auto* n = tb.get("model")) c.gravity_model = p.string(*n, "gravity.model");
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
    if (tb.get("degree")) read_numeric(p, tb, "gravity", "degree", s);
    if (tb.get("order")) {
      read_numeric(p, tb, "gravity", "order", s);
      c.order_follows_degree = false;
    } else {
      s.order = s.degree;
    }
  }

  if (auto* t = root.get("perturbations")) {
    const auto& tb = p.table(*t, "perturbations");
    p.check_keys(tb, "perturbations", {"earth", "earth_j2", "sun", "ephemeris", "orientation"});
    if (auto* n = tb.get("earth")) c.earth = p.boolean(*n, "perturbations.earth");
    if (auto* n = tb.get("earth_j2")) c.earth_j2 = p.boolean(*n, "perturbations.earth_j2");
    if (auto* n = tb.get("sun")) c.sun = p.boolean(*n, "perturbations.sun");
    if (auto* n = tb.get("ephemeris")) c.ephemeris = p.string(*n, "perturbations.ephemeris", {"erfa", "de405"});
    if (auto* n = tb.get("orientation")) c.orientation = p.string(*n, "perturbations.orientation", {"iau2009", "de405"});
  }

  if (auto* t = root.get("integrator")) {
    const auto& tb = p.table(*t, "integrator");
    p.check_keys(tb, "integrator", {"method", "tolerance", "max_steps", "step_s"});
    if (auto* n = tb.get("method")) c.method = p.string(*n, "integrator.method", {"rkf78", "stormer"});
    if (tb.get("tolerance")) read_numeric(p, tb, "integrator", "tolerance", s);
    if (tb.get("max_steps")) read_numeric(p, tb, "integrator", "max_steps", s);
    if (tb.get("step_s")) read_numeric(p, tb, "integrator", "step_s", s);
  }

  if (auto* t = root.get("spacecraft")) {
    const auto& tb = p.table(*t, "spacecraft");
    p.check_keys(tb, "spacecraft", {"mass_kg", "fuel_kg", "thrust_mN", "isp_s"});
    for (const char* k : {"mass_kg", "fuel_kg", "thrust_mN", "isp_s"})
      if (tb.get(k)) read_numeric(p, tb, "spacecraft", k, s);
  }

  if (auto* t = root.get("control")) {
    const auto& tb = p.table(*t, "control");
    p.check_keys(tb, "control", {"law", "start_tolerance", "stop_tolerance", "weights", "shadow"});
    if (auto* n = tb.get("law")) c.law = p.string(*n, "control.law", {"none", "liu2022"});
    if (auto* n = tb.get("shadow")) c.shadow = p.string(*n, "control.shadow", {"cylindrical", "conical", "none"});
    for (const char* tol : {"start_tolerance", "stop_tolerance"}) {
      if (auto* n = tb.get(tol)) {
        const std::string sec = std::string("control.") + tol;
        const auto& tt = p.table(*n, sec);
        p.check_keys(tt, sec, {"a_km", "e", "i_deg"});
        for (const char* k : {"a_km", "e", "i_deg"})
          if (tt.get(k)) read_numeric(p, tt, "control", k, s, std::string(tol) + "." + k);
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
          read_numeric(p, tt, "control", k, s, std::string("weights.") + k);
        }
        c.weights_given = true;
      }
    }
  }

  if (auto* t = root.get("tuning")) {
    const auto& tb = p.table(*t, "tuning");
    p.check_keys(tb, "tuning", {"horizon_days", "budget", "optimizer", "per", "log10_range"});
    if (auto* n = tb.get("horizon_days")) {
      c.tuning.horizon_days = p.number(*n, "tuning.horizon_days");
      if (!(c.tuning.horizon_days > 0)) p.fail(n->source(), "tuning.horizon_days", "must be positive");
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
    if (!c.tuning.enabled) p.fail(t->source(), "tuning", "[tuning] needs [control] weights = \"optimize\"");
  }
  if (c.tuning.enabled && c.law != "liu2022") p.fail({}, "control.weights", "\"optimize\" needs law = \"liu2022\"");

  if (auto* t = root.get("output")) {
    const auto& tb = p.table(*t, "output");
    p.check_keys(tb, "output", {"trajectory_step_min", "trajectory", "altitude_histogram_km", "e_fraction_bound"});
    if (auto* n = tb.get("trajectory_step_min")) {
      c.trajectory_step_min = p.number(*n, "output.trajectory_step_min");
      if (c.trajectory_step_min < 0) p.fail(n->source(), "output.trajectory_step_min", "must be >= 0 (0: no trajectories)");
    }
    if (auto* n = tb.get("trajectory")) {
      const toml::array* arr = n->as_array();
      if (!arr) p.fail(n->source(), "output.trajectory", "expected a list of variable names");
      c.trajectory.clear();
      std::set<std::string> valid(kTrajectoryVars.begin(), kTrajectoryVars.end());
      for (const toml::node& v : *arr) c.trajectory.push_back(p.string(v, "output.trajectory", valid));
    }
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
    if (tb.get("e_fraction_bound")) read_numeric(p, tb, "output", "e_fraction_bound", s);
  }

  if (auto* t = root.get("grid")) {
    const auto& tb = p.table(*t, "grid");
    for (auto&& [k, v] : tb) {
      const std::string key(k.str());
      if (!find_numeric_key(key)) {
        std::string valid;
        for (const auto& nk : kKeys) valid += (valid.empty() ? "" : ", ") + std::string(nk.name);
        p.fail(k.source(), "grid." + key, "not a numeric campaign key; valid: " + valid);
      }
      c.grid.push_back({key, range_values(p, v, "grid." + key)});
      p.where[key] = k.source();
    }
  }

  if (auto* t = root.get("dispersion")) {
    const auto& tb = p.table(*t, "dispersion");
    for (auto&& [k, v] : tb) {
      const std::string key(k.str());
      const std::string dotted = "dispersion." + key;
      if (key == "samples_per_point") {
        if (!v.is_integer() || *v.value<int64_t>() < 1 || *v.value<int64_t>() > 10'000'000)
          p.fail(v.source(), dotted, "expected an integer in [1, 1e7]");
        c.dispersion.samples_per_point = static_cast<std::size_t>(*v.value<int64_t>());
        continue;
      }
      if (key == "sampler") {
        const std::string sm = p.string(v, dotted, {"random", "lhs", "sobol"});
        c.dispersion.sampler = sm == "lhs" ? Sampler::kLhs : sm == "sobol" ? Sampler::kSobol : Sampler::kRandom;
        continue;
      }
      if (!find_numeric_key(key)) {
        p.fail(k.source(), dotted, "not a numeric campaign key (nor samples_per_point or sampler)");
      }
      const auto& spec = p.table(v, dotted);
      if (spec.size() != 1) p.fail(v.source(), dotted, "give exactly one of normal, normal_pct, uniform");
      DispersionSpec d;
      d.key = key;
      if (auto* n = spec.get("normal")) {
        d.dist = Distribution::kNormal;
        d.a = p.number(*n, dotted + ".normal");
        if (!(d.a >= 0)) p.fail(n->source(), dotted + ".normal", "sigma must be >= 0");
      } else if (auto* n2 = spec.get("normal_pct")) {
        d.dist = Distribution::kNormalPct;
        d.a = p.number(*n2, dotted + ".normal_pct");
        if (!(d.a >= 0)) p.fail(n2->source(), dotted + ".normal_pct", "percentage must be >= 0");
      } else if (auto* n3 = spec.get("uniform")) {
        const toml::array* arr = n3->as_array();
        if (!arr || arr->size() != 2) p.fail(n3->source(), dotted + ".uniform", "expected [low, high] offsets");
        d.dist = Distribution::kUniform;
        d.a = p.number(*arr->get(0), dotted + ".uniform");
        d.b = p.number(*arr->get(1), dotted + ".uniform");
        if (!(d.b >= d.a)) p.fail(n3->source(), dotted + ".uniform", "needs high >= low");
      } else {
        p.fail(v.source(), dotted, "expected { normal = sigma }, { normal_pct = p } or { uniform = [lo, hi] }");
      }
      c.dispersion.keys.push_back(d);
    }
  }

  // Physical checks on the base and on every grid value.
  auto check = [&](const Scenario& x) {
    require(p, x.max_days > 0 && x.max_days <= 36500, "campaign.max_days", "must be in (0, 36500] days");
    require(p, x.a_km > 1738.0, "orbit.a_km", "must be above the Moon's reference radius 1738 km; got " + std::to_string(x.a_km));
    require(p, x.e >= 0.0 && x.e < 1.0, "orbit.e", "must satisfy 0 <= e < 1; got " + std::to_string(x.e));
    require(p, x.a_km * (1.0 - x.e) > 1738.0, "orbit.e", "periapsis a (1 - e) lies below the lunar surface (1738 km)");
    require(p, x.i_deg >= 0.0 && x.i_deg <= 180.0, "orbit.i_deg", "must be in [0, 180] degrees");
    require(p, x.degree >= 0 && x.degree == std::floor(x.degree), "gravity.degree", "must be a non-negative integer");
    require(p, x.order >= 0 && x.order <= x.degree && x.order == std::floor(x.order), "gravity.order", "must be an integer in [0, degree]");
    require(p, x.tolerance > 0 && x.tolerance <= 1e-3, "integrator.tolerance", "must be in (0, 1e-3]");
    require(p, x.step_s > 0 && x.step_s <= 600, "integrator.step_s", "must be in (0, 600] seconds");
    require(p, x.mass_kg > 0, "spacecraft.mass_kg", "must be positive");
    require(p, x.fuel_kg >= 0 && x.fuel_kg < x.mass_kg, "spacecraft.fuel_kg", "must be >= 0 and below mass_kg");
    require(p, x.thrust_mN >= 0, "spacecraft.thrust_mN", "must be >= 0");
    require(p, x.isp_s > 0, "spacecraft.isp_s", "must be positive");
    require(p, x.start_a_km > 0 && x.start_e > 0 && x.start_i_deg > 0, "control.start_tolerance", "tolerances must be positive");
    require(p, x.stop_a_km > 0 && x.stop_e > 0 && x.stop_i_deg > 0, "control.stop_tolerance", "tolerances must be positive");
    require(p, x.stop_a_km <= x.start_a_km && x.stop_e <= x.start_e && x.stop_i_deg <= x.start_i_deg,
            "control.stop_tolerance", "each stop tolerance must not exceed its start tolerance (hysteresis)");
    require(p, !c.weights_given || (x.weight_a > 0 && x.weight_e > 0 && x.weight_i > 0), "control.weights", "weights must be positive");
    require(p, x.e_fraction_bound > 0, "output.e_fraction_bound", "must be positive");
  };
  check(c.base);
  for (const GridAxis& ax : c.grid) {
    for (double v : ax.values) {
      Scenario x = c.base;
      x.*(find_numeric_key(ax.key)->field) = v;
      if (ax.key == "gravity.degree" && !p.where.count("gravity.order")) x.order = v;
      try {
        check(x);
      } catch (const CampaignError& e) {
        p.fail(p.where[ax.key], "grid." + ax.key, "value " + std::to_string(v) + " is invalid: " + e.what());
      }
    }
  }
  if (c.sample_count() > 100'000'000) p.fail({}, "grid", "more than 1e8 samples");

  // Dispersed values, drawn once (the input table): value of key d for sample k.
  const std::size_t nk = c.dispersion.keys.size(), n_points = c.grid_point_count();
  const std::size_t N = c.dispersion.samples_per_point;
  c.dispersed.assign(c.sample_count() * nk, 0.0);
  for (std::size_t d = 0; d < nk; ++d) {
    const DispersionSpec& spec = c.dispersion.keys[d];
    const std::vector<double> u = c.dispersion.units(c.seed, spec, n_points);
    const auto field = find_numeric_key(spec.key)->field;
    for (std::size_t g = 0; g < n_points; ++g) {
      const double nominal = c.grid_point(g).*field;
      for (std::size_t j = 0; j < N; ++j)
        c.dispersed[(g * N + j) * nk + d] = DispersionSet::value(spec, u[g * N + j], nominal);
    }
  }
  return c;
}

Campaign load_campaign(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CampaignError(path.string() + ": cannot read campaign file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_campaign(ss.str(), path);
}

}  // namespace perilune::campaigns
