#include "apps/frozen_command.hpp"

#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "kinds/registry.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <stdexcept>

#include "campaigns/campaign.hpp"
#include "io/gravity_readers.hpp"
#include "io/results_file.hpp"
#include "models/frozen/frozen_diagram.hpp"

namespace perilune::apps {

int run_frozen(const FrozenOptions& o, const io::DataPath& data, std::ostream& out) {
  double i0 = 0, i1 = 0, di = 0;
  char tail = 0;
  if (std::sscanf(o.i_deg.c_str(), "%lf:%lf:%lf%c", &i0, &i1, &di, &tail) != 3 || !(di > 0) || !(i1 >= i0) || i0 <= 0 || i1 >= 180)
    throw campaigns::CampaignError("--i-deg '" + o.i_deg + "': expected START:STOP:STEP with 0 < START <= STOP < 180 and STEP > 0");
  if (!(o.a_km > 0)) throw campaigns::CampaignError("--a-km must be positive");
  const models::GravityField f = io::load_gravity_model(o.model, data);
  if (!(o.a_km > f.radius_km)) throw campaigns::CampaignError("--a-km " + std::to_string(o.a_km) + " lies inside the reference sphere of " + f.name);
  const int N = o.degree > 0 ? std::min(o.degree, f.degree) : f.degree;
  if (o.degree > f.degree) throw campaigns::CampaignError("--degree " + std::to_string(o.degree) + ": " + f.name + " holds degree " + std::to_string(f.degree));
  const models::AveragedZonalHill m(f.mu_km3s2, f.radius_km, f.unnormalized_zonals(N), o.earth ? o.nu : 0.0);
  const double e_imp = 1.0 - f.radius_km / o.a_km;
  // Scan a quarter beyond the impact eccentricity, so impacting branches show where they start.
  const models::FrozenDiagram d = models::frozen_diagram(m, o.a_km, {i0, i1, di}, std::min(0.9, 1.25 * e_imp), 300);
  const std::vector<models::FrozenOrbit>& all = d.orbits;

  auto column = [&](const char* name, const char* unit, const char* what, auto get) {
    io::TableColumn c{name, unit, what, false, {}, {}};
    for (const auto& r : all) c.values.push_back(get(r));
    return c;
  };
  const std::vector<io::TableColumn> cols = {
      column("i_deg", "degree", "inclination", [](const models::FrozenOrbit& r) { return r.i_deg; }),
      column("e", "1", "frozen (mean) eccentricity", [](const models::FrozenOrbit& r) { return r.e; }),
      column("argp_deg", "degree", "argument of periapsis: 90 or 270", [](const models::FrozenOrbit& r) { return r.argp_deg; }),
      column("stable", "1", "1 elliptic (lambda^2 < 0), 0 hyperbolic", [](const models::FrozenOrbit& r) { return r.stable ? 1.0 : 0.0; }),
      column("impact", "1", "1 when the perilune a (1 - e) lies at or below the reference radius", [](const models::FrozenOrbit& r) { return r.impact ? 1.0 : 0.0; }),
      column("branch", "1", "branch id by continuation in I (signed e within 0.01 between steps)", [](const models::FrozenOrbit& r) { return static_cast<double>(r.branch); }),
      column("period_days", "day", "libration period (stable) or e-folding time (unstable)", [](const models::FrozenOrbit& r) { return r.period_days; }),
      column("lambda2", "s^-2", "lambda^2 = (dg'/dG)(dG'/dg) at fixed L, H", [](const models::FrozenOrbit& r) { return r.lambda2; }),
  };
  std::string circ;
  for (double c : d.circular_i_deg) circ += (circ.empty() ? "" : ", ") + std::to_string(c);
  io::create_table_file(o.out, "frozen", cols,
                        {{"format", "perilune-frozen"}, {"gravity_model", f.name}, {"gravity_sha256", f.sha256},
                         {"circular_frozen_i_deg", circ}},
                        {{"a_km", o.a_km}, {"degree", N}, {"earth", o.earth ? 1.0 : 0.0}, {"nu_rad_s", o.earth ? o.nu : 0.0},
                         {"mu_km3s2", f.mu_km3s2}, {"radius_km", f.radius_km}, {"e_impact", e_imp}});
  if (!o.sigma.empty()) {
    const int n = std::max(11, o.grid);
    io::TableColumn q{"q", "1", "e cos w", false, {}, {}}, p{"p", "1", "e sin w", false, {}, {}}, sg{"sigma", "1", "sigma = eta cos I of each pt_<k>", false, o.sigma, {}};
    std::vector<io::FixedDataset> grids;
    for (std::size_t k = 0; k < o.sigma.size(); ++k) {
      io::FixedDataset g{"evector", "pt_" + std::to_string(k), "km^2/s^2",
                         "Pt(q, p) at sigma = " + std::to_string(o.sigma[k]) + " ([p][q]; NaN outside |e| < e_impact or where |cos I| > 1)",
                         {static_cast<std::size_t>(n), static_cast<std::size_t>(n)}, models::evector_diagram(m, o.a_km, e_imp, o.sigma[k], n, q.values)};
      grids.push_back(std::move(g));
    }
    p.values = q.values;
    io::write_table(o.out, "evector", {q, p, sg}, grids);
  }
  out << "frozen orbits at a = " << o.a_km << " km, " << f.name << " " << N << "x0" << (o.earth ? " + Hill (Earth)" : "")
      << ", I " << o.i_deg << " deg: " << all.size() << " found on " << d.branches << " branches (e_impact " << std::setprecision(5)
      << e_imp << ")\n";
  out << "circular frozen orbits at I =";
  for (double c : d.circular_i_deg) out << " " << std::fixed << std::setprecision(2) << c << std::defaultfloat;
  out << " deg\ninclinations without a non-impact frozen orbit:";
  for (const auto& [a, b] : d.gaps_deg) out << " " << std::fixed << std::setprecision(1) << a << "-" << b << std::defaultfloat;
  out << " deg\nwrote " << o.out.string() << " (/frozen)\n";
  return 0;
}

}  // namespace perilune::apps

namespace perilune::apps {

Subcommand add_frozen_command(CLI::App& app, const CommandContext&) {
  struct Args {
    FrozenOptions fz;
    std::string out, data_dir;
    bool no_earth = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("frozen", "frozen-orbit e-I diagram of the averaged zonal + Hill theory at one semi-major axis");
  cmd->add_option("--a-km", a->fz.a_km, "semi-major axis, km")->required()->check(CLI::Range(1.0, 1e6));
  cmd->add_option("--model", a->fz.model, "gravity file or model name (default LP150Q-zonals50.cof, through the data path)");
  cmd->add_option("--degree", a->fz.degree, "zonal truncation N (default: every zonal of the file)")->check(CLI::Range(2, 3000));
  cmd->add_option("--i-deg", a->fz.i_deg, "inclinations START:STOP:STEP in degrees (default 0.5:89.9:0.1)");
  cmd->add_flag("--no-earth", a->no_earth, "leave out the Hill (Earth) term");
  cmd->add_option("--sigma", a->fz.sigma, "also write e-vector diagrams (/evector) at these sigma = eta cos I")->delimiter(',');
  cmd->add_option("--out", a->out, "HDF5 file to write (/frozen)")->required();
  add_data_dir_option(cmd, a->data_dir);
  return {cmd, [a] {
            FrozenOptions fz = a->fz;
            fz.earth = !a->no_earth;
            fz.out = a->out;
            return run_frozen(fz, data_path(a->data_dir), std::cout);
          }};
}

}  // namespace perilune::apps
