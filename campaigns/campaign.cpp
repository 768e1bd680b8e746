#include "campaigns/campaign.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "campaigns/campaign_parser.hpp"
#include "campaigns/mission_kind.hpp"
#include "campaigns/kind_registry.hpp"
#include "campaigns/grid_refinement.hpp"
#include "campaigns/precision_stop.hpp"
#include "campaigns/sensitivity.hpp"
#include "io/sha256.hpp"

namespace perilune::campaigns {

// --- CampaignParser

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<std::string> closest_names(const std::string& given, const std::vector<std::string>& valid) {
  const std::size_t limit = std::max<std::size_t>(2, given.size() / 3);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const std::string& v : valid) {
    const std::size_t d = edit_distance(given, v);
    if (d <= limit) scored.push_back({d, v});
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (std::size_t k = 0; k < scored.size() && k < 3; ++k) out.push_back(scored[k].second);
  return out;
}

std::string did_you_mean(const std::string& given, const std::vector<std::string>& valid) {
  const std::vector<std::string> best = closest_names(given, valid);
  if (best.empty()) return "";
  std::string s = " (did you mean ";
  for (std::size_t k = 0; k < best.size(); ++k) s += (k == 0 ? "'" : k + 1 == best.size() ? " or '" : ", '") + best[k] + "'";
  return s + "?)";
}

void CampaignParser::fail(const toml::source_region& loc, const std::string& key, const std::string& msg) const {
  std::ostringstream o;
  o << file_;
  if (loc.begin.line > 0) o << ":" << loc.begin.line;
  o << ": ";
  if (!key.empty()) o << "key '" << key << "': ";
  o << msg;
  throw CampaignError(o.str());
}

void CampaignParser::fail_at(const std::string& where_key, const std::string& shown_key, const std::string& msg) const {
  auto it = where_.find(where_key);
  fail(it != where_.end() ? it->second : toml::source_region{}, shown_key, msg);
}

void CampaignParser::check_keys(const toml::table& t, const std::string& section,
                                const std::set<std::string>& allowed) const {
  for (auto&& [k, v] : t) {
    if (!allowed.count(std::string(k.str()))) {
      std::string valid;
      for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
      const std::string hint = did_you_mean(std::string(k.str()), std::vector<std::string>(allowed.begin(), allowed.end()));
      fail(k.source(), section.empty() ? std::string(k.str()) : section + "." + std::string(k.str()),
           "unknown key" + std::string(section.empty() ? " (unknown section)" : "") + hint + "; valid " +
               (section.empty() ? "sections" : "keys") + ": " + valid);
    }
    (void)v;
  }
}

double CampaignParser::number(const toml::node& n, const std::string& key) const {
  if (auto d = n.value<double>(); d && (n.is_floating_point() || n.is_integer())) return *d;
  fail(n.source(), key, "expected a number");
}

std::string CampaignParser::string(const toml::node& n, const std::string& key, const std::set<std::string>& valid) const {
  if (!n.is_string()) fail(n.source(), key, "expected a string");
  std::string s = *n.value<std::string>();
  if (!valid.empty() && !valid.count(s)) {
    std::string v;
    for (const auto& a : valid) v += (v.empty() ? "'" : ", '") + a + "'";
    fail(n.source(), key, "'" + s + "' is not valid" + did_you_mean(s, std::vector<std::string>(valid.begin(), valid.end())) + "; expected one of " + v);
  }
  return s;
}

bool CampaignParser::boolean(const toml::node& n, const std::string& key) const {
  if (!n.is_boolean()) fail(n.source(), key, "expected true or false");
  return *n.value<bool>();
}

const toml::table& CampaignParser::table(const toml::node& n, const std::string& key) const {
  if (!n.is_table()) fail(n.source(), key, "expected a table");
  return *n.as_table();
}

long long CampaignParser::integer(const toml::node& n, const std::string& key, long long lo, long long hi) const {
  if (!n.is_integer() || *n.value<int64_t>() < lo || *n.value<int64_t>() > hi)
    fail(n.source(), key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return *n.value<int64_t>();
}

void CampaignParser::read_numeric(const toml::table& t, const std::string& section, const std::string& leaf,
                                  Scenario& s, const std::string& name) {
  const std::string dotted = section + "." + (name.empty() ? leaf : name);
  std::size_t idx = keys_.size();
  for (std::size_t k = 0; k < keys_.size(); ++k)
    if (keys_[k].name == dotted) idx = k;
  if (idx == keys_.size()) throw std::logic_error("key " + dotted + " is not in the kind's key table");
  const toml::node& n = *t.get(leaf);
  s[idx] = number(n, dotted);
  where_[dotted] = n.source();
}

void CampaignParser::read_numerics(const toml::table& t, const std::string& section,
                                   const std::vector<std::string>& leaves, Scenario& s) {
  for (const std::string& k : leaves)
    if (t.get(k)) read_numeric(t, section, k, s);
}

// --- Campaign

const std::vector<NumericKey>& Campaign::keys() const { return kind->keys(); }

std::size_t Campaign::key_index(const std::string& dotted) const {
  const auto& k = keys();
  for (std::size_t i = 0; i < k.size(); ++i)
    if (k[i].name == dotted) return i;
  return static_cast<std::size_t>(-1);
}

const NumericKey* Campaign::find_key(const std::string& dotted) const {
  const std::size_t i = key_index(dotted);
  return i == static_cast<std::size_t>(-1) ? nullptr : &keys()[i];
}

std::size_t Campaign::grid_point_count() const {
  std::size_t n = 1;
  for (const GridAxis& a : grid) n *= a.values.size();
  return n;
}

std::vector<int> Campaign::grid_index(std::size_t k) const {
  if (k >= base_sample_count()) return std::vector<int>(grid.size(), -1);
  k /= dispersion.samples_per_point;
  std::vector<int> idx(grid.size());
  for (std::size_t ax = grid.size(); ax-- > 0;) {
    idx[ax] = static_cast<int>(k % grid[ax].values.size());
    k /= grid[ax].values.size();
  }
  return idx;
}

Scenario Campaign::sample(std::size_t k) const {
  if (k >= base_sample_count()) {
    const RefineSlot& slot = refine_slots[k - base_sample_count()];
    Scenario s = base;
    const int step = 1 << refine.levels;
    for (std::size_t ax = 0; ax < grid.size(); ++ax) {
      const std::vector<double>& v = grid[ax].values;
      const bool refined = std::find(refine.axes.begin(), refine.axes.end(), ax) != refine.axes.end();
      const int f = slot.fine[ax];
      const std::size_t b = static_cast<std::size_t>(refined ? f / step : f);
      const int rem = refined ? f % step : 0;
      s[key_index(grid[ax].key)] = rem == 0 ? v[b] : v[b] + (v[b + 1] - v[b]) * rem / static_cast<double>(step);
    }
    kind->complete(s);
    if (!overrides.empty() && k < overrides.size())
      for (const auto& [key, val] : overrides[k]) s[key] = val;
    return s;
  }
  Scenario s = grid_point(k / dispersion.samples_per_point);
  const std::size_t nk = dispersion.keys.size();
  for (std::size_t d = 0; d < nk; ++d) s[key_index(dispersion.keys[d].key)] = dispersed[k * nk + d];
  if (complete_after_dispersion) kind->complete(s);
  if (!overrides.empty())
    for (const auto& [key, v] : overrides[k]) s[key] = v;
  return s;
}

bool Campaign::is_dispersed(const std::string& dotted) const {
  for (const DispersionSpec& d : dispersion.keys)
    if (d.key == dotted) return true;
  return false;
}

std::string Campaign::value_origin(const Scenario& s, const std::string& dotted) const {
  const NumericKey* k = find_key(dotted);
  const std::string unit = k && k->unit != "1" ? " " + k->unit : "";
  const std::string v = number_text(s[key_index(dotted)]) + unit;
  return is_dispersed(dotted) ? "the dispersion of " + dotted + " drew " + v : dotted + " = " + v;
}

std::string invalid_sample(const Campaign& c, const Scenario& s) {
  // The kind's own reason first: it names the physical state ("initial altitude -43.3 km").
  std::string why = c.kind->invalid_start(c, s);
  if (!why.empty()) return why;
  for (const DispersionSpec& d : c.dispersion.keys) {
    const NumericKey& key = *c.find_key(d.key);
    const double x = s[c.key_index(d.key)];
    if (!key.range.contains(x))
      return c.value_origin(s, d.key) + ", outside its valid range " + key.range.describe() + (key.unit != "1" ? " " + key.unit : "");
  }
  return "";
}

Scenario Campaign::grid_point(std::size_t g) const {
  Scenario s = base;
  const std::vector<int> idx = grid_index(g * dispersion.samples_per_point);
  for (std::size_t ax = 0; ax < grid.size(); ++ax) s[key_index(grid[ax].key)] = grid[ax].values[idx[ax]];
  if (!grid.empty()) kind->complete(s);
  return s;
}

std::size_t Campaign::trajectory_length() const {
  if (trajectory_step_min <= 0 || trajectory.empty()) return 0;
  return static_cast<std::size_t>(std::floor(horizon_days * 1440.0 / trajectory_step_min + 1e-9)) + 1;
}

namespace {

// The most samples a campaign may have (grid points x samples_per_point, refinement candidates).
constexpr double kMaxSamples = 1e8;

std::vector<double> range_values(CampaignParser& p, const toml::node& n, const std::string& key) {
  std::vector<double> out;
  if (const toml::array* arr = n.as_array()) {
    for (const toml::node& v : *arr) out.push_back(p.number(v, key));
    if (out.empty()) p.fail(n.source(), key, "empty list of values");
    return out;
  }
  if (const toml::table* t = n.as_table()) {
    p.check_keys(*t, key, {"start", "stop", "step"});
    if (!t->get("start") || !t->get("stop") || !t->get("step")) p.fail(n.source(), key, "a range needs start, stop and step");
    const double a = p.number(*t->get("start"), key + ".start");
    const double b = p.number(*t->get("stop"), key + ".stop");
    const double h = p.number(*t->get("step"), key + ".step");
    if (!(h > 0.0) || !(b >= a) || !std::isfinite(a) || !std::isfinite(b))
      p.fail(n.source(), key, "range needs finite start and stop, step > 0 and stop >= start");
    const double count_d = std::floor((b - a) / h + 1e-9) + 1;
    if (!(count_d <= 10'000'000)) p.fail(n.source(), key, "range has more than 1e7 values");
    const long count = static_cast<long>(count_d);
    for (long k = 0; k < count; ++k) out.push_back(a + static_cast<double>(k) * h);
    return out;
  }
  p.fail(n.source(), key, "expected a list of values or { start, stop, step }");
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// An unknown numeric key: the closest valid keys when some are close, else the full list.
std::string valid_key_hint(const std::string& key, const std::vector<std::string>& key_names) {
  const std::string hint = did_you_mean(key, key_names);
  return hint.empty() ? "; valid: " + joined(key_names) : hint;
}

// Reads [campaign] kind before anything else: the kind decides which sections are valid.
std::unique_ptr<MissionKind> kind_of(const toml::table& root, const std::string& file, const KindRegistry& kinds) {
  std::string name = kinds.default_name();
  CampaignParser p0(file);
  if (const toml::node* t = root.get("campaign"); t && t->is_table()) {
    if (const toml::node* n = t->as_table()->get("kind")) {
      const std::vector<std::string> names = kinds.names();
      name = p0.string(*n, "campaign.kind", std::set<std::string>(names.begin(), names.end()));
    }
  }
  std::unique_ptr<MissionKind> kind = kinds.make(name);
  if (!kind) p0.fail(root.source(), "campaign.kind", "no mission kind is registered under '" + name + "'");
  return kind;
}

// The kind's one-value result columns: what sensitivity and refinement may analyse.
std::set<std::string> scalar_columns(const Campaign& c) {
  std::set<std::string> names;
  for (const io::ResultColumn& col : c.kind->schema(c).columns)
    if (col.width == 1) names.insert(col.name);
  return names;
}

// [statistics]: sensitivity = "none" | "sobol", sensitivity_columns, bootstrap_resamples.
void read_statistics_section(CampaignParser& p, const toml::table& t, Campaign& c) {
  p.check_keys(t, "statistics", {"sensitivity", "sensitivity_columns", "bootstrap_resamples"});
  SensitivitySettings& s = c.sensitivity;
  if (auto* n = t.get("sensitivity")) s.method = p.string(*n, "statistics.sensitivity", {"none", "sobol"});
  if (auto* n = t.get("bootstrap_resamples"))
    s.bootstrap = static_cast<std::size_t>(p.integer(*n, "statistics.bootstrap_resamples", 0, 100000));
  const std::set<std::string> valid = scalar_columns(c);
  if (auto* n = t.get("sensitivity_columns")) {
    const toml::array* arr = n->as_array();
    if (!arr || arr->empty()) p.fail(n->source(), "statistics.sensitivity_columns", "expected a non-empty list of result column names");
    for (const toml::node& v : *arr) {
      const std::string col = p.string(v, "statistics.sensitivity_columns", valid);
      if (std::find(s.columns.begin(), s.columns.end(), col) != s.columns.end())
        p.fail(v.source(), "statistics.sensitivity_columns", "'" + col + "' given twice");
      s.columns.push_back(col);
    }
  }
  if (!s.enabled()) return;
  if (s.columns.empty()) s.columns = c.kind->statistics().metrics;
  const toml::source_region& where = t.get("sensitivity")->source();
  if (c.dispersion.keys.empty())
    p.fail(where, "statistics.sensitivity", "\"sobol\" needs dispersed inputs: add keys to [dispersion]");
  if (c.dispersion.samples_per_point < 2)
    p.fail(where, "statistics.sensitivity", "\"sobol\" needs [dispersion] samples_per_point >= 2 (the base sample size N; the campaign flies N (d + 2) per grid point)");
  s.base_samples = c.dispersion.samples_per_point;
  const double total = static_cast<double>(c.grid_point_count()) * static_cast<double>(s.base_samples) *
                       static_cast<double>(c.dispersion.keys.size() + 2);
  if (total > 100'000'000) p.fail(where, "statistics.sensitivity", "the Saltelli design would fly more than 1e8 samples");
}

// [events]: name = "expression" (campaigns/event_expression.hpp). A name is a /statistics
// dataset prefix: an identifier, not one of the kind's own proportions or metrics.
void read_events_section(CampaignParser& p, const toml::table& t, Campaign& c) {
  const io::ResultSchema schema = c.kind->schema(c);
  const StatisticsSpec own = c.kind->statistics();
  for (auto&& [k, v] : t) {
    const std::string name(k.str()), key = "events." + name;
    bool identifier = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char ch : name) identifier &= std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    if (!identifier) p.fail(k.source(), key, "an event name is a /statistics dataset name: letters, digits and _, not starting with a digit");
    bool taken = std::find(own.metrics.begin(), own.metrics.end(), name) != own.metrics.end() || name == "survival";
    for (const auto& prop : own.proportions) taken |= prop.name == name;
    if (taken) p.fail(k.source(), key, "'" + name + "' is already a /statistics dataset of this kind; choose another name");
    const std::string text = p.string(v, key);
    try {
      c.events.push_back({name, EventExpression(text, schema)});
    } catch (const EventError& e) {
      p.fail(v.source(), key, std::string("\"") + text + "\": " + e.what());
    }
  }
}

// [grid] refine = { value = "<column>", levels = K, threshold = t, axes = ["<grid key>", ...] }.
void read_refinement(CampaignParser& p, const toml::node& n, Campaign& c) {
  const std::string where = "grid.refine";
  const toml::table& t = p.table(n, where);
  p.check_keys(t, where, {"value", "levels", "threshold", "axes"});
  GridRefinement& r = c.refine;
  const std::set<std::string> columns = scalar_columns(c);
  if (!t.get("value") || !t.get("levels")) p.fail(n.source(), where, "needs value (a result column) and levels (1-8)");
  r.value = p.string(*t.get("value"), where + ".value", columns);
  r.levels = static_cast<int>(p.integer(*t.get("levels"), where + ".levels", 1, 8));
  if (auto* x = t.get("threshold")) {
    r.threshold = p.number(*x, where + ".threshold");
    if (!(r.threshold > 0) || !std::isfinite(r.threshold)) p.fail(x->source(), where + ".threshold", "must be a finite relative difference > 0");
  }
  std::vector<std::string> names;
  for (std::size_t a = 0; a < c.grid.size(); ++a)
    if (c.grid[a].values.size() >= 2) names.push_back(c.grid[a].key);
  if (names.empty()) p.fail(n.source(), where, "needs a grid axis with at least two values");
  std::vector<std::string> chosen = names;
  if (auto* x = t.get("axes")) {
    const toml::array* arr = x->as_array();
    if (!arr || arr->empty()) p.fail(x->source(), where + ".axes", "expected a non-empty list of grid keys");
    chosen.clear();
    for (const toml::node& v : *arr) chosen.push_back(p.string(v, where + ".axes", std::set<std::string>(names.begin(), names.end())));
  }
  for (std::size_t a = 0; a < c.grid.size(); ++a)
    if (std::find(chosen.begin(), chosen.end(), c.grid[a].key) != chosen.end()) r.axes.push_back(a);
  if (c.dispersion.samples_per_point != 1 || !c.dispersion.keys.empty())
    p.fail(n.source(), where, "refines a map of single samples; remove [dispersion] (or refine its mean in a separate campaign)");
  if (c.sensitivity.enabled()) p.fail(n.source(), where, "cannot be combined with [statistics] sensitivity");
}

}  // namespace

namespace {

// [campaign]: name, seed, max_days (and the kind's own keys there).
void read_campaign_section(CampaignParser& p, const toml::table& tb, const std::set<std::string>& allowed, Campaign& c, Scenario& s) {
  p.check_keys(tb, "campaign", allowed);
  if (auto* n = tb.get("name")) c.name = p.string(*n, "campaign.name");
  if (auto* n = tb.get("seed")) {
    if (!n->is_integer() || *n->value<int64_t>() < 0) p.fail(n->source(), "campaign.seed", "expected a non-negative integer");
    c.seed = static_cast<std::uint64_t>(*n->value<int64_t>());
  }
  if (tb.get("max_days")) p.read_numeric(tb, "campaign", "max_days", s);
}

// [output]'s generic keys: the trajectory step and variables (checked against the kind's).
void read_output_section(CampaignParser& p, const toml::table& tb, Campaign& c) {
  if (auto* n = tb.get("trajectory_step_min")) {
    c.trajectory_step_min = p.number(*n, "output.trajectory_step_min");
    if (!(c.trajectory_step_min >= 0)) p.fail(n->source(), "output.trajectory_step_min", "must be >= 0 (0: no trajectories)");
  }
  if (auto* n = tb.get("trajectory")) {
    const toml::array* arr = n->as_array();
    if (!arr) p.fail(n->source(), "output.trajectory", "expected a list of variable names");
    c.trajectory.clear();
    std::set<std::string> valid;
    for (const io::TrajectoryVariable& v : c.kind->schema(c).trajectory) valid.insert(v.name);
    for (const toml::node& v : *arr) c.trajectory.push_back(p.string(v, "output.trajectory", valid));
  }
}

// [grid]: one axis per numeric key; returns grid.refine's node (nullptr when absent).
const toml::node* read_grid_section(CampaignParser& p, const toml::table& tb, const std::vector<std::string>& key_names, Campaign& c) {
  const toml::node* refine_node = nullptr;
  for (auto&& [k, v] : tb) {
    const std::string key(k.str());
    if (key == "refine") {
      refine_node = &v;
      continue;
    }
    if (!c.find_key(key)) p.fail(k.source(), "grid." + key, "not a numeric campaign key (nor refine)" + valid_key_hint(key, key_names));
    for (const GridAxis& ax : c.grid)
      if (ax.key == key) p.fail(k.source(), "grid." + key, "given twice");
    c.grid.push_back({key, range_values(p, v, "grid." + key)});
    p.note(key, k.source());
    // Refused as soon as the axes multiply past the bound: before the next axis is laid out,
    // and before any value is checked (a grid of 10^12 points is said no to in microseconds).
    double points = 1.0;
    for (const GridAxis& ax : c.grid) points *= static_cast<double>(ax.values.size());
    if (points > kMaxSamples)
      p.fail(k.source(), "grid." + key, "the grid would have " + number_text(points) + " points, more than 1e8 samples");
  }
  return refine_node;
}

// The text of a node as the file gave it (toml++ regions: 1-based lines and columns, the end
// one past the last character).
std::string source_text(const std::string& text, const toml::source_region& r) {
  if (r.begin.line == 0 || r.end.line < r.begin.line) return "";
  auto offset_of = [&](const toml::source_position& pos) {
    std::size_t off = 0;
    for (toml::source_index line = 1; line < pos.line && off != std::string::npos; ++line) {
      off = text.find('\n', off);
      if (off != std::string::npos) ++off;
    }
    return off == std::string::npos ? text.size() : std::min(text.size(), off + pos.column - 1);
  };
  const std::size_t a = offset_of(r.begin), b = offset_of(r.end);
  return b > a ? text.substr(a, b - a) : "";
}

const char* const kDistributionNames = "normal, normal_pct, uniform, truncated_normal, lognormal, rayleigh, discrete";

double finite_number(CampaignParser& p, const toml::node& n, const std::string& key, const std::string& what) {
  const double x = p.number(n, key);
  if (!std::isfinite(x)) p.fail(n.source(), key, what + " must be finite");
  return x;
}

double non_negative(CampaignParser& p, const toml::node& n, const std::string& key, const std::string& what) {
  const double x = finite_number(p, n, key, what);
  if (!(x >= 0)) p.fail(n.source(), key, what + " must be finite and >= 0");
  return x;
}

// { truncated_normal = { sigma = S, min = LO, max = HI } } (either bound optional, absolute values).
void read_truncated_normal(CampaignParser& p, const toml::node& n, const std::string& key, DispersionSpec& d) {
  const toml::table& t = p.table(n, key);
  p.check_keys(t, key, {"sigma", "min", "max"});
  if (!t.get("sigma")) p.fail(n.source(), key, "needs sigma (and min, max or both: absolute bounds in the key's unit)");
  d.dist = Distribution::kTruncatedNormal;
  d.a = non_negative(p, *t.get("sigma"), key + ".sigma", "sigma");
  if (auto* x = t.get("min")) d.min = finite_number(p, *x, key + ".min", "min");
  if (auto* x = t.get("max")) d.max = finite_number(p, *x, key + ".max", "max");
  if (!t.get("min") && !t.get("max")) p.fail(n.source(), key, "give min, max or both (without bounds it is { normal = sigma })");
  if (!(d.max > d.min)) p.fail(n.source(), key, "needs min < max");
}

// { lognormal = { median = M, sigma_ln = S } } (median optional: the nominal value).
void read_lognormal(CampaignParser& p, const toml::node& n, const std::string& key, DispersionSpec& d) {
  const toml::table& t = p.table(n, key);
  p.check_keys(t, key, {"median", "sigma_ln"});
  if (!t.get("sigma_ln")) p.fail(n.source(), key, "needs sigma_ln (the standard deviation of ln x) and optionally median (default: the nominal value)");
  d.dist = Distribution::kLognormal;
  d.a = non_negative(p, *t.get("sigma_ln"), key + ".sigma_ln", "sigma_ln");
  d.b = std::numeric_limits<double>::quiet_NaN();
  if (auto* x = t.get("median")) {
    d.b = finite_number(p, *x, key + ".median", "median");
    if (!(d.b > 0)) p.fail(x->source(), key + ".median", "must be positive (a lognormal value is positive)");
  }
}

// { discrete = { values = [...], weights = [...] } } (weights optional: equal).
void read_discrete(CampaignParser& p, const toml::node& n, const std::string& key, DispersionSpec& d) {
  const toml::table& t = p.table(n, key);
  p.check_keys(t, key, {"values", "weights"});
  const toml::array* values = t.get("values") ? t.get("values")->as_array() : nullptr;
  if (!values || values->empty()) p.fail(n.source(), key, "needs values = [v1, v2, ...] (and optionally weights of the same length)");
  d.dist = Distribution::kDiscrete;
  for (const toml::node& v : *values) d.values.push_back(finite_number(p, v, key + ".values", "each value"));
  if (auto* w = t.get("weights")) {
    const toml::array* arr = w->as_array();
    if (!arr || arr->size() != values->size())
      p.fail(w->source(), key + ".weights", "expected a list of " + std::to_string(values->size()) + " weights, one per value");
    for (const toml::node& x : *arr) d.weights.push_back(non_negative(p, x, key + ".weights", "each weight"));
  } else {
    d.weights.assign(d.values.size(), 1.0);
  }
  double total = 0.0;
  for (double w : d.weights) total += w;
  if (!(total > 0) || !std::isfinite(total)) p.fail(n.source(), key + ".weights", "the weights must have a positive finite sum");
  for (double& w : d.weights) w /= total;
}

// One dispersed key: exactly one distribution (dispersion.hpp).
DispersionSpec read_dispersion_spec(CampaignParser& p, const std::string& key, const toml::node& v, const std::string& text) {
  const std::string dotted = "dispersion." + key;
  const auto& spec = p.table(v, dotted);
  if (spec.size() != 1) p.fail(v.source(), dotted, std::string("give exactly one of ") + kDistributionNames);
  DispersionSpec d;
  d.key = key;
  d.text = source_text(text, v.source());
  const auto first = spec.begin();  // toml++'s iterator owns the (key, node) pair it yields
  const toml::key& name_key = first->first;
  const toml::node& n = first->second;
  const std::string name(name_key.str()), sub = dotted + "." + name;
  if (name == "normal") {
    d.dist = Distribution::kNormal;
    d.a = non_negative(p, n, sub, "sigma");
  } else if (name == "normal_pct") {
    d.dist = Distribution::kNormalPct;
    d.a = non_negative(p, n, sub, "the percentage");
  } else if (name == "uniform") {
    const toml::array* arr = n.as_array();
    if (!arr || arr->size() != 2) p.fail(n.source(), sub, "expected [low, high] offsets");
    d.dist = Distribution::kUniform;
    d.a = p.number(*arr->get(0), sub);
    d.b = p.number(*arr->get(1), sub);
    if (!(d.b >= d.a) || !std::isfinite(d.a) || !std::isfinite(d.b)) p.fail(n.source(), sub, "needs finite offsets with high >= low");
  } else if (name == "truncated_normal") {
    read_truncated_normal(p, n, sub, d);
  } else if (name == "lognormal") {
    read_lognormal(p, n, sub, d);
  } else if (name == "rayleigh") {
    d.dist = Distribution::kRayleigh;
    d.a = non_negative(p, n, sub, "the scale S");
  } else if (name == "discrete") {
    read_discrete(p, n, sub, d);
  } else {
    p.fail(name_key.source(), sub, std::string("unknown distribution") + did_you_mean(name, {"normal", "normal_pct", "uniform", "truncated_normal", "lognormal", "rayleigh", "discrete"}) +
                                       "; valid: " + kDistributionNames);
  }
  return d;
}

// [dispersion]: samples_per_point, sampler, and the dispersed keys.
void read_dispersion_section(CampaignParser& p, const toml::table& tb, const std::vector<std::string>& key_names, Campaign& c) {
  for (auto&& [k, v] : tb) {
    const std::string key(k.str());
    const std::string dotted = "dispersion." + key;
    if (key == "samples_per_point") {
      c.dispersion.samples_per_point = static_cast<std::size_t>(p.integer(v, dotted, 1, 10'000'000));
      continue;
    }
    if (key == "stop") {
      c.stop = read_precision_stop(p, v);
      continue;
    }
    if (key == "sampler") {
      const std::string sm = p.string(v, dotted, {"random", "lhs", "sobol"});
      c.dispersion.sampler = sm == "lhs" ? Sampler::kLhs : sm == "sobol" ? Sampler::kSobol : Sampler::kRandom;
      continue;
    }
    if (!c.find_key(key))
      p.fail(k.source(), dotted, "not a dispersible campaign key (nor samples_per_point, sampler or stop)" + valid_key_hint(key, key_names));
    const DispersionSpec d = read_dispersion_spec(p, key, v, c.text);
    const bool uses_nominal = d.dist != Distribution::kRayleigh && d.dist != Distribution::kDiscrete &&
                              !(d.dist == Distribution::kLognormal && !std::isnan(d.b));
    bool on_grid = false;
    for (const GridAxis& ax : c.grid) on_grid |= ax.key == key;
    if (uses_nominal && std::isnan(c.base[c.key_index(key)]) && !on_grid)
      p.fail(k.source(), dotted, "disperses around the key's value, which is not given: set " + key + " (or put it in [grid])");
    for (const DispersionSpec& other : c.dispersion.keys)
      if (other.key == key) p.fail(k.source(), dotted, "given twice");
    c.dispersion.keys.push_back(d);
  }
}

// Physical checks on the base and on every grid value, then the kind's campaign-wide ones
// and the sample-count bound.
// Every key's value against its table range (an optional key only once given), then the
// kind's own checks across keys.
void check_scenario(const CampaignParser& p, const Campaign& c, const Scenario& x) {
  const std::vector<NumericKey>& keys = c.keys();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k].optional() && std::isnan(x[k])) continue;
    if (!keys[k].range.contains(x[k]))
      p.fail_at(keys[k].name, "must be " + std::string(keys[k].range.bounded() && keys[k].range.bounded_above() && keys[k].range.bounded_below() ? "in " : "") +
                                  keys[k].range.describe() + (keys[k].unit != "1" ? " " + keys[k].unit : "") + "; got " + number_text(x[k]));
  }
  c.kind->check(x, p);
}

