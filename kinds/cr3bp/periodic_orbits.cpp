#include "kinds/cr3bp/periodic_orbits.hpp"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "campaigns/mission_kind.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"
#include "kinds/cr3bp/cr3bp_inputs.hpp"

namespace perilune::cr3bp {
namespace {

struct NotOnBranch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// x'_k of a flight from x0 (all other inputs as given); throws NotOnBranch when the k-th
// crossing is not reached (impact, escape, horizon) - the branch is broken there.
double xdot_at(const Cr3bpSettings& settings, Cr3bpInputs in, double x0, int k) {
  in.x0 = x0;
  if (settings.rule == models::ThrustRule::kFlipOnce) in.flip_crossing = k;
  FlightOptions o;
  o.stop_after_crossings = k;
  const Cr3bpOutcome r = fly_cr3bp(settings, in, o, nullptr);
  if (static_cast<int>(r.crossings.size()) < k) throw NotOnBranch("no crossing " + std::to_string(k) + " from x0 = " + std::to_string(x0));
  return r.crossings[static_cast<std::size_t>(k - 1)].xdot;
}

std::string classify(double dmin_earth_km, double dmin_moon_km, double du_km) {
  const double de = dmin_earth_km / du_km, dm = dmin_moon_km / du_km;
  if (de < 0.1 && dm < 0.3) return "earth_moon_cycler";
  if (de > 0.5) return "lunar";
  return "other";
}

// Each sample's scenario from /inputs (the key table's order, dots as underscores).
class MapInputs {
 public:
  MapInputs(const campaigns::Campaign& c, const io::ResultsContents& map) : keys_(c.keys()), column_(keys_.size(), nullptr) {
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      std::string name = keys_[k].name;
      std::replace(name.begin(), name.end(), '.', '_');
      for (const auto& in : map.inputs)
        if (in.name == name) column_[k] = &in.values;
      if (!column_[k]) throw std::runtime_error("map file lacks /inputs/" + name);
    }
  }
  campaigns::Scenario scenario(std::size_t s) const {
    campaigns::Scenario sc;
    for (std::size_t k = 0; k < keys_.size(); ++k) sc.values.push_back((*column_[k])[s]);
    return sc;
  }
  double value(std::size_t key, std::size_t s) const { return (*column_[key])[s]; }

 private:
  const std::vector<campaigns::NumericKey>& keys_;
  std::vector<const std::vector<double>*> column_;
};

struct Root {
  double x0, residual;
};

// x'_k = 0 between lo and hi (TOMS 748 to 4e-16 relative); nullopt when the branch breaks
// inside the bracket (an impact, a missing crossing).
std::optional<Root> refine_root(const Cr3bpSettings& settings, const Cr3bpInputs& in, int k, double lo, double hi, double fa,
                                double fb) {
  try {
    boost::uintmax_t iters = 200;
    auto f = [&](double x) { return xdot_at(settings, in, x, k); };
    const auto r = boost::math::tools::toms748_solve(
        f, lo, hi, fa, fb, [](double l, double u) { return std::abs(u - l) <= 4e-16 * std::max(1.0, std::abs(l)); }, iters);
    const double fl = f(r.first), fu = f(r.second);
    return Root{std::abs(fl) < std::abs(fu) ? r.first : r.second, std::min(std::abs(fl), std::abs(fu))};
  } catch (const NotOnBranch&) {
    return std::nullopt;
  }
}

// The orbit from x0 over one full period (2k crossings under the mirror rule); nullopt when it
// does not close (x'_k = 0 without a perpendicular return: a grazing crossing, a branch jump).
std::optional<PeriodicOrbit> close_orbit(const Cr3bpSettings& settings, const Cr3bpInputs& in, std::size_t k, Root root,
                                         const PeriodicSearch& search, std::ostream& log) {
  Cr3bpInputs pin = in;
  pin.x0 = root.x0;
  if (settings.rule == models::ThrustRule::kFlipOnce) pin.flip_crossing = static_cast<double>(k);
  FlightOptions to_half;
  to_half.stop_after_crossings = static_cast<int>(k);
  const double t_half = fly_cr3bp(settings, pin, to_half, nullptr).crossings.at(k - 1).t;
  FlightOptions o;
  o.stop_after_crossings = static_cast<int>(2 * k);
  o.t_end_tu = 2.0 * t_half * 1.01 + 1e-6;
  o.n_out = static_cast<std::size_t>(search.path_points);
  o.out_step_tu = 2.0 * t_half / (search.path_points - 1);
  o.trajectory = {"x", "y"};
  const Cr3bpOutcome full = fly_cr3bp(settings, pin, o, nullptr);
  const double closure = full.crossings.size() >= 2 * k ? (full.y_end - full.y0).norm() : std::nan("");
  if (!(closure < 1e-6)) {
    log << "candidate x0 = " << std::setprecision(10) << root.x0 << std::setprecision(6) << " (k = " << k
        << ") does not close after 2k crossings (|y(T) - y(0)| = " << closure << "): not periodic\n";
    return std::nullopt;
  }
  PeriodicOrbit p;
  p.c0 = in.c0;
  p.alpha_deg = in.alpha_deg;
  p.x0 = root.x0;
  p.ydot0_sign = in.ydot_sign;
  p.crossing = static_cast<int>(k);
  p.residual = root.residual;
  p.period_tu = full.crossings.size() >= 2 * k ? full.crossings[2 * k - 1].t : 2.0 * t_half;
  p.period_days = p.period_tu * in.tu_s() / 86400.0;
  p.closure_error = closure;
  p.dmin_moon_km = full.dmin_moon_km;
  p.dmin_earth_km = full.dmin_earth_km;
  p.orbit_class = classify(p.dmin_earth_km, p.dmin_moon_km, in.du_km);
  const double tu = in.tu_s();
  const double a_phys = in.mass_accel_mps2 > 0 ? in.mass_accel_mps2 : in.a_lt * in.du_km * 1e3 / (tu * tu);
  p.mass_ratio_mission = std::exp(-a_phys * search.mission_days * 86400.0 / (in.exhaust_kms * 1e3));
  for (std::size_t s = 0; s < full.trajectory.at(0).size(); ++s) {
    p.path_x.push_back(full.trajectory[0][s]);
    p.path_y.push_back(full.trajectory[1][s]);
  }
  log << "orbit: C0 " << p.c0 << ", alpha " << p.alpha_deg << " deg, x0 " << std::setprecision(10) << p.x0 << std::setprecision(6)
      << ", k " << k << ", T " << p.period_tu << " TU = " << p.period_days << " d, D_M " << p.dmin_moon_km << " km, D_E "
      << p.dmin_earth_km << " km, " << p.orbit_class << ", closure " << p.closure_error << "\n";
  return p;
}

}  // namespace

