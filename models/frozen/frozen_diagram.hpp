#pragma once
// The e-I diagram of frozen orbits at one semi-major axis (`perilune frozen`), from the
// averaged zonal + Hill theory (averaged_zonal_hill.hpp):
//   - the frozen orbits at each inclination of a grid (frozen_orbits, in parallel), chained
//     into branches by continuation in I: a root within 0.01 in signed e of one at the previous
//     step is on its branch;
//   - the circular frozen inclinations, zeros of A(I) = F(0, I) (the Earth term drops out at
//     e = 0) located by TOMS 748 to 1e-10 deg in each grid step where A changes sign;
//   - the gaps, runs of grid inclinations without a non-impact frozen orbit;
//   - the eccentricity-vector diagram Pt(q, p), (q, p) = e (cos w, sin w), at fixed a and
//     sigma = eta cos I over |e| < e_impact: its contours are the averaged trajectories and the
//     frozen orbits its critical points on the p axis.
// Accuracy: that of the theory (frozen-orbits.md; the roots to the theory's own precision).
#include <utility>
#include <vector>

#include "models/frozen/averaged_zonal_hill.hpp"

namespace perilune::models {

struct InclinationGrid {
  double start_deg = 0.5, stop_deg = 89.9, step_deg = 0.1;
  long steps() const;  // intervals: the grid holds steps() + 1 inclinations
  double at(long k) const { return start_deg + static_cast<double>(k) * step_deg; }
};

struct FrozenDiagram {
  std::vector<FrozenOrbit> orbits;  // every frozen orbit, in grid order, with its branch id
  int branches = 0;
  std::vector<double> circular_i_deg;
  std::vector<std::pair<double, double>> gaps_deg;  // [first, last] inclination of each gap
};

// `samples` eccentricities are scanned per inclination up to e_max.
FrozenDiagram frozen_diagram(const AveragedZonalHill& m, double a_km, const InclinationGrid& grid, double e_max, int samples);

// Pt on an n x n grid of (q, p) in [-e_impact, e_impact]^2 at sigma, row-major [p][q]; NaN
// outside |e| < e_impact or where |cos I| = |sigma / eta| > 1. `axis` receives the n values.
std::vector<double> evector_diagram(const AveragedZonalHill& m, double a_km, double e_impact, double sigma, int n,
                                    std::vector<double>& axis);

}  // namespace perilune::models
