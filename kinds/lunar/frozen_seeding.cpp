#include "kinds/lunar/frozen_seeding.hpp"

#include <map>
#include <ostream>

#include "models/frozen/averaged_zonal_hill.hpp"

namespace perilune::lunar {

void seed_frozen(campaigns::Campaign& c, const LunarModels& m, std::ostream& log) {
  const models::AveragedZonalHill& theory = *m.frozen_theory();
  const LunarSettings& L = lunar_settings(c);
  const std::size_t ke = lunar_key_index("orbit.e"), kw = lunar_key_index("orbit.argp_deg");
  const std::size_t N = c.dispersion.samples_per_point;
  if (c.overrides.empty()) c.overrides.assign(c.sample_count(), {});
  std::map<std::pair<double, double>, std::pair<double, double>> solved;  // (a, i) -> (e, argp)
  for (std::size_t g = 0; g < c.grid_point_count(); ++g) {
    const LunarInputs nominal = lunar_inputs(c.grid_point(g));
    for (std::size_t j = 0; j < N; ++j) {
      const std::size_t k = g * N + j;
      const LunarInputs s = lunar_inputs(c.sample(k));
      if (s.frozen != 1.0) continue;
      auto it = solved.find({s.a_km, s.i_deg});
      if (it == solved.end()) {
        const double e_imp = 1.0 - theory.radius() / s.a_km;
        std::vector<models::FrozenOrbit> roots = models::frozen_orbits(theory, s.a_km, s.i_deg, 1.25 * e_imp, 300);
        const models::FrozenOrbit* best = nullptr;
        for (const models::FrozenOrbit& r : roots) {
          if (r.impact) continue;
          if (L.frozen_branch == "argp_90" && r.argp_deg != 90.0) continue;
          if (L.frozen_branch == "argp_270" && r.argp_deg != 270.0) continue;
          if (!best || r.e < best->e) best = &r;
        }
        if (!best)
          throw campaigns::CampaignError(c.path.string() + ": key 'orbit.frozen': no non-impact frozen orbit" +
                                         (L.frozen_branch == "lowest_e" ? std::string() : " on branch " + L.frozen_branch) +
                                         " at a = " + std::to_string(s.a_km) + " km, i = " + std::to_string(s.i_deg) +
                                         " deg (a gap of the e-I diagram: perilune frozen --a-km " + std::to_string(s.a_km) + " shows them)");
        it = solved.emplace(std::pair{s.a_km, s.i_deg}, std::pair{best->e, best->argp_deg}).first;
        log << "frozen orbit at a = " << s.a_km << " km, i = " << s.i_deg << " deg: e = " << best->e << ", argp = " << best->argp_deg
            << " deg (" << (best->stable ? "stable" : "unstable") << ")\n";
      }
      // Dispersions of e and argp are offsets around the frozen values.
      c.overrides[k].push_back({ke, it->second.first + (s.e - nominal.e)});
      c.overrides[k].push_back({kw, it->second.second + (s.argp_deg - nominal.argp_deg)});
    }
  }
}

}  // namespace perilune::lunar
