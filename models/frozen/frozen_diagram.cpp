#include "models/frozen/frozen_diagram.hpp"

#include <boost/math/tools/roots.hpp>
#include <tbb/parallel_for.h>

#include <cmath>
#include "engine/parallel_region.hpp"

namespace perilune::models {

long InclinationGrid::steps() const { return static_cast<long>(std::floor((stop_deg - start_deg) / step_deg + 1e-9)); }

namespace {

// Continuation in I: each root of `now` takes the branch of the nearest root of `previous`
// within 0.01 in signed e, or a new branch.
void chain_branches(std::vector<FrozenOrbit>& now, const std::vector<FrozenOrbit>& previous, int& branches) {
  for (FrozenOrbit& r : now) {
    double best = 0.01;
    for (const FrozenOrbit& p : previous)
      if (std::abs(p.e_signed - r.e_signed) < best) {
        best = std::abs(p.e_signed - r.e_signed);
        r.branch = p.branch;
      }
    if (r.branch < 0) r.branch = branches++;
  }
}

std::vector<double> circular_frozen(const AveragedZonalHill& m, double a_km, const InclinationGrid& grid) {
  auto A = [&](double inc_deg) { return m.frozen_function(a_km, 0.0, inc_deg * M_PI / 180.0); };
  std::vector<double> circular;
  for (long k = 0; k < grid.steps(); ++k) {
    const double a = grid.at(k), b = a + grid.step_deg, fa = A(a), fb = A(b);
    if ((fa < 0) != (fb < 0)) {
      boost::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(A, a, b, fa, fb, [](double l, double u) { return std::abs(u - l) < 1e-10; }, iters);
      circular.push_back(0.5 * (r.first + r.second));
    }
  }
  return circular;
}

std::vector<std::pair<double, double>> gaps(const std::vector<FrozenOrbit>& all, const InclinationGrid& grid) {
  std::vector<std::pair<double, double>> out;
  for (long k = 0; k <= grid.steps(); ++k) {
    const double inc = grid.at(k);
    bool any = false;
    for (const auto& r : all) any |= std::abs(r.i_deg - inc) < 1e-9 && !r.impact;
    if (any) continue;
    if (!out.empty() && std::abs(out.back().second + grid.step_deg - inc) < 1e-9) out.back().second = inc;
    else out.emplace_back(inc, inc);
  }
  return out;
}

}  // namespace

FrozenDiagram frozen_diagram(const AveragedZonalHill& m, double a_km, const InclinationGrid& grid, double e_max, int samples) {
  FrozenDiagram d;
  const long steps = grid.steps();
  // Inclinations are independent: solved in parallel, then chained into branches in order.
  std::vector<std::vector<FrozenOrbit>> per_i(static_cast<std::size_t>(steps) + 1);
  const engine::ParallelRegion region;
  tbb::parallel_for(tbb::blocked_range<long>(0, steps + 1), region.body([&](const tbb::blocked_range<long>& r) {
    for (long k = r.begin(); k != r.end(); ++k) per_i[static_cast<std::size_t>(k)] = frozen_orbits(m, a_km, grid.at(k), e_max, samples);
  }));
  region.joined();
  std::vector<FrozenOrbit> previous;
  for (long k = 0; k <= steps; ++k) {
    std::vector<FrozenOrbit> now = std::move(per_i[static_cast<std::size_t>(k)]);
    chain_branches(now, previous, d.branches);
    d.orbits.insert(d.orbits.end(), now.begin(), now.end());
    previous = std::move(now);
  }
  d.circular_i_deg = circular_frozen(m, a_km, grid);
  d.gaps_deg = gaps(d.orbits, grid);
  return d;
}

std::vector<double> evector_diagram(const AveragedZonalHill& m, double a_km, double e_imp, double sigma, int n,
                                    std::vector<double>& axis) {
  axis.clear();
  for (int k = 0; k < n; ++k) axis.push_back(-e_imp + 2.0 * e_imp * k / (n - 1));
  std::vector<double> pt;
  for (int ip = 0; ip < n; ++ip)
    for (int iq = 0; iq < n; ++iq) {
      const double q = axis[static_cast<std::size_t>(iq)], p = axis[static_cast<std::size_t>(ip)];
      const double e = std::hypot(q, p);
      const double eta = std::sqrt(1 - e * e), c = sigma / eta;
      if (e >= e_imp || std::abs(c) > 1) {
        pt.push_back(std::nan(""));
        continue;
      }
      pt.push_back(m.pt(a_km, e, std::sqrt(1 - c * c), std::atan2(p, q)).value);
    }
  return pt;
}

}  // namespace perilune::models
