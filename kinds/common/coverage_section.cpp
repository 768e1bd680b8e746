#include "kinds/common/coverage_section.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace perilune::kinds {

namespace cov = models::coverage;

namespace {

std::vector<double> node_axis(double from, double to_inclusive, double step) {
  std::vector<double> v;
  const long n = std::lround((to_inclusive - from) / step);
  for (long k = 0; k <= n; ++k) v.push_back(from + static_cast<double>(k) * step);
  return v;
}

std::vector<double> centred_axis(double from, double to, double step) {
  std::vector<double> v;
  const long n = std::lround((to - from) / step);
  for (long k = 0; k < n; ++k) v.push_back(from + (static_cast<double>(k) + 0.5) * step);
  return v;
}

}  // namespace

std::vector<double> CoverageSettings::swath_days(double span_days) const {
  std::vector<double> v;
  for (long k = 1; static_cast<double>(k) * swath_every_days <= span_days + 1e-9; ++k) v.push_back(static_cast<double>(k) * swath_every_days);
  if (v.empty() || v.back() < span_days - 1e-9) v.push_back(span_days);
  return v;
}

std::vector<double> CoverageSettings::lat_deg() const { return grid_deg > 0 ? node_axis(-90.0, 90.0, grid_deg) : std::vector<double>{}; }
std::vector<double> CoverageSettings::lon_deg() const {
  return grid_deg > 0 ? node_axis(-180.0, 180.0 - grid_deg, grid_deg) : std::vector<double>{};
}

std::vector<campaigns::KeyDoc> coverage_key_docs() {
  const CoverageSettings d;
  auto yes_no = [](bool b) { return std::string(b ? "true" : "false"); };
  return {
      {"coverage.stations", "array of tables", "", "", "[{ name, lon_deg, lat_deg }, ...]", false,
       "ground stations whose visibility of the orbit is recorded (each name prefixes its result columns)"},
      {"coverage.stations.name", "string", "", "", "letters, digits and _, not starting with a digit", false, "the station's name"},
      {"coverage.stations.lon_deg", "number", "degree", "", "[-360, 360]", false, "the station's Moon-fixed longitude"},
      {"coverage.stations.lat_deg", "number", "degree", "", "[-90, 90]", false, "the station's Moon-fixed latitude"},
      {"coverage.grid_deg", "number", "degree", campaigns::number_text(d.grid_deg), "0, or [0.25, 30] dividing 180", false,
       "a map of every site on a lon/lat node grid of this step (0: no map)"},
      {"coverage.elevation", "string", "", d.elevation_name, "direction, topocentric", false,
       "elevation of the satellite seen from a site: direction only, or from the surface point (topocentric)"},
      {"coverage.satellites", "integer", "", std::to_string(d.satellites), "[1, 64]", false,
       "satellites on the one orbit, phased by a period over their number"},
      {"coverage.series_points", "integer", "", std::to_string(d.series_points), "[0, 100000]", false,
       "points of the stored elevation series per station and satellite (0: none)"},
      {"coverage.wrap", "boolean", "", yes_no(d.wrap), "true, false", false, "visibility runs may continue across the end of the span"},
      {"coverage.swath", "boolean", "", yes_no(d.swath), "true, false", false, "record the swath a sensor's cone sweeps along the flown track"},
      {"coverage.swath_cell_deg", "number", "degree", campaigns::number_text(d.swath_cell_deg), "[0.01, 10]", false, "the cells of the swath raster"},
      {"coverage.swath_every_days", "number", "day", campaigns::number_text(d.swath_every_days), "[0.001, 10000]", false,
       "how often the swath's covered fraction is stored"},
      {"coverage.swath_passes", "string", "", d.swath_passes, "both, ascending, descending", false, "which passes count towards the swath"},
      {"coverage.record_step_s", "number", "s", campaigns::number_text(d.record_step_s), "[0.1, 3600]", false,
       "the sampling step of the ground track for the swath"},
  };
}

