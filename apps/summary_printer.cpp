#include "apps/summary_printer.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>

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
}

}  // namespace perilune::apps
