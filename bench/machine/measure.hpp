#pragma once
// What every section of `perilune bench` measures with: this process's CPU time and peak
// memory, the thread's CPU clock (on a shared machine wall time would count other jobs' time
// slices), the median and range of repeated figures, and their JSON and text forms.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace perilune::machine_bench {

double cpu_seconds();     // user + system time of this process
double peak_rss_mb();     // of this process
std::string cpu_model();  // /proc/cpuinfo's model name
double thread_cpu_ns();   // this thread's CPU clock

// The best of `repeats` timings of `calls` calls of f(k), ns per call, on the thread's clock.
template <class F>
double best_ns_per_call(F&& f, int calls, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu_ns();
    for (int k = 0; k < calls; ++k) f(k);
    best = std::min(best, (thread_cpu_ns() - t0) / calls);
  }
  return best;
}

// Median and range of repeated measurements of one figure: a real regression moves the
// median beyond the range, a noisy neighbour widens the range.
struct Spread {
  double median = 0.0, min = 0.0, max = 0.0;
  int n = 0;  // finite values it was formed from; 0: not measured
};
Spread spread_of(std::vector<double> v);
nlohmann::json spread_json(const Spread& s);    // {median, min, max, repeats}, null when n = 0
std::string spread_text(const Spread& s);       // "1.23x (range 1.10-1.30 over 5 repeats)"
nlohmann::json median_or_null(const Spread& s);
// null when not measured (or not a number: JSON has no NaN).
nlohmann::json json_number(const std::optional<double>& v);
// A map keyed by degree or thread count as a JSON object with string keys.
nlohmann::json by_key(const std::map<int, double>& m);

}  // namespace perilune::machine_bench
