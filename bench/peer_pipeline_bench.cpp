// Peer pipeline: the maintained 20 mN scenario (campaigns/presets/liu2022-maintained-20mN-i3.toml,
// LP165P 165x165, tolerance 1e-10, Earth + Sun, cylindrical shadow) flown for 5 days
//   (a) by a pipeline built only from peers: GeographicLib's SphericalHarmonic for the field
//       and Boost.Odeint's controlled runge_kutta_fehlberg78 (abs = rel = 1e-10) for the
//       integration, with the switching/shadow/fuel conditions checked after every accepted
//       step (Odeint has no event location: the usual way to fly it) - the rest of the force
//       model (ephemeris, rotation, third bodies, thrust law) is the same code;
//   (b) by Perilune's default configuration (exact kernel, RKF7(8), events located);
//   (c) by Perilune's fastest configuration (the same with [gravity] surrogate = "grid" over
//       40-60 km, where the maintained orbit flies).
// Reports CPU seconds of each, the ratios peer / Perilune, and how far the end states lie
// apart (they differ by event timing, not by the physics).
// Usage: peer_pipeline_bench [--quick] [--days D] [--json FILE]
#include <GeographicLib/SphericalHarmonic.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // inside Boost's stepper copies
#include <boost/numeric/odeint.hpp>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"

using namespace perilune;
namespace odeint = boost::numeric::odeint;
using State = models::LunarDynamics::State;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Outcome {
  double cpu_s = 0.0;
  long evals = 0;
  State y;
  long switches = 0;
};

// Perilune: the engine's propagator with located events, as a campaign runs it.
Outcome fly_perilune(const campaigns::Campaign& c, const lunar::LunarModels& m) {
  lunar::ScenarioSetup s(c, m, lunar::lunar_inputs(c.base));
  const double t0 = cpu_seconds();
  const auto out = lunar::propagate(m.settings().method, m.settings().stormer_order, s.settings, s.fixed_step, s.dyn, s.y0, s.t_end, s.detectors, {});
  return {cpu_seconds() - t0, out.stats.n_evals, out.y, s.log.engine_on_switches + s.log.engine_off_switches};
}