std::vector<PeriodicOrbit> find_periodic_orbits(const campaigns::Campaign& c, const Cr3bpSettings& settings,
                                                const io::ResultsContents& map, const PeriodicSearch& search, std::ostream& log) {
  const io::ResultSchema schema = c.kind->schema(c);
  const std::size_t n = map.n_samples, N = static_cast<std::size_t>(settings.crossings);
  const MapInputs inputs(c, map);
  // The samples in groups that differ in x0 alone.
  const std::size_t ix0 = cr3bp_key_index("initial.x0");
  std::map<std::vector<double>, std::vector<std::size_t>> groups;
  for (std::size_t s = 0; s < n; ++s) {
    if (map.rows[s].status == io::SampleStatus::kPending || map.rows[s].status == io::SampleStatus::kFailed) continue;
    campaigns::Scenario sc = inputs.scenario(s);
    sc[ix0] = 0.0;
    groups[sc.values].push_back(s);
  }
  const std::size_t o_t = schema.offset("crossing_t_tu"), o_x = schema.offset("crossing_x"), o_xd = schema.offset("crossing_xdot");
  std::vector<PeriodicOrbit> found;
  std::size_t candidates = 0;
  for (auto& [key, members] : groups) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return inputs.value(ix0, a) < inputs.value(ix0, b); });
    for (std::size_t k = 1; k <= N; ++k) {
      for (std::size_t q = 0; q + 1 < members.size(); ++q) {
        const auto &A = map.rows[members[q]].values, &B = map.rows[members[q + 1]].values;
        const double ta = A[o_t + k - 1], tb = B[o_t + k - 1], fa = A[o_xd + k - 1], fb = B[o_xd + k - 1];
        if (!std::isfinite(fa) || !std::isfinite(fb) || (fa < 0) == (fb < 0)) continue;
        // A continuous branch: the k-th crossing happens at about the same time and place.
        const double xa = A[o_x + k - 1], xb = B[o_x + k - 1];
        if (std::abs(ta - tb) > 0.1 * std::max(std::abs(ta), std::abs(tb)) ||
            std::abs(xa - xb) > 0.1 + 0.1 * std::max(std::abs(xa), std::abs(xb)))
          continue;
        ++candidates;
        const Cr3bpInputs in = cr3bp_inputs(inputs.scenario(members[q]));
        const std::optional<Root> root =
            refine_root(settings, in, static_cast<int>(k), inputs.value(ix0, members[q]), inputs.value(ix0, members[q + 1]), fa, fb);
        if (!root) continue;
        if (!(root->residual < search.tolerance)) {
          log << "candidate near x0 = " << root->x0 << " (k = " << k << ") did not converge: |x'_k| = " << root->residual << "\n";
          continue;
        }
        bool repeat = false;
        for (const PeriodicOrbit& p : found)
          repeat |= p.c0 == in.c0 && p.alpha_deg == in.alpha_deg && p.ydot0_sign == in.ydot_sign && std::abs(p.x0 - root->x0) < 1e-7 &&
                    static_cast<int>(k) % p.crossing == 0;
        if (repeat) continue;
        if (std::optional<PeriodicOrbit> p = close_orbit(settings, in, k, *root, search, log)) found.push_back(std::move(*p));
      }
    }
  }
  log << candidates << " candidate sign change(s), " << found.size() << " periodic orbit(s)\n";
  return found;
}