void parse_coverage_section(const toml::table& t, campaigns::CampaignParser& p, CoverageSettings& s,
                            const std::vector<std::string>& numeric_leaves) {
  std::set<std::string> allowed = {"stations", "grid_deg", "elevation", "satellites", "series_points", "wrap",
                                   "swath", "swath_cell_deg", "swath_every_days", "swath_passes", "record_step_s"};
  allowed.insert(numeric_leaves.begin(), numeric_leaves.end());
  p.check_keys(t, "coverage", allowed);
  s.enabled = true;
  if (auto* n = t.get("elevation")) {
    s.elevation_name = p.string(*n, "coverage.elevation", {"direction", "topocentric"});
    s.elevation = s.elevation_name == "direction" ? cov::ElevationModel::kDirection : cov::ElevationModel::kTopocentric;
  }
  if (auto* n = t.get("grid_deg")) {
    s.grid_deg = p.number(*n, "coverage.grid_deg");
    const double cells = 180.0 / s.grid_deg;
    if (!(s.grid_deg == 0.0 || (s.grid_deg >= 0.25 && s.grid_deg <= 30 && std::abs(cells - std::round(cells)) < 1e-9)))
      p.fail(n->source(), "coverage.grid_deg", "must be 0 (no map) or a step in [0.25, 30] deg that divides 180");
  }
  if (auto* n = t.get("satellites")) s.satellites = static_cast<int>(p.integer(*n, "coverage.satellites", 1, 64));
  if (auto* n = t.get("series_points")) s.series_points = static_cast<int>(p.integer(*n, "coverage.series_points", 0, 100000));
  if (auto* n = t.get("wrap")) s.wrap = p.boolean(*n, "coverage.wrap");
  if (auto* n = t.get("swath")) s.swath = p.boolean(*n, "coverage.swath");
  if (auto* n = t.get("swath_passes")) s.swath_passes = p.string(*n, "coverage.swath_passes", {"both", "ascending", "descending"});
  auto in_range = [&](const char* key, double& v, double lo, double hi, const char* what) {
    if (auto* n = t.get(key)) {
      v = p.number(*n, std::string("coverage.") + key);
      if (!(v >= lo && v <= hi)) p.fail(n->source(), std::string("coverage.") + key, what);
    }
  };
  in_range("swath_cell_deg", s.swath_cell_deg, 0.01, 10.0, "must be in [0.01, 10] deg (cells of the swath raster)");
  in_range("swath_every_days", s.swath_every_days, 1e-3, 1e4, "must be in [0.001, 10000] days");
  in_range("record_step_s", s.record_step_s, 0.1, 3600.0, "must be in [0.1, 3600] s (the track's sampling step)");
  if (auto* n = t.get("stations")) {
    const toml::array* a = n->as_array();
    if (!a) p.fail(n->source(), "coverage.stations", "must be an array of { name, lon_deg, lat_deg } tables");
    std::set<std::string> names;
    for (const toml::node& e : *a) {
      const toml::table* st = e.as_table();
      if (!st) p.fail(e.source(), "coverage.stations", "each station is a table { name = \"...\", lon_deg = L, lat_deg = B }");
      p.check_keys(*st, "coverage.stations", {"name", "lon_deg", "lat_deg"});
      CoverageStation cs;
      const toml::node* nm = st->get("name");
      const toml::node* lo = st->get("lon_deg");
      const toml::node* la = st->get("lat_deg");
      if (!nm || !lo || !la) p.fail(e.source(), "coverage.stations", "each station needs name, lon_deg and lat_deg");
      cs.name = p.string(*nm, "coverage.stations.name");
      const bool word = !cs.name.empty() && std::all_of(cs.name.begin(), cs.name.end(), [](unsigned char ch) { return std::isalnum(ch) || ch == '_'; });
      if (!word || std::isdigit(static_cast<unsigned char>(cs.name[0])))
        p.fail(nm->source(), "coverage.stations.name", "must be a word of letters, digits and _ (it names result columns)");
      if (!names.insert(cs.name).second) p.fail(nm->source(), "coverage.stations.name", "'" + cs.name + "' is given twice");
      cs.lon_deg = p.number(*lo, "coverage.stations.lon_deg");
      cs.lat_deg = p.number(*la, "coverage.stations.lat_deg");
      if (!(std::abs(cs.lat_deg) <= 90.0)) p.fail(la->source(), "coverage.stations.lat_deg", "must be in [-90, 90] deg");
      if (!(std::abs(cs.lon_deg) <= 360.0)) p.fail(lo->source(), "coverage.stations.lon_deg", "must be in [-360, 360] deg");
      s.stations.push_back(cs);
    }
  }
}

