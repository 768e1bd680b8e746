#include "bench/machine/measure.hpp"

#include <sys/resource.h>
#include <time.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace perilune::machine_bench {

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

Spread spread_of(std::vector<double> v) {
  Spread s;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  s.median = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  s.min = v.front();
  s.max = v.back();
  return s;
}
nlohmann::json spread_json(const Spread& s) {
  if (s.n == 0) return nullptr;
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}, {"repeats", s.n}};
}
std::string spread_text(const Spread& s) {
  if (s.n == 0) return "not measured";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << s.median << "x (range " << s.min << "-" << s.max << " over " << s.n << " repeats)";
  return o.str();
}

// value_or rather than *v: GCC 12 warns of an uninitialized optional inside nlohmann's
// constructor otherwise.
nlohmann::json json_number(const std::optional<double>& v) {
  const double x = v.value_or(std::numeric_limits<double>::quiet_NaN());
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json median_or_null(const Spread& s) { return s.n ? nlohmann::json(s.median) : nlohmann::json(nullptr); }

nlohmann::json by_key(const std::map<int, double>& m) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [k, v] : m) o[std::to_string(k)] = v;
  return o;
}

}  // namespace perilune::machine_bench