void write_periodic_orbits(const std::filesystem::path& file, const std::vector<PeriodicOrbit>& orbits) {
  auto numbers = [&](const char* name, const char* unit, const char* what, auto get) {
    io::TableColumn c{name, unit, what, false, {}, {}};
    for (const PeriodicOrbit& p : orbits) c.values.push_back(get(p));
    return c;
  };
  io::TableColumn cls{"class", "", "earth_moon_cycler (D_E < 0.1 DU, D_M < 0.3 DU), lunar (D_E > 0.5 DU) or other", true, {}, {}};
  for (const PeriodicOrbit& p : orbits) cls.strings.push_back(p.orbit_class);
  const std::vector<io::TableColumn> cols = {
      numbers("C0", "DU^2/TU^2", "thrust-free Jacobi value of the start", [](const PeriodicOrbit& p) { return p.c0; }),
      numbers("alpha_deg", "degree", "thrust angle of the first arc", [](const PeriodicOrbit& p) { return p.alpha_deg; }),
      numbers("x0", "DU", "refined start on the x-axis (y = 0, x' = 0)", [](const PeriodicOrbit& p) { return p.x0; }),
      numbers("ydot0_sign", "1", "sign of y' at the start", [](const PeriodicOrbit& p) { return p.ydot0_sign; }),
      numbers("crossing", "1", "k: the perpendicular crossing at half the period", [](const PeriodicOrbit& p) { return p.crossing; }),
      numbers("period_tu", "TU", "period T = 2 t_k", [](const PeriodicOrbit& p) { return p.period_tu; }),
      numbers("period_days", "day", "period in days", [](const PeriodicOrbit& p) { return p.period_days; }),
      numbers("dmin_moon_km", "km", "closest approach to the Moon's surface over one period", [](const PeriodicOrbit& p) { return p.dmin_moon_km; }),
      numbers("dmin_earth_km", "km", "closest approach to the Earth's surface over one period", [](const PeriodicOrbit& p) { return p.dmin_earth_km; }),
      cls,
      numbers("residual", "DU/TU", "|x'_k| at the refined x0", [](const PeriodicOrbit& p) { return p.residual; }),
      numbers("closure_error", "1", "|y(T) - y(0)| after one period (canonical units)", [](const PeriodicOrbit& p) { return p.closure_error; }),
      numbers("mass_ratio_mission", "1", "m/m0 after the mission time of the search (thrust on throughout)",
              [](const PeriodicOrbit& p) { return p.mass_ratio_mission; }),
  };
  std::vector<io::FixedDataset> paths;
  std::size_t pts = orbits.empty() ? 0 : orbits.front().path_x.size();
  io::FixedDataset px{"periodic_orbits", "path_x", "DU", "one period of each orbit, synodic x at equal time steps", {orbits.size(), pts}, {}, {"orbit", "path_point"}};
  io::FixedDataset py{"periodic_orbits", "path_y", "DU", "synodic y at the same times", {orbits.size(), pts}, {}, {"orbit", "path_point"}};
  for (const PeriodicOrbit& p : orbits) {
    for (std::size_t s = 0; s < pts; ++s) {
      px.values.push_back(s < p.path_x.size() ? p.path_x[s] : std::nan(""));
      py.values.push_back(s < p.path_y.size() ? p.path_y[s] : std::nan(""));
    }
  }
  if (!orbits.empty()) paths = {px, py};
  io::write_table(file, "periodic_orbits", cols, paths, "orbit");
}

}  // namespace perilune::cr3bp