void add_coverage_columns(const CoverageSettings& s, io::ResultSchema& schema, double span_days) {
  if (!s.enabled) return;
  using io::ColumnType;
  auto scalar = [&](const std::string& name, ColumnType type, const char* units, const std::string& what) {
    io::ResultColumn c = io::make_column(name.c_str(), type, units, what.c_str());
    schema.columns.push_back(c);
  };
  if (s.swath) {
    const std::vector<double> days = s.swath_days(span_days);
    scalar("swath_covered_fraction", ColumnType::kFloat64, "1", "cos(lat)-weighted share of the surface the camera saw by the end of the flight");
    scalar("swath_days_to_99_percent", ColumnType::kFloat64, "day", "first time 99 % of the surface had been seen (NaN: never)");
    schema.scales.push_back({"swath_days", days, "day", {}, {}, "coverage"});
    io::ResultColumn c = io::make_column("swath_fraction", ColumnType::kFloat64, "1", "covered share of the surface at each /coverage/swath_days");
    c.group = "coverage";
    c.shape = {days.size()};
    c.width = days.size();
    c.scales = {"swath_days"};
    schema.columns.push_back(c);
  }
  if (!s.visibility()) return;
  scalar("coverage_span_days", ColumnType::kFloat64, "day", "span the visibility is counted over (one period of the orbit)");
  scalar("coverage_continuous_fraction", ColumnType::kFloat64, "1",
         "cos(lat)-weighted share of a cell-centred grid of [coverage] grid_deg seen without a gap by the constellation");
  scalar("coverage_satellites_needed", ColumnType::kInt32, "1",
         "largest min_satellites of the map's sites that see the orbit at all (the study's rule)");
  scalar("coverage_never_visible_fraction", ColumnType::kFloat64, "1",
         "cos(lat)-weighted share of the cell-centred grid that never sees a satellite above the mask");
  for (const CoverageStation& st : s.stations) {
    scalar(st.name + "_max_visibility_days", ColumnType::kFloat64, "day", "station " + st.name + ": longest continuous visibility of one satellite");
    scalar(st.name + "_longest_gap_days", ColumnType::kFloat64, "day", "station " + st.name + ": longest time no satellite is visible (0: continuous)");
    scalar(st.name + "_min_best_elevation_deg", ColumnType::kFloat64, "degree", "station " + st.name + ": minimum over time of the highest satellite's elevation");
    scalar(st.name + "_min_satellites", ColumnType::kInt32, "1", "station " + st.name + ": ceil(span / max visibility), the study's rule");
  }
  const std::vector<double> lat = s.lat_deg(), lon = s.lon_deg();
  if (!lat.empty()) {
    schema.scales.push_back({"lat_deg", lat, "degree", {}, {}, "coverage"});
    schema.scales.push_back({"lon_deg", lon, "degree", {}, {}, "coverage"});
    auto map = [&](const char* name, ColumnType type, const char* units, const char* what) {
      io::ResultColumn c = io::make_column(name, type, units, what, type == ColumnType::kFloat64 ? std::nan("") : -1.0);
      c.group = "coverage";
      c.shape = {lat.size(), lon.size()};
      c.width = lat.size() * lon.size();
      c.scales = {"lat_deg", "lon_deg"};
      schema.columns.push_back(c);
    };
    map("max_visibility_days", ColumnType::kFloat64, "day", "longest continuous visibility of one satellite from each site");
    map("min_satellites", ColumnType::kInt32, "1", "ceil(span / max_visibility_days): the study's minimum number of satellites");
    map("longest_gap_days", ColumnType::kFloat64, "day", "longest time no satellite of the constellation is visible (0: continuous coverage)");
  }
  if (!s.stations.empty() && s.series_points > 0) {
    std::vector<double> st_idx, sat_idx, pts;
    std::vector<std::string> names;
    for (std::size_t k = 0; k < s.stations.size(); ++k) st_idx.push_back(static_cast<double>(k)), names.push_back(s.stations[k].name);
    for (int j = 0; j < s.satellites; ++j) sat_idx.push_back(j);
    for (int k = 0; k < s.series_points; ++k) pts.push_back(k);
    schema.scales.push_back({"station", st_idx, "1", names, {}, "coverage"});
    schema.scales.push_back({"satellite", sat_idx, "1", {}, {}, "coverage"});
    schema.scales.push_back({"series_point", pts, "1", {}, {}, "coverage"});
    io::ResultColumn e = io::make_column("elevation_deg", ColumnType::kFloat64, "degree",
                                         "elevation of every satellite from every station over the span (attribute names of /coverage/station)");
    e.group = "coverage";
    e.shape = {s.stations.size(), static_cast<std::size_t>(s.satellites), static_cast<std::size_t>(s.series_points)};
    e.width = s.stations.size() * static_cast<std::size_t>(s.satellites) * static_cast<std::size_t>(s.series_points);
    e.scales = {"station", "satellite", "series_point"};
    schema.columns.push_back(e);
    io::ResultColumn t = io::make_column("elevation_time_days", ColumnType::kFloat64, "day", "time of each series point since the start of the span");
    t.group = "coverage";
    t.shape = {static_cast<std::size_t>(s.series_points)};
    t.width = static_cast<std::size_t>(s.series_points);
    t.scales = {"series_point"};
    schema.columns.push_back(t);
  }
}

