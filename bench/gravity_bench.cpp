// Exact gravity: Perilune's Pines kernel against GeographicLib's SphericalHarmonic (value +
// gradient, FULL normalization) on the same 1000 points at 10-100 km altitude, LP165P
// truncated to degree 20, 50, 100, 165. Report: ns per evaluation of each; the ratio is
// GeographicLib / Perilune (> 1: Perilune faster); the Time column is ns per evaluation. Run:
//   build/bin/gravity_bench --benchmark_counters_tabular=true
#include <GeographicLib/SphericalHarmonic.hpp>
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "models/spherical_harmonic_gravity.hpp"

namespace {

using perilune::models::GravityField;

const GravityField& field() {
  static const GravityField f = perilune::io::load_gravity_model("LP165P", perilune::io::DataPath());
  return f;
}

const std::vector<Eigen::Vector3d>& points() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> G(0, 1);
    std::uniform_real_distribution<double> H(10.0, 100.0);
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k < 1000; ++k) p.push_back(Eigen::Vector3d(G(rng), G(rng), G(rng)).normalized() * (1738.0 + H(rng)));
    return p;
  }();
  return pts;
}

void BM_Perilune(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  perilune::models::SphericalHarmonicGravity kernel(field(), n, n);
  auto ws = kernel.make_workspace();
  const auto& pts = points();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kernel.acceleration(pts[k], ws));
    k = (k + 1) % pts.size();
  }
}

void BM_GeographicLib(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const GravityField& f = field();
  std::vector<double> C, S;
  f.column_major(N, C, S);
  const GeographicLib::SphericalHarmonic sh(C, S, N, f.radius_km, GeographicLib::SphericalHarmonic::FULL);
  const auto& pts = points();
  std::size_t k = 0;
  for (auto _ : state) {
    double gx, gy, gz;
    benchmark::DoNotOptimize(sh(pts[k].x(), pts[k].y(), pts[k].z(), gx, gy, gz));
    benchmark::DoNotOptimize(gx + gy + gz);
    k = (k + 1) % pts.size();
  }
}

}  // namespace

BENCHMARK(BM_Perilune)->Arg(20)->Arg(50)->Arg(100)->Arg(165);
BENCHMARK(BM_GeographicLib)->Arg(20)->Arg(50)->Arg(100)->Arg(165);
BENCHMARK_MAIN();
