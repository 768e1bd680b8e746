#include "campaigns/dispersion_risk.hpp"

#include <cstdio>
#include <string>

#include "campaigns/mission_kind.hpp"

namespace perilune::campaigns {
namespace {

std::string percent(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p >= 1e-3 ? "%.1f %%" : "%.2g %%", 100.0 * p);
  return buf;
}

}  // namespace

std::vector<DispersionRisk> dispersion_risks(const Campaign& c) {
  std::vector<DispersionRisk> out;
  if (c.sensitivity.enabled()) return out;  // the Saltelli design's draws are its own (sensitivity.hpp)
  const std::size_t N = c.dispersion.samples_per_point;
  for (const DispersionSpec& d : c.dispersion.keys) {
    const NumericKey& key = *c.find_key(d.key);
    const ValidRange& range = key.range;
    if (!range.bounded()) continue;
    DispersionRisk r;
    r.key = d.key;
    double worst = -1.0;
    for (std::size_t g = 0; g < c.grid_point_count(); ++g) {
      const double nominal = c.grid_point(g)[c.key_index(d.key)];
      const double below = DispersionSet::probability_below(d, nominal, range);
      const double above = DispersionSet::probability_above(d, nominal, range);
      const double total = below + above;
      r.expected_failures += total * static_cast<double>(N);
      if (total > worst) {
        worst = total;
        r.p_below = below;
        r.p_above = above;
        r.distribution = DispersionSet::describe(d, nominal);
      }
    }
    if (r.expected_failures < 0.01) continue;
    const std::string unit = key.unit != "1" ? " " + key.unit : "";
    std::string what;
    if (r.p_below > 0) what = "P(" + d.key + (range.lo_open ? " <= " : " < ") + number_text(range.lo) + unit + ") = " + percent(r.p_below);
    if (r.p_above > 0)
      what += (what.empty() ? "" : ", ") + std::string("P(") + d.key + (range.hi_open ? " >= " : " > ") + number_text(range.hi) + unit + ") = " +
              percent(r.p_above);
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.3g", r.expected_failures);
    r.message = d.key + " ~ " + r.distribution + ": " + what + ": those samples will fail without flying (about " + expected +
                " of " + std::to_string(c.base_sample_count()) + "); a truncated_normal keeps them out";
    out.push_back(r);
  }
  return out;
}

}  // namespace perilune::campaigns
