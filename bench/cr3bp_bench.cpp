// The cr3bp kind's propagation against Boost.Odeint on the same right-hand side: one period
// of the study's lunar orbit (a) (C0 3.17, alpha 0, x0 0.9950480, T 6.3046 TU, thrust on,
// flipped at every crossing is not needed for alpha = 0). End-point error against a
// reference (Perilune RKF7(8) at 1e-14) versus right-hand-side evaluations and CPU time, for
// a tolerance sweep of Perilune's RKF7(8) and Odeint's runge_kutta_fehlberg78 and
// runge_kutta_dopri5 (make_controlled(tol, tol)). Reports, at the same end-point error
// (1e-8 DU = 3.8 m), each method's evaluations and CPU time, log-log interpolated on its sweep,
// and the ratios Odeint / Perilune; CPU times are medians of 5 repetitions.
// Usage: cr3bp_bench [--quick] [--json FILE]
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // inside Boost's stepper copies
#pragma GCC diagnostic ignored "-Wuninitialized"  // the same, reported as definite for std::array states
#include <boost/numeric/odeint.hpp>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "models/cr3bp/cr3bp_dynamics.hpp"

using namespace perilune;
namespace odeint = boost::numeric::odeint;
using models::Cr3bpDynamics;
using State = Cr3bpDynamics::State;

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Point {
  double tol, error, cpu, evals;
};

// The value of `field` at `target` error, log-log interpolated on the sweep (NaN outside).
double at_error(const std::vector<Point>& s, double target, double Point::*field) {
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    const Point &a = s[k], &b = s[k + 1];
    if ((a.error - target) * (b.error - target) <= 0 && a.error != b.error) {
      const double w = (std::log(target) - std::log(a.error)) / (std::log(b.error) - std::log(a.error));
      return std::exp(std::log(a.*field) + w * (std::log(b.*field) - std::log(a.*field)));
    }
  }
  return std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string json;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) quick = true;
    else if (std::strcmp(argv[a], "--json") == 0 && a + 1 < argc) json = argv[++a];
    else {
      std::fprintf(stderr, "usage: cr3bp_bench [--quick] [--json FILE]\n");
      return 2;
    }
  }
  const double mu = 0.0121550991, x0 = 0.9950480, c0 = 3.17, t_end = 6.30460;
  Cr3bpDynamics dyn(mu);
  dyn.set_thrust(0.07, 0.0, 0.0);
  State y0 = State::Zero();
  y0[0] = x0;
  y0[4] = std::sqrt(2.0 * Cr3bpDynamics::omega(mu, Eigen::Vector3d(x0, 0, 0)) - c0);

  auto perilune = [&](double tol, long& evals) {
    engine::PropagatorSettings ps;
    ps.tolerance = tol;
    ps.initial_step = 1e-3;
    engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps);
    const auto out = prop.run(dyn, 0.0, y0, t_end, {}, {});
    evals = out.stats.n_evals;
    return out.y;
  };
  using S = std::array<double, 6>;
  auto odeint_run = [&](auto stepper, long& evals) {
    S x;
    for (int k = 0; k < 6; ++k) x[k] = y0[k];
    long count = 0;
    auto rhs = [&](const S& in, S& out, double t) {
      State y, dy;
      for (int k = 0; k < 6; ++k) y[k] = in[k];
      dyn.derivative(t, y, dy);
      ++count;
      for (int k = 0; k < 6; ++k) out[k] = dy[k];
    };
    odeint::integrate_adaptive(stepper, rhs, x, 0.0, t_end, 1e-3);
    evals = count;
    State y;
    for (int k = 0; k < 6; ++k) y[k] = x[k];
    return y;
  };
  long ref_evals = 0;
  const State ref = perilune(1e-14, ref_evals);
  struct Method {
    const char* name;
    std::function<State(double, long&)> run;
    std::vector<Point> sweep;
  };
  std::vector<Method> methods = {
      {"perilune rkf78", perilune, {}},
      {"odeint rkf78", [&](double tol, long& e) { return odeint_run(odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<S>()), e); }, {}},
      {"odeint dopri5", [&](double tol, long& e) { return odeint_run(odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<S>()), e); }, {}},
  };
  const std::vector<double> tols = quick ? std::vector<double>{1e-9, 1e-11, 1e-13} : std::vector<double>{1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13};
  const int reps = quick ? 1 : 5;
  std::printf("cr3bp lunar orbit (a), one period (%.4f TU), reference perilune rkf78 1e-14 (%ld evals)\n", t_end, ref_evals);
  std::printf("%-16s %8s %12s %9s %12s\n", "method", "tol", "error [DU]", "evals", "CPU [us]");
  for (Method& m : methods) {
    for (double tol : tols) {
      long evals = 0;
      std::vector<double> cpu;
      State y;
      for (int r = 0; r < reps; ++r) {
        const double c = cpu_seconds();
        y = m.run(tol, evals);
        cpu.push_back(cpu_seconds() - c);
      }
      std::sort(cpu.begin(), cpu.end());
      const double err = std::max((y.head<3>() - ref.head<3>()).norm(), 1e-16);
      m.sweep.push_back({tol, err, cpu[cpu.size() / 2], static_cast<double>(evals)});
      std::printf("%-16s %8.0e %12.3e %9ld %12.1f\n", m.name, tol, err, evals, 1e6 * cpu[cpu.size() / 2]);
    }
  }
  const double target = 1e-8;
  const double pe = at_error(methods[0].sweep, target, &Point::evals), pc = at_error(methods[0].sweep, target, &Point::cpu);
  std::printf("\nat %.0e DU end-point error:\n", target);
  double ratio_rkf78 = std::nan(""), ratio_dopri5 = std::nan("");
  for (const Method& m : methods) {
    const double e = at_error(m.sweep, target, &Point::evals), c = at_error(m.sweep, target, &Point::cpu);
    std::printf("  %-16s %9.0f evals %10.1f us   (odeint/perilune: evals %.2f, CPU %.2f)\n", m.name, e, 1e6 * c, e / pe, c / pc);
    if (std::strcmp(m.name, "odeint rkf78") == 0) ratio_rkf78 = c / pc;
    if (std::strcmp(m.name, "odeint dopri5") == 0) ratio_dopri5 = c / pc;
  }
  if (!json.empty()) {
    FILE* f = std::fopen(json.c_str(), "w");
    if (!f) return 1;
    std::fprintf(f, "{\"target_du\": %g, \"cpu_ratio_odeint_rkf78\": %.6g, \"cpu_ratio_odeint_dopri5\": %.6g}\n", target, ratio_rkf78, ratio_dopri5);
    std::fclose(f);
  }
  return 0;
}
