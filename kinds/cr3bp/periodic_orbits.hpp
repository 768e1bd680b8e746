#pragma once
// Periodic orbits from a Poincare-map campaign (reference sections 4-6). For every group
// of map samples that differ only in x0 (same C0, alpha, sign of y'0, ...), ordered by x0,
// and every crossing k: a sign change of x'_k between neighbours whose k-th crossing exists
// on a continuous branch (t_k and x_k within 10% of the branch's scale, no impact before k)
// is a candidate (t_k within 10%, x_k within 0.1 DU + 10%). It is refined by TOMS 748 (Boost.Math) on f(x0) = x'_k, each evaluation a
// propagation, to |f| < tolerance (default 1e-10); the orbit is then flown for its full
// period T = 2 t_k (2k crossings: the mirror theorem with the thrust flipped at every
// crossing closes it), which gives the closure error |y(T) - y(0)|, the closest approaches
// over one period (an orbit that does not close to 1e-6 is dropped), and the class (choice of the reference: cycler when D_E < 0.1 DU and
// D_M < 0.3 DU, lunar when D_E > 0.5 DU, else other). An orbit found again at a multiple of
// its crossing index is kept once, at the smallest k.
#include <iosfwd>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "io/results_file.hpp"
#include "kinds/cr3bp/cr3bp_inputs.hpp"

namespace perilune::cr3bp {

struct PeriodicOrbit {
  double c0 = 0, alpha_deg = 0, x0 = 0, ydot0_sign = 1;
  int crossing = 0;
  double period_tu = 0, period_days = 0, dmin_moon_km = 0, dmin_earth_km = 0;
  double residual = 0;       // |x'_k| at the refined x0
  double closure_error = 0;  // |y(T) - y(0)| (canonical units)
  double mass_ratio_mission = 0;
  std::string orbit_class;
  std::vector<double> path_x, path_y;  // one period, equal time steps, for plots
};

struct PeriodicSearch {
  double tolerance = 1e-10;
  double mission_days = 1826.25;  // the mass ratio after this much thrusting (5 years)
  int path_points = 2000;
};

// `settings`: the map campaign's own (its kind's), handed over by the caller.
std::vector<PeriodicOrbit> find_periodic_orbits(const campaigns::Campaign& c, const Cr3bpSettings& settings,
                                                const io::ResultsContents& map, const PeriodicSearch& search, std::ostream& log);

// The orbits as the /periodic_orbits table of the map's results file.
void write_periodic_orbits(const std::filesystem::path& file, const std::vector<PeriodicOrbit>& orbits);

}  // namespace perilune::cr3bp