void check_samples(CampaignParser& p, const Campaign& c) {
  const MissionKind& K = *c.kind;
  // Overflow-safe product of the axis lengths, first: nothing is checked of a campaign too large to fly.
  double total = static_cast<double>(c.dispersion.samples_per_point);
  for (const GridAxis& ax : c.grid) total *= static_cast<double>(ax.values.size());
  if (total > kMaxSamples) p.fail({}, "grid", "more than 1e8 samples (grid points x samples_per_point)");
  check_scenario(p, c, c.base);
  for (const GridAxis& ax : c.grid) {
    for (double v : ax.values) {
      Scenario x = c.base;
      x[c.key_index(ax.key)] = v;
      K.complete(x);
      try {
        check_scenario(p, c, x);
      } catch (const CampaignError& e) {
        p.fail_at(ax.key, "grid." + ax.key, "value " + std::to_string(v) + " is invalid: " + e.what());
      }
    }
  }
  K.check_campaign(c, p);
}

// grid.refine: the refinement and its candidate slots, each candidate checked.
void read_refine(CampaignParser& p, const toml::node& refine_node, Campaign& c) {
  read_refinement(p, refine_node, c);
  c.refine_slots = refinement_slots(c);
  for (std::size_t slot = 0; slot < c.refine_slots.size(); ++slot) {
    try {
      check_scenario(p, c, c.sample(c.base_sample_count() + slot));
    } catch (const CampaignError& e) {
      p.fail(refine_node.source(), "grid.refine", std::string("a refined grid point is invalid: ") + e.what());
    }
  }
  if (static_cast<double>(c.sample_count()) > 100'000'000) p.fail(refine_node.source(), "grid.refine", "more than 1e8 samples with every refinement candidate");
}

