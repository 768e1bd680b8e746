// Gravity surrogate against the exact kernel it replaces, in the same run: build time and
// memory, the largest acceleration error over a dense random sample of the shell (reported
// per altitude band), and the CPU time per evaluation of each along a trajectory-like walk
// (consecutive points 10 s of flight apart, as a propagation reads them) and at scattered
// points (the worst case for caches).
// Usage: surrogate_bench [--quick] [--degree N] [--alt LO:HI] [--points N] [--json FILE]
//                        [--uniform DR_KM:LAT_CELLS]
// The default levels for the shell (models/gravity_surrogate.cpp) unless --uniform gives
// one spacing for every level (how the default spacing was measured).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "io/surrogate_cache.hpp"
#include "models/gravity_surrogate.hpp"
#include "models/lunar_dynamics.hpp"
#include "models/orbital_elements.hpp"

using namespace perilune;

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "surrogate_bench: %s\nusage: surrogate_bench [--quick] [--degree N] [--alt LO:HI] [--points N] [--uniform DR_KM:LAT_CELLS] [--json FILE]\n", why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int degree = 165;
  double alt_lo = 0.0, alt_hi = 150.0;
  std::size_t points = 200000;
  bool quick = false;
  std::string json;
  double uniform_dr = 0.0;
  int uniform_cells = 0;
  const double R = 1738.0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) usage(a + " needs a value");
      return argv[++k];
    };
    if (a == "--quick") {
      quick = true;
    } else if (a == "--degree") {
      degree = std::stoi(next());
    } else if (a == "--points") {
      points = std::stoul(next());
    } else if (a == "--json") {
      json = next();
    } else if (a == "--alt") {
      if (std::sscanf(next().c_str(), "%lf:%lf", &alt_lo, &alt_hi) != 2) usage("--alt wants LO:HI (km)");
    } else if (a == "--uniform") {
      if (std::sscanf(next().c_str(), "%lf:%d", &uniform_dr, &uniform_cells) != 2)
        usage("--uniform wants DR_KM:LAT_CELLS");
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (quick) {  // CI: a small field and a thin shell, a uniform spacing that suffices for it
    degree = 40;
    alt_lo = 40.0;
    alt_hi = 60.0;
    points = 5000;
    uniform_dr = 5.0;
    uniform_cells = 420;
  }

  const models::GravityField field = io::load_gravity_model("LP165P", io::DataPath());
  const models::SphericalHarmonicGravity exact(field, degree, degree);
  const models::SurrogateSpec spec =
      uniform_dr > 0.0 ? models::uniform_surrogate_spec(field.radius_km, alt_lo, alt_hi, uniform_dr, uniform_cells)
                       : models::default_surrogate_spec(field.radius_km, alt_lo, alt_hi, degree);
  // Through the disk cache (as a campaign would): the first run builds, later ones read.
  io::SurrogateLoad load = io::load_or_build_surrogate(io::default_surrogate_cache_dir(), field, exact, spec);
  const models::GravitySurrogate& sur = *load.surrogate;
  std::printf("LP165P %dx%d, altitude %.0f-%.0f km, dr %.2f km, %d levels, latitude cells %d (lowest) .. %d (highest)\n", degree, degree,
              spec.r_lo_km - R, spec.r_hi_km - R, spec.dr_km, spec.levels(), spec.lat_cells.front(), spec.lat_cells.back());
  if (load.built) {
    std::printf("build: %.1f s wall, %.1f MB (cached in %s)\n", sur.build_seconds, sur.bytes() / 1e6, load.file.c_str());
  } else {
    std::printf("read from %s, %.1f MB\n", load.file.c_str(), sur.bytes() / 1e6);
  }

  // Worst error per 10 km altitude band over uniform random points of the whole shell.
  const double shell_lo = spec.r_lo_km, shell_hi = spec.r_hi_km;
  const int bands = static_cast<int>(std::ceil((shell_hi - shell_lo) / 10.0));
  const std::size_t chunk = 1024, chunks = (points + chunk - 1) / chunk;
  const std::vector<double> band_err = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, chunks), std::vector<double>(static_cast<std::size_t>(bands), 0.0),
      [&](const tbb::blocked_range<std::size_t>& rg, std::vector<double> acc) {
        auto ws = exact.make_workspace();
        for (std::size_t ch = rg.begin(); ch != rg.end(); ++ch) {
          std::mt19937_64 rng(77 + ch);
          std::normal_distribution<double> n(0.0, 1.0);
          std::uniform_real_distribution<double> u(shell_lo, shell_hi);
          for (std::size_t p = ch * chunk; p < std::min(points, (ch + 1) * chunk); ++p) {
            const Eigen::Vector3d x = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * u(rng);
            const double e = (sur.acceleration(x, ws) - exact.acceleration(x, ws)).norm();
            const auto b = static_cast<std::size_t>(std::min(bands - 1, static_cast<int>((x.norm() - shell_lo) / 10.0)));
            acc[b] = std::max(acc[b], e);
          }
        }
        return acc;
      },
      [](std::vector<double> a, const std::vector<double>& b) {
        for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::max(a[k], b[k]);
        return a;
      });
  double worst = 0.0;
  std::printf("max |a_surrogate - a_exact| over %zu random points, by altitude band:\n", points);
  for (int b = 0; b < bands; ++b) {
    std::printf("  %5.0f-%5.0f km: %.3e m/s^2\n", shell_lo - R + 10.0 * b, std::min(shell_hi, shell_lo + 10.0 * (b + 1)) - R, band_err[b] * 1e3);
    worst = std::max(worst, band_err[b]);
  }

  // A circular orbit in the middle of the shell, inclined inc (rad), sampled dt apart in the
  // body frame, which turns under it at spin rad/s (the Moon's rotation, or 0).
  const auto orbit_walk = [&](double dt, int n, double inc, double spin) {
    const double r = 0.5 * (shell_lo + shell_hi), w = std::sqrt(field.mu_km3s2 / (r * r * r));
    std::vector<Eigen::Vector3d> pts(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double t = k * dt, u = w * t, th = -spin * t;
      const Eigen::Vector3d p(r * std::cos(u), r * std::sin(u) * std::cos(inc), r * std::sin(u) * std::sin(inc));
      pts[static_cast<std::size_t>(k)] = Eigen::Vector3d(std::cos(th) * p.x() - std::sin(th) * p.y(),
                                                         std::sin(th) * p.x() + std::cos(th) * p.y(), p.z());
    }
    return pts;
  };

  // Timing: the same points through both, in this run.
  const std::vector<Eigen::Vector3d> walk = orbit_walk(10.0, 4000, 0.25 * M_PI, 0.0);
  std::vector<Eigen::Vector3d> scattered;
  {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> u(shell_lo, shell_hi);
    for (int k = 0; k < 4000; ++k) scattered.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * u(rng));
  }
  auto ws = exact.make_workspace();
  auto time_it = [&](const std::vector<Eigen::Vector3d>& pts, bool use_sur) {
    const int reps = quick ? 2 : 20;
    Eigen::Vector3d sink = Eigen::Vector3d::Zero();
    const double t0 = cpu_seconds();
    for (int rep = 0; rep < reps; ++rep)
      for (const auto& p : pts) sink += use_sur ? sur.acceleration(p, ws) : exact.acceleration(p, ws);
    const double t = cpu_seconds() - t0;
    if (sink.norm() < 0) std::printf("impossible\n");
    return t / (reps * static_cast<double>(pts.size())) * 1e9;
  };
  const double exact_walk = time_it(walk, false), sur_walk = time_it(walk, true);
  const double exact_scat = time_it(scattered, false), sur_scat = time_it(scattered, true);
  std::printf("ns per evaluation (CPU time): along an orbit: exact %.0f, surrogate %.0f (%.1fx); scattered: exact %.0f, surrogate %.0f (%.1fx)\n",
              exact_walk, sur_walk, exact_walk / sur_walk, exact_scat, sur_scat, exact_scat / sur_scat);
  std::printf("worst error %.3e m/s^2 (goal < 1e-9)\n", worst * 1e3);

  // What an evaluation's cost is made of: the same circular orbit sampled dt apart (the body
  // turning under it as the Moon does), against each point asked for four times in a row (its
  // rows in L1 after the first: the arithmetic alone). The difference is the rows' reads; a
  // fixed-step method's consecutive evaluations are 12-20 s apart, RKF7(8)'s stages a few s.
  {
    const int n = quick ? 2000 : 20000;
    std::printf("ns per surrogate evaluation along an orbit (i = 75 deg, rotating body), by spacing:");
    for (const double dt : {1.0, 15.0, 30.0}) {
      const std::vector<Eigen::Vector3d> pts = orbit_walk(dt, n, 75.0 * M_PI / 180.0, 2.0 * M_PI / (27.32 * 86400.0));
      Eigen::Vector3d sink = Eigen::Vector3d::Zero();
      double t0 = cpu_seconds();
      for (const auto& p : pts) sink += sur.acceleration(p, ws);
      const double once = (cpu_seconds() - t0) / n * 1e9;
      t0 = cpu_seconds();
      for (const auto& p : pts)
        for (int rep = 0; rep < 4; ++rep) sink += sur.acceleration(p * (1.0 + 1e-12 * rep), ws);
      const double warm = (cpu_seconds() - t0) / (4.0 * n) * 1e9;
      if (sink.norm() < 0) std::printf("impossible\n");
      std::printf(" %.0f s: %.0f (%.0f warm)", dt, once, warm);
    }
    std::printf("\n");
  }

  // One day of an uncontrolled orbit in the middle of the shell (Earth + J2, Sun), exact and
  // through the surrogate, RKF7(8) at 1e-12 so integration error stays far below the metre.
  const double a_mid = 0.5 * (shell_lo + shell_hi);
  const double prop_days = quick ? 0.1 : 1.0;
  std::ostringstream toml;
  toml << "[campaign]\nmax_days = " << prop_days + 0.1 << "\n[orbit]\na_km = " << a_mid
       << "\ne = 0.001\ni_deg = 27.0\nraan_deg = 240.0\n[gravity]\ndegree = " << degree << "\n";
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(toml.str(), "surrogate-bench.toml");
  const lunar::LunarModels m(c, io::DataPath());
  models::LunarDynamics dyn(m.kernel(degree, degree), m.environment(), {true, true, true},
                            m.epoch().tdb_seconds_since_j2000(), models::Spacecraft{},
                            models::ShadowModel::kNone, m.equator_to_icrf());
  models::Vec3 r0, v0;
  models::kepler_to_cartesian({a_mid, 0.001, 27.0 * M_PI / 180, 240.0 * M_PI / 180, 0.0, 0.0}, field.mu_km3s2, r0, v0);
  const auto y0 = dyn.initial_state(m.equator_to_icrf() * r0, m.equator_to_icrf() * v0);
  engine::PropagatorSettings ps;
  ps.tolerance = 1e-12;
  engine::Propagator<engine::Rkf78Tableau, models::LunarDynamics> prop(ps);
  const double t_end = prop_days * 86400.0 / dyn.units().time_s;
  const double c0 = cpu_seconds();
  const auto ex = prop.run(dyn, 0.0, y0, t_end, {}, {});
  const double c1 = cpu_seconds();
  dyn.use_surrogate(&sur);
  const auto su = prop.run(dyn, 0.0, y0, t_end, {}, {});
  const double c2 = cpu_seconds();
  const double end_m = (ex.y.head<3>() - su.y.head<3>()).norm() * dyn.units().length_km * 1e3;
  std::printf("%.1f day(s) at a = %.0f km: end points %.3f m apart (goal < 1 m); propagation CPU exact %.2f s, surrogate %.2f s (%.1fx)\n",
              prop_days, a_mid, end_m, c1 - c0, c2 - c1, (c1 - c0) / (c2 - c1));
  if (!json.empty()) {
    std::ofstream o(json);
    o << "{\"degree\": " << degree << ", \"build_seconds\": " << sur.build_seconds << ", \"megabytes\": " << sur.bytes() / 1e6
      << ", \"max_accel_error_mps2\": " << worst * 1e3 << ", \"speedup_orbit\": " << exact_walk / sur_walk
      << ", \"speedup_scattered\": " << exact_scat / sur_scat << ", \"one_day_end_point_m\": " << end_m
      << ", \"propagation_speedup\": " << (c1 - c0) / (c2 - c1) << "}\n";
  }
  return 0;
}