// Peers: GeographicLib gravity, Odeint stepping, conditions checked at step ends.
Outcome fly_peers(const campaigns::Campaign& c, const lunar::LunarModels& m) {
  const lunar::LunarInputs inputs = lunar::lunar_inputs(c.base);
  lunar::ScenarioSetup s(c, m, inputs);
  const models::GravityField& f = m.field();
  const int n = static_cast<int>(inputs.degree);
  std::vector<double> C, S;
  f.column_major(n, C, S);
  const GeographicLib::SphericalHarmonic sh(C, S, n, f.radius_km, GeographicLib::SphericalHarmonic::FULL);
  const double k = f.mu_km3s2 / f.radius_km;  // GeographicLib sums V = sum (a/r)^(n+1) ...
  const models::LunarDynamics::GravityFunction geolib = [&](const models::Vec3& r) {
    double gx, gy, gz;
    sh(r.x(), r.y(), r.z(), gx, gy, gz);
    return models::Vec3(k * gx, k * gy, k * gz);
  };
  s.dyn.use_external_gravity(&geolib);

  using S7 = std::array<double, 7>;
  long evals = 0;
  auto rhs = [&](const S7& in, S7& out, double t) {
    State y, dy;
    for (int j = 0; j < 7; ++j) y[j] = in[j];
    s.dyn.derivative(t, y, dy);
    ++evals;
    for (int j = 0; j < 7; ++j) out[j] = dy[j];
  };
  auto stepper = odeint::make_controlled(inputs.tolerance, inputs.tolerance, odeint::runge_kutta_fehlberg78<S7>());
  S7 x;
  for (int j = 0; j < 7; ++j) x[j] = s.y0[j];
  auto to_state = [](const S7& a) {
    State y;
    for (int j = 0; j < 7; ++j) y[j] = a[j];
    return y;
  };
  std::vector<double> g(s.detectors.size());
  auto refresh = [&](double t) {
    for (std::size_t d = 0; d < g.size(); ++d) g[d] = s.detectors[d]->g(t, to_state(x));
  };
  const double t0 = cpu_seconds();
  double t = 0.0, dt = 10.0 / s.dyn.units().time_s;
  refresh(t);
  bool stop = false;
  while (t < s.t_end && !stop) {
    double h = std::min(dt, s.t_end - t);
    if (stepper.try_step(rhs, x, t, h) == odeint::fail) {
      dt = h;
      continue;
    }
    dt = h;
    bool changed = false;
    for (std::size_t d = 0; d < g.size(); ++d) {
      const double now = s.detectors[d]->g(t, to_state(x));
      if ((now < 0) != (g[d] < 0)) {
        if (s.detectors[d]->on_event(t, to_state(x)) == engine::EventAction::kStop) stop = true;
        changed = true;
      }
      g[d] = now;
    }
    if (changed) refresh(t);  // switching functions depend on the mode just changed
  }
  return {cpu_seconds() - t0, evals, to_state(x), s.log.engine_on_switches + s.log.engine_off_switches};
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  double days = 5.0;
  std::string json;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) quick = true;
    else if (std::strcmp(argv[a], "--days") == 0 && a + 1 < argc) days = std::stod(argv[++a]);
    else if (std::strcmp(argv[a], "--json") == 0 && a + 1 < argc) json = argv[++a];
    else {
      std::fprintf(stderr, "usage: peer_pipeline_bench [--quick] [--days D] [--json FILE]\n");
      return 2;
    }
  }
  std::ifstream in(std::string(PERILUNE_SOURCE_ROOT) + "/campaigns/presets/liu2022-maintained-20mN-i3.toml");
  std::stringstream text;
  text << in.rdbuf();
  lunar::LunarCampaign c = lunar::parse_lunar_campaign(text.str(), "liu2022-maintained-20mN-i3.toml");
  auto set = [](campaigns::Campaign& x, const char* key, double v) { x.base[x.key_index(key)] = v; };
  auto shorten = [&](campaigns::Campaign& x) {
    set(x, "campaign.max_days", quick ? 0.3 : days);
    x.horizon_days = x.value(x.base, "campaign.max_days");
    if (quick) {
      set(x, "gravity.degree", 30);
      set(x, "gravity.order", 30);
    }
  };
  shorten(c);
  const lunar::LunarModels exact_models(c, io::DataPath());
  // The same campaign through the surrogate, over the band the maintained orbit flies in
  // (42-58 km); a small build for CI.
  std::string fast_text = text.str();
  fast_text.replace(fast_text.find("[gravity]\n"), 10, std::string("[gravity]\nsurrogate = \"grid\"\nsurrogate_altitude_km = ") +
                                                        (quick ? "[44.0, 56.0]\n" : "[40.0, 60.0]\n"));
  lunar::LunarCampaign cs = lunar::parse_lunar_campaign(fast_text, "liu2022-maintained-20mN-i3-surrogate.toml");
  shorten(cs);
  const double tb = cpu_seconds();
  const lunar::LunarModels fast_models(cs, io::DataPath());
  const double surrogate_setup = cpu_seconds() - tb;
  for (const auto& note : fast_models.notes) std::printf("note: %s\n", note.c_str());

  const Outcome peer = fly_peers(c, exact_models);
  const Outcome def = fly_perilune(c, exact_models);
  const Outcome fast = fly_perilune(cs, fast_models);
  const double L = def.y.size() ? models::constants::kRadiusMoon : 0.0;
  const lunar::LunarInputs flown = lunar::lunar_inputs(c.base);
  std::printf("maintained 20 mN, LP165P %dx%d, tol %.0e, %.2f days (CPU seconds, one core):\n",
              static_cast<int>(flown.degree), static_cast<int>(flown.order), flown.tolerance, flown.max_days);
  std::printf("  %-34s %9s %10s %9s %16s\n", "pipeline", "CPU s", "evals", "switches", "end vs default");
  auto row = [&](const char* name, const Outcome& o) {
    std::printf("  %-34s %9.2f %10ld %9ld %13.3f km\n", name, o.cpu_s, o.evals, o.switches,
                (o.y.head<3>() - def.y.head<3>()).norm() * L);
  };
  row("peers: GeographicLib + Odeint RKF78", peer);
  row("perilune default (exact kernel)", def);
  row("perilune fastest (surrogate)", fast);
  std::printf("ratio peers / perilune default: %.2f   peers / perilune fastest: %.2f   (surrogate set-up %.1f CPU s, once per machine)\n",
              peer.cpu_s / def.cpu_s, peer.cpu_s / fast.cpu_s, surrogate_setup);
  if (!json.empty()) {
    std::ofstream o(json);
    o << "{\"days\": " << flown.max_days << ", \"degree\": " << flown.degree << ", \"peer_cpu_s\": " << peer.cpu_s
      << ", \"default_cpu_s\": " << def.cpu_s << ", \"fastest_cpu_s\": " << fast.cpu_s
      << ", \"peer_pipeline_ratio\": " << peer.cpu_s / def.cpu_s << ", \"peer_pipeline_ratio_fastest\": " << peer.cpu_s / fast.cpu_s
      << ", \"surrogate_setup_cpu_s\": " << surrogate_setup << "}\n";
  }
  return 0;
}
