#pragma once
// perilune frozen --a-km A [--model FILE] [--degree N] [--i-deg START:STOP:STEP] [--no-earth]
//                 --out F.h5
// The frozen-orbit e-I diagram of the averaged zonal + Hill theory (models/frozen/) at one
// semi-major axis: /frozen/{i_deg, e, argp_deg, stable, impact, branch, period_days, lambda2}
// (one row per frozen orbit; e >= 0, argp 90 or 270), the circular frozen inclinations, and
// the inclination gaps without a non-impact frozen orbit; with --sigma, the eccentricity-vector
// diagrams /evector/{q, p, pt_<k>} (Pt at fixed a and sigma = eta cos I over |e| < e_impact; its
// contours are the averaged trajectories, frozen orbits its critical points on the p axis).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "io/data_path.hpp"

namespace perilune::apps {

struct FrozenOptions {
  double a_km = 1861.0;
  std::string model = "LP150Q-zonals50.cof";
  int degree = 0;  // 0: every zonal of the file
  std::string i_deg = "0.5:89.9:0.1";
  bool earth = true;
  double nu = 2.0 * 3.14159265358979323846 / (27.321661 * 86400.0);  // (choice) lunar rotation, rad/s
  std::filesystem::path out;
  std::vector<double> sigma;  // also write /evector: Pt over (q, p) = e (cos w, sin w) at these sigma = eta cos I
  int grid = 161;             // points per axis of the e-vector grid, |q|, |p| <= e_impact
};
int run_frozen(const FrozenOptions& o, const io::DataPath& data, std::ostream& out);

}  // namespace perilune::apps
