#include "campaigns/grid_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "campaigns/mission_kind.hpp"

namespace perilune::campaigns {
namespace {

bool is_refined(const Campaign& c, std::size_t ax) {
  return std::find(c.refine.axes.begin(), c.refine.axes.end(), ax) != c.refine.axes.end();
}

// Number of fine indices on each axis.
std::vector<int> fine_sizes(const Campaign& c) {
  std::vector<int> n;
  const int step = 1 << c.refine.levels;
  for (std::size_t ax = 0; ax < c.grid.size(); ++ax) {
    const int m = static_cast<int>(c.grid[ax].values.size());
    n.push_back(is_refined(c, ax) ? (m - 1) * step + 1 : m);
  }
  return n;
}

std::size_t linear(const std::vector<int>& fine, const std::vector<int>& sizes) {
  std::size_t k = 0;
  for (std::size_t ax = 0; ax < sizes.size(); ++ax) k = k * static_cast<std::size_t>(sizes[ax]) + static_cast<std::size_t>(fine[ax]);
  return k;
}

bool flown(const io::SampleRow* r) {
  return r && io::flown_to_end(r->status);
}

}  // namespace

std::vector<RefineSlot> refinement_slots(const Campaign& c) {
  std::vector<RefineSlot> slots;
  if (!c.refine.enabled()) return slots;
  const std::vector<int> sizes = fine_sizes(c);
  const int K = c.refine.levels, step = 1 << K;
  for (int L = 1; L <= K; ++L) {
    const int h = 1 << (K - L);
    for (std::size_t a : c.refine.axes) {
      // Row-major over the axes: axis a at odd multiples of h, other refined axes at base
      // points (multiples of step), unrefined axes at every base index.
      std::vector<int> counts(c.grid.size());
      for (std::size_t ax = 0; ax < c.grid.size(); ++ax)
        counts[ax] = ax == a ? (sizes[ax] - 1) / (2 * h) : (is_refined(c, ax) ? (sizes[ax] - 1) / step + 1 : sizes[ax]);
      std::size_t total = 1;
      for (int n : counts) total *= static_cast<std::size_t>(n);
      for (std::size_t k = 0; k < total; ++k) {
        RefineSlot s;
        s.level = L;
        s.axis = a;
        s.fine.assign(c.grid.size(), 0);
        std::size_t rest = k;
        for (std::size_t ax = c.grid.size(); ax-- > 0;) {
          const int i = static_cast<int>(rest % static_cast<std::size_t>(counts[ax]));
          rest /= static_cast<std::size_t>(counts[ax]);
          s.fine[ax] = ax == a ? (2 * i + 1) * h : (is_refined(c, ax) ? i * step : i);
        }
        slots.push_back(std::move(s));
      }
    }
  }
  return slots;
}

LevelPlan plan_refinement_level(const Campaign& c, int level, const std::vector<const io::SampleRow*>& by_index,
                                const io::ResultSchema& schema) {
  LevelPlan plan;
  const std::vector<int> sizes = fine_sizes(c);
  const int K = c.refine.levels, step = 1 << K, h = 1 << (K - level);
  // Fine position -> sample index, for the base grid and every candidate.
  std::unordered_map<std::size_t, std::size_t> at;
  const std::size_t base = c.base_sample_count();
  for (std::size_t k = 0; k < base; ++k) {
    std::vector<int> fine = c.grid_index(k);
    for (std::size_t ax = 0; ax < fine.size(); ++ax)
      if (is_refined(c, ax)) fine[ax] *= step;
    at[linear(fine, sizes)] = k;
  }
  for (std::size_t s = 0; s < c.refine_slots.size(); ++s) at[linear(c.refine_slots[s].fine, sizes)] = base + s;

  const StatisticsSpec spec = c.kind->statistics();
  const std::size_t col = schema.offset(c.refine.value);
  auto disagree = [&](const io::SampleRow& p, const io::SampleRow& q) {
    if (p.status != q.status) return true;
    for (const auto& prop : spec.proportions)
      if (prop.test(p, schema) != prop.test(q, schema)) return true;
    const double u = p.values[col], v = q.values[col];
    if (std::isnan(u) != std::isnan(v)) return true;
    return std::abs(u - v) > c.refine.threshold * std::max(std::abs(u), std::abs(v));
  };
  for (std::size_t s = 0; s < c.refine_slots.size(); ++s) {
    const RefineSlot& slot = c.refine_slots[s];
    if (slot.level != level) continue;
    std::vector<int> lo = slot.fine, hi = slot.fine;
    lo[slot.axis] -= h;
    hi[slot.axis] += h;
    const io::SampleRow* p = by_index[at.at(linear(lo, sizes))];
    const io::SampleRow* q = by_index[at.at(linear(hi, sizes))];
    (flown(p) && flown(q) && disagree(*p, *q) ? plan.fly : plan.skip).push_back(base + s);
  }
  return plan;
}

}  // namespace perilune::campaigns
