#pragma once
// The cr3bp analysis subcommands (library functions with a CLI and their own output):
//   perilune equilibria [--mu M] [--a-lt A] [--alpha-deg X] [--beta-deg B]
//       every equilibrium (position, Jacobi value, saddle or not, L1/L2/L3 label) and the
//       thrust-angle ranges over which the gateways open, computed as roots in alpha;
//   perilune periodic MAP.h5 [--tolerance T] [--mission-days D]
//       periodic orbits refined from a Poincare-map results file, written into it as the
//       /periodic_orbits table and printed.
#include <filesystem>
#include <iosfwd>
#include <string>

namespace perilune::apps {

struct EquilibriaOptions {
  double mu = 0.0121550991, a_lt = 0.07, alpha_deg = 70.0, beta_deg = 0.0;
  std::string json;  // also write the equilibria as JSON (tools/perilune-plot zvc reads it)
};
void print_equilibria(const EquilibriaOptions& o, std::ostream& out);

int run_periodic(const std::filesystem::path& map, double tolerance, double mission_days, std::ostream& out);

}  // namespace perilune::apps
