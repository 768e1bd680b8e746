#include "apps/summary_printer.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/row_source.hpp"
#include "campaigns/statistics.hpp"
#include "io/results_file.hpp"

namespace perilune::apps {

namespace {

void print_survival(const std::vector<double>& times, const std::vector<bool>& events, const std::string& column,
                    std::ostream& out);

// The table and statistics of a results file, in the layout of the kind that wrote it
// (read from its campaign_toml): the columns the kind marks `summary`, its metrics and
// proportions, and the Kaplan-Meier median of its survival column. Read in blocks of
// samples: the first rows for the table, then one column at a time for the statistics.
void print_rows(const std::filesystem::path& file, std::ostream& out, std::size_t max_rows) {
  const io::RootAttributes attrs = io::read_root_attributes(file);
  const campaigns::Campaign c = kinds::campaign_of_file(attrs, file);
  const io::ResultSchema schema = c.kind->schema(c);
  const io::ResultsReader reader(file, schema);
  const campaigns::FileRowSource src(reader, schema);
  const std::size_t n = reader.n_samples(), base = std::min(n, c.base_sample_count()), B = campaigns::kRowBlock;
  static const char* kStatus[] = {"pending", "impact", "max_duration", "failed", "skipped"};
  auto status_of = [](io::SampleStatus st) { return std::clamp(static_cast<int>(st), 0, 4); };
  std::size_t counts[5] = {0, 0, 0, 0, 0};
  for (std::size_t b = 0; b < n; b += B)
    for (io::SampleStatus st : src.statuses(b, std::min(n, b + B))) counts[status_of(st)]++;
  out << "file:      " << file.string() << "\n"
      << "campaign:  " << attrs.get("campaign_name") << "  (sha256 " << attrs.get("campaign_sha256").substr(0, 12)
      << ", kind " << c.kind->name() << ")\n";
  if (!attrs.get("gravity_model").empty())
    out << "gravity:   " << attrs.get("gravity_model") << " degree " << attrs.get("gravity_degree") << "\n";
  out << "samples:   " << n << "  (impact " << counts[1] << ", max_duration " << counts[2] << ", failed "
      << counts[3] << ", pending " << counts[0];
  if (counts[4]) out << ", skipped by refinement " << counts[4];
  out << ")\n\n";

  // Inputs that vary between samples.
  const std::vector<std::string> names = reader.input_names();
  std::vector<std::size_t> varying;
  for (std::size_t k = 0; k < names.size(); ++k) {
    bool varies = false;
    double first = 0.0;
    for (std::size_t b = 0; b < n && !varies; b += B) {
      const std::vector<double> v = reader.input(names[k], b, std::min(n, b + B));
      if (b == 0 && !v.empty()) first = v.front();
      for (double x : v) varies |= x != first;
    }
    if (varies) varying.push_back(k);
  }
  const std::size_t shown = std::min(n, max_rows);
  std::vector<std::vector<double>> shown_inputs;
  for (std::size_t k : varying) shown_inputs.push_back(reader.input(names[k], 0, shown));
  const std::vector<io::SampleRow> rows = src.rows(0, shown);
  const std::vector<std::string> messages = reader.messages(0, shown);
  const std::vector<double> wall = reader.wall_seconds(0, shown);
  std::vector<std::string> cols;
  for (const io::ResultColumn& col : schema.columns)
    if (col.summary && col.width == 1) cols.push_back(col.name);
  // Each column at least two characters wider than its name, so long names stay apart.
  auto width_of = [](const std::string& name, int least) { return std::max(least, static_cast<int>(name.size()) + 2); };
  out << std::setw(6) << "sample";
  for (std::size_t k : varying) out << std::setw(width_of(names[k], 18)) << names[k];
  out << std::setw(13) << "status";
  for (const std::string& col : cols) out << std::setw(width_of(col, 17)) << col;
  out << std::setw(17) << "wall_seconds" << "\n";
  auto cell = [&](double v, int width) {
    out << std::setw(width);
    if (std::isnan(v)) out << "-";
    else out << std::fixed << std::setprecision(4) << v << std::defaultfloat;
  };
  for (std::size_t r = 0; r < shown; ++r) {
    const io::SampleRow& row = rows[r];
    out << std::setw(6) << r;
    for (std::size_t j = 0; j < varying.size(); ++j)
      out << std::setw(width_of(names[varying[j]], 18)) << std::setprecision(6) << shown_inputs[j][r];
    out << std::setw(13) << kStatus[status_of(row.status)];
    for (const std::string& col : cols) cell(row.get(schema, col), width_of(col, 17));
    cell(wall[r], 17);
    out << "\n";
    if (!messages[r].empty()) out << "        message: " << messages[r] << "\n";
  }
  if (n > max_rows) out << "... (" << n - max_rows << " more rows; read the file with h5py for all)\n";

  // Campaign-wide statistics with their 95% intervals (per grid point: /statistics), over the
  // base grid (refinement candidates sit where the map changes, not uniformly).
  auto usable = [](io::SampleStatus st) { return st == io::SampleStatus::kImpact || st == io::SampleStatus::kMaxDuration; };
  std::size_t n_ok = 0;
  for (std::size_t b = 0; b < base; b += B)
    for (io::SampleStatus st : src.statuses(b, std::min(base, b + B))) n_ok += usable(st) ? 1 : 0;
  if (n_ok < 2) return;
  const campaigns::StatisticsSpec spec = c.kind->statistics();
  out << "\nstatistics over " << n_ok << " finished samples (95% intervals):\n";
  // One column of the finished samples at a time (8 bytes a sample), with their statuses.
  auto finished = [&](const std::string& column, std::vector<bool>* events) {
    std::vector<double> x;
    for (std::size_t b = 0; b < base; b += B) {
      const std::size_t e = std::min(base, b + B);
      const std::vector<io::SampleStatus> st = src.statuses(b, e);
      const std::vector<double> v = src.column(column, b, e);
      for (std::size_t k = 0; k < e - b; ++k) {
        if (!usable(st[k])) continue;
        x.push_back(v[k]);
        if (events) events->push_back(st[k] == io::SampleStatus::kImpact);
      }
    }
    return x;
  };
  for (const std::string& m : spec.metrics) {
    std::vector<double> x = finished(m, nullptr);
    const auto mi = campaigns::mean_interval(x);
    std::sort(x.begin(), x.end());
    const auto q50 = campaigns::quantile_interval_sorted(x, 0.5);
    out << "  " << std::left << std::setw(18) << m << std::right << std::fixed << std::setprecision(3) << " mean "
        << mi.estimate << " [" << mi.low << ", " << mi.high << "]  median " << q50.estimate << " [" << q50.low << ", "
        << q50.high << "]  5% " << campaigns::quantile_interval_sorted(x, 0.05).estimate << "  95% "
        << campaigns::quantile_interval_sorted(x, 0.95).estimate << std::defaultfloat << "\n";
  }
  if (!spec.proportions.empty()) {
    std::vector<std::size_t> k(spec.proportions.size(), 0);
    for (std::size_t b = 0; b < base; b += B)
      for (const io::SampleRow& r : src.rows(b, std::min(base, b + B)))
        if (usable(r.status))
          for (std::size_t p = 0; p < spec.proportions.size(); ++p) k[p] += spec.proportions[p].test(r, schema) ? 1 : 0;
    for (std::size_t p = 0; p < spec.proportions.size(); ++p) {
      const auto w = campaigns::wilson_interval(k[p], n_ok);
      std::string label = spec.proportions[p].name;
      std::replace(label.begin(), label.end(), '_', ' ');
      out << "  " << label << ": " << k[p] << "/" << n_ok << " = " << std::fixed << std::setprecision(3) << w.estimate
          << " [" << w.low << ", " << w.high << "] (Wilson)\n";
    }
  }
  if (!spec.survival_column.empty()) {
    std::vector<bool> events;
    const std::vector<double> times = finished(spec.survival_column, &events);
    print_survival(times, events, spec.survival_column, out);
  }
}

// /sensitivity: per analysed column, first and total Sobol' indices of each input with their
// bootstrap intervals (the first grid point's; the file holds every point's).
void print_sensitivity(const std::filesystem::path& file, std::ostream& out) {
  const io::SensitivityContents s = io::read_sensitivity(file);
  if (s.inputs.empty()) return;
  const std::size_t d = s.inputs.size();
  std::size_t name_width = 10;
  for (const std::string& in : s.inputs) name_width = std::max(name_width, in.size() + 2);
  for (const std::string& col : s.columns) {
    const auto& S = s.values.at(col + "/first_order");
    const std::size_t points = S.size() / d;
    out << "\nSobol' indices of " << col << " (95% bootstrap intervals" << (points > 1 ? "; grid point 0 of " + std::to_string(points) : "")
        << ", " << static_cast<long>(s.values.at(col + "/rows_used")[0]) << " design rows):\n"
        << std::left << std::setw(static_cast<int>(name_width)) << "  input" << std::right << std::setw(28) << "first order"
        << std::setw(28) << "total order" << "\n";
    for (std::size_t i = 0; i < d; ++i) {
      auto idx = [&](const std::string& w) {
        std::ostringstream o;
        o << std::fixed << std::setprecision(3) << s.values.at(col + "/" + w)[i] << " [" << s.values.at(col + "/" + w + "_ci_low")[i]
          << ", " << s.values.at(col + "/" + w + "_ci_high")[i] << "]";
        return o.str();
      };
      out << "  " << std::left << std::setw(static_cast<int>(name_width - 2)) << s.inputs[i] << std::right << std::setw(28)
          << idx("first_order") << std::setw(28) << idx("total_order") << "\n";
    }
  }
}

}  // namespace

void print_summary(const std::filesystem::path& file, std::ostream& out, std::size_t max_rows) {
  print_rows(file, out, max_rows);
  print_sensitivity(file, out);
  // Analysis tables added after the run (e.g. /periodic_orbits of a Poincare map).
  for (const auto& [group, cols] : io::read_tables(file)) {
    const std::size_t n = cols.empty() ? 0 : (cols[0].is_string ? cols[0].strings.size() : cols[0].values.size());
    out << "\n/" << group << " (" << n << " rows):\n";
    std::vector<int> width;
    for (const auto& c : cols) {
      std::size_t w = std::max<std::size_t>(c.name.size(), 12);
      for (std::size_t r = 0; c.is_string && r < n && r < max_rows; ++r) w = std::max(w, c.strings[r].size());
      width.push_back(static_cast<int>(w + 2));
    }
    for (std::size_t k = 0; k < cols.size(); ++k) out << std::setw(width[k]) << cols[k].name;
    out << "\n";
    for (std::size_t r = 0; r < n && r < max_rows; ++r) {
      for (std::size_t k = 0; k < cols.size(); ++k) {
        out << std::setw(width[k]);
        if (cols[k].is_string) out << cols[k].strings[r];
        else out << std::setprecision(8) << cols[k].values[r];
      }
      out << "\n";
    }
    if (n > max_rows) out << "... (" << n - max_rows << " more rows)\n";
  }
}

namespace {

void print_survival(const std::vector<double>& times, const std::vector<bool>& events, const std::string& column,
                    std::ostream& out) {
  std::vector<double> grid;
  for (int k = 0; k <= 3650; ++k) grid.push_back(0.1 * k);
  const auto km = campaigns::kaplan_meier(times, events, grid);
  double median = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (km.survival[k] <= 0.5) {
      median = grid[k];
      break;
    }
  out << "  Kaplan-Meier median " << column << ": ";
  if (std::isnan(median)) out << "beyond the longest (more than half censored)\n";
  else out << median << " days (0.1-day grid)\n";
  out << std::defaultfloat;
}

}  // namespace

}  // namespace perilune::apps
