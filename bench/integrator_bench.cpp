// Integrator work-precision: 1 day of a 50 km lunar orbit (LP165P 100x100, Earth + J2, Sun),
// end-point position error against a reference run (Perilune RKF7(8) at tolerance 1e-13)
// versus force evaluations, for a tolerance sweep of each method on the same force function:
// Perilune's RKF7(8), Boost.Odeint's runge_kutta_fehlberg78 and runge_kutta_dopri5 (both
// make_controlled(tol, tol), Odeint's defaults). Reports the evaluations each needs for 1 m,
// interpolated log-log between sweep points, and the ratio to Odeint's RKF7(8).
// The fixed-step multistep methods sweep their step instead (engine/stormer_cowell.hpp).
// Usage: integrator_bench [--quick] [--json FILE]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <type_traits>
#include <string>
#include <vector>

#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // inside Boost's stepper copies
#include <boost/numeric/odeint.hpp>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "engine/stormer_cowell.hpp"
#include "models/lunar_dynamics.hpp"

using namespace perilune;
namespace odeint = boost::numeric::odeint;
using State = models::LunarDynamics::State;

struct Point {
  double tol, error_m;
  long evals;
};

// Evaluations needed for `target` metres, log-log interpolation on the sweep (NaN if outside).
double evals_at(const std::vector<Point>& sweep, double target) {
  for (std::size_t k = 0; k + 1 < sweep.size(); ++k) {
    const Point &a = sweep[k], &b = sweep[k + 1];  // tolerances decreasing: error decreasing
    if ((a.error_m - target) * (b.error_m - target) <= 0 && a.error_m != b.error_m) {
      const double w = (std::log(target) - std::log(a.error_m)) / (std::log(b.error_m) - std::log(a.error_m));
      return std::exp(std::log(static_cast<double>(a.evals)) + w * (std::log(static_cast<double>(b.evals)) - std::log(static_cast<double>(a.evals))));
    }
  }
  return std::nan("");
}

