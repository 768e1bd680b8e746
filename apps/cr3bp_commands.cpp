#include "apps/cr3bp_commands.hpp"

#include <iostream>
#include <memory>

#include "apps/command.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <iomanip>
#include <ostream>

#include "kinds/registry.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/mission_kind.hpp"
#include "io/results_file.hpp"
#include "io/write_error.hpp"
#include "kinds/cr3bp/cr3bp_kind.hpp"
#include "kinds/cr3bp/periodic_orbits.hpp"
#include "models/cr3bp/equilibria.hpp"

namespace perilune::apps {

void print_equilibria(const EquilibriaOptions& o, std::ostream& out) {
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d a = o.a_lt * Eigen::Vector3d(std::cos(o.alpha_deg * deg) * std::cos(o.beta_deg * deg),
                                                      std::sin(o.alpha_deg * deg) * std::cos(o.beta_deg * deg), std::sin(o.beta_deg * deg));
  out << std::setprecision(8) << "mu " << o.mu << ", a_lt " << o.a_lt << " DU/TU^2, alpha " << o.alpha_deg << " deg, beta "
      << o.beta_deg << " deg\n\n  label           x           y           z     C_L  type\n";
  const std::vector<models::Equilibrium> all = models::equilibria(o.mu, a);
  if (!o.json.empty()) {
    std::ostringstream js;
    js << std::setprecision(17) << "{\"mu\": " << o.mu << ", \"a_lt\": " << o.a_lt << ", \"alpha_deg\": " << o.alpha_deg
       << ", \"beta_deg\": " << o.beta_deg << ", \"equilibria\": [";
    for (std::size_t k = 0; k < all.size(); ++k)
      js << (k ? ", " : "") << "{\"label\": \"" << all[k].label << "\", \"x\": " << all[k].r.x() << ", \"y\": " << all[k].r.y()
         << ", \"z\": " << all[k].r.z() << ", \"jacobi\": " << all[k].jacobi << ", \"saddle\": " << (all[k].saddle ? "true" : "false") << "}";
    js << "]}\n";
    io::write_text_file(o.json, js.str());
  }
  for (const models::Equilibrium& e : all)
    out << "  " << std::setw(5) << e.label << std::fixed << std::setprecision(6) << std::setw(12) << e.r.x() << std::setw(12)
        << e.r.y() << std::setw(12) << e.r.z() << std::setw(12) << std::setprecision(5) << e.jacobi << "  "
        << (e.saddle ? "saddle (gateway)" : "extremum") << std::defaultfloat << "\n";
  if (o.beta_deg != 0.0) return;
  // Gateway differences as functions of alpha (NaN where a gateway does not exist).
  auto c_of = [&](double alpha, const char* label) {
    const auto g = models::gateway(models::gateways(o.mu, models::in_plane_thrust(o.a_lt, alpha)), label);
    return g ? g->jacobi : std::nan("");
  };
  auto print_roots = [&](const char* what, const std::function<double(double)>& f) {
    out << "  " << what << ":";
    const auto roots = models::roots_in_alpha(f, 0.5 * deg);
    if (roots.empty()) out << " none";
    for (double r : roots) out << " " << std::fixed << std::setprecision(2) << r / deg << std::defaultfloat;
    out << " deg\n";
  };
  out << "\nthrust angles where two gateway values are equal (the ZVC through one opens at the other):\n";
  print_roots("C_L2 = C_L1 (ZVC at the L1 level open at L2 where C_L2 > C_L1)",
              [&](double al) { return c_of(al, "L2") - c_of(al, "L1"); });
  print_roots("C_L3 = C_L2 (ZVC at the L2 level open at L3 where C_L3 > C_L2)",
              [&](double al) { return c_of(al, "L3") - c_of(al, "L2"); });
}

int run_periodic(const std::filesystem::path& map, double tolerance, double mission_days, std::ostream& out) {
  const io::RootAttributes attrs = io::read_root_attributes(map);
  if (attrs.get("kind") != "cr3bp")
    throw campaigns::CampaignError(map.string() + ": perilune periodic needs a Poincare map of kind cr3bp (this file is of kind " +
                                   attrs.get("kind") + ")");
  const auto c = kinds::campaign_of_file_as<cr3bp::Cr3bpKind>(attrs, map);
  const io::ResultsContents contents = io::read_results(map, c.kind->schema(c), false);
  cr3bp::PeriodicSearch s;
  s.tolerance = tolerance;
  s.mission_days = mission_days;
  const auto orbits = cr3bp::find_periodic_orbits(c, c.settings(), contents, s, out);
  cr3bp::write_periodic_orbits(map, orbits);
  out << "wrote /periodic_orbits (" << orbits.size() << " rows) into " << map.string() << "\n";
  return 0;
}

}  // namespace perilune::apps

namespace perilune::apps {

Subcommand add_equilibria_command(CLI::App& app, const CommandContext&) {
  auto eq = std::make_shared<EquilibriaOptions>();
  CLI::App* cmd = app.add_subcommand("equilibria", "cr3bp: equilibria with thrust, gateway Jacobi values, and the angles where gateways open");
  cmd->add_option("--mu", eq->mu, "mass ratio (default the study's 0.0121550991)")->check(CLI::Range(1e-9, 0.5));
  cmd->add_option("--a-lt", eq->a_lt, "thrust acceleration, DU/TU^2 (default 0.07)")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--alpha-deg", eq->alpha_deg, "in-plane thrust angle, degrees (default 70)")->check(CLI::Range(-720.0, 720.0));
  cmd->add_option("--beta-deg", eq->beta_deg, "out-of-plane angle, degrees (default 0)")->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--json", eq->json, "also write the equilibria as JSON");
  return {cmd, [eq] {
            print_equilibria(*eq, std::cout);
            return 0;
          }};
}

Subcommand add_periodic_command(CLI::App& app, const CommandContext&) {
  struct Args {
    std::string map;
    double tolerance = 1e-10, mission_days = 1826.25;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("periodic", "cr3bp: refine periodic orbits from a Poincare-map results file into its /periodic_orbits table");
  cmd->add_option("map", a->map, "results file of a cr3bp map campaign")->required()->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", a->tolerance, "|x'_k| at the refined x0 (default 1e-10)")->check(CLI::Range(1e-15, 1e-3));
  cmd->add_option("--mission-days", a->mission_days, "mission time for the mass ratio (default 5 years)")->check(CLI::Range(0.0, 36500.0));
  return {cmd, [a] { return run_periodic(a->map, a->tolerance, a->mission_days, std::cout); }};
}

}  // namespace perilune::apps