// Dispersed values, drawn once (the input table): value of key d for sample k.
void draw_dispersions(Campaign& c) {
  const std::size_t nk = c.dispersion.keys.size(), n_points = c.grid_point_count();
  const std::size_t N = c.dispersion.samples_per_point;
  if (!c.sensitivity.enabled()) c.dispersed.assign(c.sample_count() * nk, 0.0);
  else draw_saltelli_design(c);
  for (std::size_t d = 0; d < nk && !c.sensitivity.enabled(); ++d) {
    const DispersionSpec& spec = c.dispersion.keys[d];
    const std::vector<double> u = c.dispersion.units(c.seed, spec, n_points);
    const std::size_t field = c.key_index(spec.key);
    for (std::size_t g = 0; g < n_points; ++g) {
      const double nominal = c.grid_point(g)[field];
      for (std::size_t j = 0; j < N; ++j) c.dispersed[(g * N + j) * nk + d] = DispersionSet::value(spec, u[g * N + j], nominal);
    }
  }
}

// The horizon: the longest max_days of any sample.
void find_horizon(CampaignParser& p, Campaign& c) {
  const std::size_t h = c.key_index(kHorizonKey);
  c.horizon_days = c.base[h];
  bool horizon_dispersed = false;
  for (const DispersionSpec& d : c.dispersion.keys) horizon_dispersed |= d.key == kHorizonKey;
  if (horizon_dispersed) {
    for (std::size_t k = 0; k < c.sample_count(); ++k) {
      const double m = c.sample(k)[h];
      if (!(m > 0 && m <= 36500)) p.fail_at(kHorizonKey, "a dispersed value " + std::to_string(m) + " leaves (0, 36500] days");
      c.horizon_days = std::max(c.horizon_days, m);
    }
  } else {
    for (const GridAxis& ax : c.grid)
      if (ax.key == kHorizonKey)
        for (double v : ax.values) c.horizon_days = std::max(c.horizon_days, v);
  }
}

}  // namespace

