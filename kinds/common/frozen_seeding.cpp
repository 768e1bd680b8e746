#include "kinds/common/frozen_seeding.hpp"

#include <map>
#include <ostream>

namespace perilune::kinds {

std::optional<FrozenMean> frozen_mean_elements(const models::AveragedZonalHill& theory, double a, double i,
                                               const std::string& branch) {
  const double e_imp = 1.0 - theory.radius() / a;
  const std::vector<models::FrozenOrbit> roots = models::frozen_orbits(theory, a, i, 1.25 * e_imp, 300);
  const models::FrozenOrbit* best = nullptr;
  for (const models::FrozenOrbit& r : roots) {
    if (r.impact) continue;
    if (branch == "argp_90" && r.argp_deg != 90.0) continue;
    if (branch == "argp_270" && r.argp_deg != 270.0) continue;
    if (!best || r.e < best->e) best = &r;
  }
  if (!best) return std::nullopt;
  return FrozenMean{best->e, best->argp_deg, best->stable};
}

double parse_frozen_flag(const toml::node& n, campaigns::CampaignParser& p, const std::string& key) {
  const double v = n.is_boolean() ? (p.boolean(n, key) ? 1.0 : 0.0) : p.number(n, key);
  p.note(key, n.source());
  return v;
}

bool wants_frozen(const campaigns::Campaign& c, const FrozenKeys& keys) {
  const std::size_t kf = c.key_index(keys.frozen);
  if (c.base[kf] == 1.0) return true;
  if (c.grid.empty() && c.dispersion.keys.empty()) return false;
  for (std::size_t k = 0; k < c.sample_count(); ++k)
    if (c.sample(k)[kf] == 1.0) return true;
  return false;
}

void seed_frozen(campaigns::Campaign& c, const models::AveragedZonalHill& theory, const std::string& branch,
                 std::ostream& log, const FrozenKeys& keys) {
  const std::size_t kf = c.key_index(keys.frozen), ka = c.key_index(keys.a), ki = c.key_index(keys.i);
  const std::size_t ke = c.key_index(keys.e), kw = c.key_index(keys.argp);
  const std::size_t N = c.dispersion.samples_per_point;
  if (c.overrides.empty()) c.overrides.assign(c.sample_count(), {});
  std::map<std::pair<double, double>, std::pair<double, double>> solved;  // (a, i) -> (e, argp)
  for (std::size_t g = 0; g < c.grid_point_count(); ++g) {
    const campaigns::Scenario nominal = c.grid_point(g);
    for (std::size_t j = 0; j < N; ++j) {
      const std::size_t k = g * N + j;
      const campaigns::Scenario s = c.sample(k);
      if (s[kf] != 1.0) continue;
      const double a = s[ka], i = s[ki];
      auto it = solved.find({a, i});
      if (it == solved.end()) {
        const std::optional<FrozenMean> best = frozen_mean_elements(theory, a, i, branch);
        if (!best)
          throw campaigns::CampaignError(c.path.string() + ": key '" + keys.frozen + "': no non-impact frozen orbit" +
                                         (branch == "lowest_e" ? std::string() : " on branch " + branch) + " at a = " +
                                         std::to_string(a) + " km, i = " + std::to_string(i) +
                                         " deg (a gap of the e-I diagram: perilune frozen --a-km " + std::to_string(a) + " shows them)");
        it = solved.emplace(std::pair{a, i}, std::pair{best->e, best->argp_deg}).first;
        log << "frozen orbit at a = " << a << " km, i = " << i << " deg: e = " << best->e << ", argp = " << best->argp_deg
            << " deg (" << (best->stable ? "stable" : "unstable") << ")\n";
      }
      c.overrides[k].push_back({ke, it->second.first + (s[ke] - nominal[ke])});
      c.overrides[k].push_back({kw, it->second.second + (s[kw] - nominal[kw])});
    }
  }
}

}  // namespace perilune::kinds