int main(int argc, char** argv) {
  bool quick = false;
  std::string json;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) quick = true;
    else if (std::strcmp(argv[a], "--json") == 0 && a + 1 < argc) json = argv[++a];
    else {
      std::fprintf(stderr, "usage: integrator_bench [--quick] [--json FILE]\n");
      return 2;
    }
  }
  const double days = quick ? 0.1 : 1.0;
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(
      "[campaign]\nmax_days = " + std::to_string(days + 0.01) +
          "\n[orbit]\na_km = 1788.0\ne = 0.001\ni_deg = 27.0\nraan_deg = 240.0\n[gravity]\ndegree = 100\n",
      "integrator-bench.toml");
  const lunar::LunarModels m(c, io::DataPath());
  const auto& kernel = m.kernel(100, 100);
  models::LunarDynamics dyn(kernel, m.environment(), {true, true, true}, m.epoch().tdb_seconds_since_j2000(),
                            models::Spacecraft{}, models::ShadowModel::kNone, m.equator_to_icrf());
  models::Vec3 r0, v0;
  models::kepler_to_cartesian({1788.0, 0.001, 27.0 * M_PI / 180, 240.0 * M_PI / 180, 0.0, 0.0}, kernel.mu(), r0, v0);
  r0 = m.equator_to_icrf() * r0;
  v0 = m.equator_to_icrf() * v0;
  const State y0 = dyn.initial_state(r0, v0);
  const double t_end = days * 86400.0 / dyn.units().time_s;
  const double L_m = dyn.units().length_km * 1000.0;

  auto perilune_rkf78 = [&](double tol, long& evals) {
    engine::PropagatorSettings ps;
    ps.tolerance = tol;
    engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics> prop(ps);
    const auto out = prop.run(dyn, 0.0, y0, t_end, {}, {});
    evals = out.stats.n_evals;
    return out.y;
  };
  auto perilune_stormer = [&](auto order_tag, auto correct_tag, double step_s, long& evals) {
    engine::PropagatorSettings ps;
    ps.initial_step = step_s / dyn.units().time_s;
    engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics,
                       engine::StormerCowell<models::LunarDynamics, decltype(order_tag)::value, decltype(correct_tag)::value>> prop(ps);
    const auto out = prop.run(dyn, 0.0, y0, t_end, {}, {});
    evals = out.stats.n_evals;
    return out.y;
  };
  using S = std::array<double, 7>;
  auto odeint_run = [&](auto stepper, long& evals) {
    S x;
    for (int k = 0; k < 7; ++k) x[k] = y0[k];
    long count = 0;
    auto rhs = [&](const S& in, S& out, double t) {
      State y, dy;
      for (int k = 0; k < 7; ++k) y[k] = in[k];
      dyn.derivative(t, y, dy);
      ++count;
      for (int k = 0; k < 7; ++k) out[k] = dy[k];
    };
    odeint::integrate_adaptive(stepper, rhs, x, 0.0, t_end, 1e-2);
    evals = count;
    State y;
    for (int k = 0; k < 7; ++k) y[k] = x[k];
    return y;
  };

  long ref_evals = 0;
  const State ref = perilune_rkf78(1e-13, ref_evals);
  std::vector<double> tols = quick ? std::vector<double>{1e-8, 1e-10, 1e-12} : std::vector<double>{1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  struct Method {
    const char* name;
    std::function<State(double, long&)> run;
    std::vector<Point> sweep;
    std::vector<double> params = {};  // sweep values when not the tolerances (fixed steps, s)
  };
  const std::vector<double> steps = quick ? std::vector<double>{40.0, 20.0, 10.0} : std::vector<double>{60.0, 45.0, 30.0, 22.5, 17.5, 15.0, 12.5, 10.0, 7.5, 5.0};
  std::vector<Method> methods = {
      {"perilune rkf78", perilune_rkf78, {}},
      {"odeint rkf78", [&](double tol, long& e) { return odeint_run(odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<S>()), e); }, {}},
      {"odeint dopri5", [&](double tol, long& e) { return odeint_run(odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<S>()), e); }, {}},
      // Fixed-step multistep (sweep: the step in seconds): Stormer-Cowell PECE at order 8, and
      // the explicit PE form at orders 8, 10 (the campaign method "stormer") and 12.
      {"perilune sc8 PECE", [&](double st, long& e) { return perilune_stormer(std::integral_constant<int, 8>{}, std::true_type{}, st, e); }, {}, steps},
      {"perilune s8 PE", [&](double st, long& e) { return perilune_stormer(std::integral_constant<int, 8>{}, std::false_type{}, st, e); }, {}, steps},
      {"perilune stormer", [&](double st, long& e) { return perilune_stormer(std::integral_constant<int, 10>{}, std::false_type{}, st, e); }, {}, steps},
      {"perilune s12 PE", [&](double st, long& e) { return perilune_stormer(std::integral_constant<int, 12>{}, std::false_type{}, st, e); }, {}, steps},
  };
  std::printf("work-precision, %.1f day(s), LP165P 100x100 + Earth + Sun, reference: perilune rkf78 tol 1e-13 (%ld evals)\n", days, ref_evals);
  std::printf("%-18s %10s %14s %10s\n", "method", "tol/step s", "error [m]", "evals");
  for (Method& me : methods) {
    for (double tol : me.params.empty() ? tols : me.params) {
      long evals = 0;
      const State y = me.run(tol, evals);
      const double err = (y.head<3>() - ref.head<3>()).norm() * L_m;
      me.sweep.push_back({tol, err, evals});
      std::printf(me.params.empty() ? "%-18s %10.0e %14.6g %10ld\n" : "%-18s %10.1f %14.6g %10ld\n", me.name, tol, err, evals);
    }
  }
  const double target = quick ? 0.01 : 1.0;
  const double base = evals_at(methods[1].sweep, target);
  std::printf("\nevaluations for %g m end-point error (ratio to odeint rkf78):\n", target);
  double best = std::nan("");
  std::string best_name;
  for (const Method& me : methods) {
    const double e = evals_at(me.sweep, target);
    std::printf("  %-18s %10.0f  (%.3f)\n", me.name, e, e / base);
    // The figure reported is the best method a campaign can select ([integrator] method).
    const bool selectable = std::strcmp(me.name, "perilune rkf78") == 0 || std::strcmp(me.name, "perilune stormer") == 0;
    if (selectable && std::isfinite(e) && !(e / base >= best)) {
      best = e / base;
      best_name = me.name;
    }
  }
  std::printf("best method a campaign can select: %s, %.3f of Odeint RKF7(8)'s evaluations\n", best_name.c_str(), best);
  if (!json.empty()) {
    FILE* f = std::fopen(json.c_str(), "w");
    if (f == nullptr) return 1;
    std::fprintf(f, "{\"target_m\": %g, \"best_method\": \"%s\", \"integrator_evals_ratio_vs_odeint_rkf78\": %.6g}\n",
                 target, best_name.c_str(), best);
    std::fclose(f);
  }
  return 0;
}