Campaign parse_campaign(const std::string& text, const std::filesystem::path& name, const KindRegistry& kinds) {
  toml::table root;
  try {
    root = toml::parse(text, name.string());
  } catch (const toml::parse_error& e) {
    CampaignParser(name.string()).fail(e.source(), "", std::string("TOML syntax error: ") + std::string(e.description()));
  }
  std::unique_ptr<MissionKind> kind = kind_of(root, name.string(), kinds);
  kind->shape(root, CampaignParser(name.string()));
  const std::vector<NumericKey>& keys = kind->keys();
  CampaignParser p(name.string(), keys);
  Campaign c;
  c.path = name;
  c.text = text;
  c.sha256 = io::sha256_hex(text);
  Scenario& s = c.base;
  for (const NumericKey& k : keys) s.values.push_back(k.default_value);

  std::set<std::string> sections = {"campaign", "output", "grid", "dispersion", "statistics", "events", "rare_event"};
  for (const std::string& sec : kind->sections()) sections.insert(sec);
  p.check_keys(root, "", sections);
  auto with_kind_keys = [&](std::set<std::string> generic, const std::string& section) {
    for (const std::string& k : kind->keys_in_section(section)) generic.insert(k);
    return generic;
  };
  if (auto* t = root.get("campaign"))
    read_campaign_section(p, p.table(*t, "campaign"), with_kind_keys({"name", "seed", "max_days", "kind"}, "campaign"), c, s);
  if (c.name.empty()) c.name = name.stem().string();
  if (auto* t = root.get("output")) {
    p.check_keys(p.table(*t, "output"), "output", with_kind_keys({"trajectory_step_min", "trajectory"}, "output"));
  }
  kind->parse(root, p, s);
  c.kind = std::shared_ptr<const MissionKind>(std::move(kind));
  c.trajectory = c.kind->default_trajectory();
  if (auto* t = root.get("output")) read_output_section(p, p.table(*t, "output"), c);

  std::vector<std::string> key_names;
  for (const NumericKey& k : keys) key_names.push_back(k.name);
  const toml::node* refine_node = nullptr;
  if (auto* t = root.get("grid")) refine_node = read_grid_section(p, p.table(*t, "grid"), key_names, c);
  if (auto* t = root.get("dispersion")) read_dispersion_section(p, p.table(*t, "dispersion"), key_names, c);
  check_samples(p, c);
  if (auto* t = root.get("statistics")) read_statistics_section(p, p.table(*t, "statistics"), c);
  read_rare_event_section(p, root, c);
  if (auto* t = root.get("events")) read_events_section(p, p.table(*t, "events"), c);
  if (refine_node) read_refine(p, *refine_node, c);
  check_precision_stop(p, c);
  for (const std::string& k : c.kind->linked_keys()) c.complete_after_dispersion |= c.is_dispersed(k);
  draw_dispersions(c);
  find_horizon(p, c);
  return c;
}

Campaign load_campaign(const std::filesystem::path& path, const KindRegistry& kinds) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CampaignError(path.string() + ": cannot read campaign file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_campaign(ss.str(), path, kinds);
}

}  // namespace perilune::campaigns
