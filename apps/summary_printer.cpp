#include "apps/summary_printer.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>

#include "campaigns/statistics.hpp"
#include "io/results_file.hpp"

namespace perilune::apps {

void print_summary(const std::filesystem::path& file, std::ostream& out, std::size_t max_rows) {
  const io::ResultsSummary s = io::read_results_summary(file);
  static const char* kStatus[] = {"pending", "impact", "max_duration", "failed"};
  std::size_t counts[4] = {0, 0, 0, 0};
  for (int st : s.status) counts[std::clamp(st, 0, 3)]++;
  out << "file:      " << file.string() << "\n"
      << "campaign:  " << s.attrs.at("campaign_name") << "  (sha256 " << s.attrs.at("campaign_sha256").substr(0, 12) << ")\n"
      << "gravity:   " << s.attrs.at("gravity_model") << " degree " << s.attrs.at("gravity_degree") << "\n"
      << "samples:   " << s.n_samples << "  (impact " << counts[1] << ", max_duration " << counts[2]
      << ", failed " << counts[3] << ", pending " << counts[0] << ")\n\n";

  // Inputs that vary between samples.
  std::vector<std::size_t> varying;
  for (std::size_t k = 0; k < s.inputs.size(); ++k) {
    const auto& v = s.inputs[k];
    for (double x : v)
      if (x != v.front()) {
        varying.push_back(k);
        break;
      }
  }
  const char* cols[] = {"lifetime_days", "maintenance_days", "fuel_used_kg", "thrust_time_days", "min_altitude_km", "max_altitude_km", "wall_seconds"};
  out << std::setw(6) << "sample";
  for (std::size_t k : varying) out << std::setw(18) << s.input_names[k];
  out << std::setw(13) << "status";
  for (const char* c : cols) out << std::setw(17) << c;
  out << "\n";
  for (std::size_t r = 0; r < s.n_samples && r < max_rows; ++r) {
    out << std::setw(6) << r;
    for (std::size_t k : varying) out << std::setw(18) << std::setprecision(6) << s.inputs[k][r];
    out << std::setw(13) << kStatus[std::clamp(s.status[r], 0, 3)];
    for (const char* c : cols) {
      const double v = s.results.at(c)[r];
      out << std::setw(17);
      if (std::isnan(v)) out << "-";
      else out << std::fixed << std::setprecision(4) << v << std::defaultfloat;
    }
    out << "\n";
    if (!s.messages[r].empty()) out << "        message: " << s.messages[r] << "\n";
  }
  if (s.n_samples > max_rows) out << "... (" << s.n_samples - max_rows << " more rows; read the file with h5py for all)\n";

  // Campaign-wide statistics with their 95% intervals (per grid point: /statistics).
  std::vector<std::size_t> ok;
  for (std::size_t r = 0; r < s.n_samples; ++r)
    if (s.status[r] == 1 || s.status[r] == 2) ok.push_back(r);
  if (ok.size() < 2) return;
  out << "\nstatistics over " << ok.size() << " finished samples (95% intervals):\n";
  for (const char* m : {"lifetime_days", "maintenance_days", "fuel_used_kg"}) {
    std::vector<double> x;
    for (std::size_t r : ok) x.push_back(s.results.at(m)[r]);
    const auto mi = campaigns::mean_interval(x);
    const auto q50 = campaigns::quantile_interval(x, 0.5);
    out << "  " << std::left << std::setw(18) << m << std::right << std::fixed << std::setprecision(3) << " mean "
        << mi.estimate << " [" << mi.low << ", " << mi.high << "]  median " << q50.estimate << " [" << q50.low << ", "
        << q50.high << "]  5% " << campaigns::quantile_interval(x, 0.05).estimate << "  95% "
        << campaigns::quantile_interval(x, 0.95).estimate << std::defaultfloat << "\n";
  }
  std::size_t fuel_left = 0;
  std::vector<double> times;
  std::vector<bool> events;
  for (std::size_t r : ok) {
    const bool impact = s.status[r] == 1;
    if (impact && s.results.at("maintenance_days")[r] > 0 && std::isnan(s.results.at("fuel_depleted_days")[r])) ++fuel_left;
    times.push_back(s.results.at("lifetime_days")[r]);
    events.push_back(impact);
  }
  const auto w = campaigns::wilson_interval(fuel_left, ok.size());
  out << "  impacted with fuel left: " << fuel_left << "/" << ok.size() << " = " << std::fixed << std::setprecision(3)
      << w.estimate << " [" << w.low << ", " << w.high << "] (Wilson)\n";
  std::vector<double> grid;
  for (int k = 0; k <= 3650; ++k) grid.push_back(0.1 * k);
  const auto km = campaigns::kaplan_meier(times, events, grid);
  double median = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (km.survival[k] <= 0.5) {
      median = grid[k];
      break;
    }
  out << "  Kaplan-Meier median lifetime: ";
  if (std::isnan(median)) out << "beyond the longest lifetime (more than half censored)\n";
  else out << median << " days (0.1-day grid)\n";
  out << std::defaultfloat;
}

}  // namespace perilune::apps