std::vector<std::string> coverage_metrics(const CoverageSettings& s) {
  std::vector<std::string> m;
  if (!s.enabled) return m;
  if (s.swath) m.insert(m.end(), {"swath_covered_fraction", "swath_days_to_99_percent"});
  if (!s.visibility()) return m;
  m.insert(m.end(), {"coverage_continuous_fraction", "coverage_never_visible_fraction", "coverage_satellites_needed"});
  for (const CoverageStation& st : s.stations)
    for (const char* q : {"_max_visibility_days", "_longest_gap_days", "_min_best_elevation_deg"}) m.push_back(st.name + q);
  return m;
}

void fill_swath(const std::vector<double>& fraction_at_days, double final_fraction, double days_to_99,
                const io::ResultSchema& schema, double* row) {
  row[schema.offset("swath_covered_fraction")] = final_fraction;
  row[schema.offset("swath_days_to_99_percent")] = days_to_99;
  double* at = row + schema.offset("swath_fraction");
  const std::size_t n = schema.column("swath_fraction").width;
  for (std::size_t k = 0; k < n; ++k) at[k] = k < fraction_at_days.size() ? fraction_at_days[k] : std::nan("");
}

void fill_coverage(const CoverageSettings& s, const cov::SampledConstellation& c, const cov::VisibilityRule& rule,
                   const io::ResultSchema& schema, double* row) {
  if (!s.enabled || !s.visibility()) return;
  auto at = [&](const std::string& name) { return row + schema.offset(name); };
  *at("coverage_span_days") = c.span_days();
  for (const CoverageStation& st : s.stations) {
    const cov::SiteVisibility v = cov::site_visibility(c, st.lon_deg, st.lat_deg, rule);
    *at(st.name + "_max_visibility_days") = v.max_continuous_days;
    *at(st.name + "_longest_gap_days") = v.longest_gap_days;
    *at(st.name + "_min_best_elevation_deg") = v.min_best_elevation_deg;
    *at(st.name + "_min_satellites") = v.min_satellites;
  }
  const double step = s.grid_deg > 0 ? s.grid_deg : 5.0;
  const cov::VisibilityMap cells = cov::visibility_map(c, centred_axis(-90.0, 90.0, step), centred_axis(-180.0, 180.0, step), rule);
  *at("coverage_continuous_fraction") = cells.continuous_fraction;
  *at("coverage_never_visible_fraction") = cells.never_visible_fraction;
  int needed = 0;
  if (s.grid_deg > 0) {
    const cov::VisibilityMap m = cov::visibility_map(c, s.lat_deg(), s.lon_deg(), rule);
    std::copy(m.max_continuous_days.begin(), m.max_continuous_days.end(), at("max_visibility_days"));
    std::copy(m.longest_gap_days.begin(), m.longest_gap_days.end(), at("longest_gap_days"));
    double* ms = at("min_satellites");
    for (std::size_t k = 0; k < m.min_satellites.size(); ++k) {
      ms[k] = m.min_satellites[k];
      needed = std::max(needed, m.min_satellites[k]);
    }
  } else {
    for (int v : cells.min_satellites) needed = std::max(needed, v);
  }
  *at("coverage_satellites_needed") = needed;
  if (!s.stations.empty() && s.series_points > 0) {
    const std::size_t n = c.samples(), pts = static_cast<std::size_t>(s.series_points);
    double* e = at("elevation_deg");
    double* t = at("elevation_time_days");
    for (std::size_t q = 0; q < pts; ++q) t[q] = c.t0_days + c.dt_days * static_cast<double>(q * n / pts);
    for (std::size_t k = 0; k < s.stations.size(); ++k) {
      const auto series = cov::elevation_series_deg(c, s.stations[k].lon_deg, s.stations[k].lat_deg, rule);
      for (std::size_t j = 0; j < series.size() && j < static_cast<std::size_t>(s.satellites); ++j)
        for (std::size_t q = 0; q < pts; ++q) e[(k * static_cast<std::size_t>(s.satellites) + j) * pts + q] = series[j][q * n / pts];
    }
  }
}

}  // namespace perilune::kinds
