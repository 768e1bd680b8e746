#include <GeographicLib/SphericalHarmonic.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "bench/machine/fma_peak.hpp"
#include "bench/machine/measure.hpp"
#include "bench/machine/sections.hpp"
#include "models/spherical_harmonic_gravity.hpp"

namespace perilune::machine_bench {
namespace {

// The same 1000 points 10-100 km above the surface for every kernel timed.
std::vector<Eigen::Vector3d> bench_points() {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> G(0, 1);
  std::uniform_real_distribution<double> H(10.0, 100.0);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 1000; ++k) pts.push_back(Eigen::Vector3d(G(rng), G(rng), G(rng)).normalized() * (1738.0 + H(rng)));
  return pts;
}

// The best nanoseconds an exact evaluation takes over `calls` calls cycling through `pts`.
double kernel_ns(const models::SphericalHarmonicGravity& kernel, models::SphericalHarmonicGravity::Workspace& ws,
                 const std::vector<Eigen::Vector3d>& pts, int calls) {
  volatile double sink = 0;
  return best_ns_per_call([&](int k) { sink = sink + kernel.acceleration(pts[static_cast<std::size_t>(k) % pts.size()], ws).x(); },
                          calls, 1);
}

// A core's double-precision peak: clock (cpuinfo "cpu MHz", the nominal one: turbo raises it)
// x SIMD lanes x 2 (FMA) x `units` FMA units, for avx512 (8 lanes) and avx2 + fma (4); SSE2 has
// no FMA: 2 lanes x `units` ports.
double peak_gflops(const std::string& isa, double ghz, int units) {
  if (isa == "avx512") return ghz * 8 * 2 * units;
  if (isa == "avx2") return ghz * 4 * 2 * units;
  return ghz * 2 * units;
}
std::pair<std::string, double> core_isa_and_ghz() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, isa = "sse2";
  double mhz = NAN;
  while (std::getline(in, line)) {
    if (line.rfind("cpu MHz", 0) == 0 && std::isnan(mhz)) mhz = std::strtod(line.substr(line.find(':') + 1).c_str(), nullptr);
    if (line.rfind("flags", 0) == 0 && isa == "sse2") {
      const bool avx512 = line.find(" avx512f") != std::string::npos;
      const bool avx2 = line.find(" avx2") != std::string::npos && line.find(" fma") != std::string::npos;
      isa = avx512 ? "avx512" : avx2 ? "avx2" : "sse2";
    }
  }
  return {isa, mhz / 1000.0};
}
// The instructions the exact kernel runs at a block width (models/spherical_harmonic_gravity.cpp):
// 8 lanes are the x86-64-v4 (AVX-512) entry points, 4 lanes the x86-64-v3 (AVX2 + FMA) clone, or
// SSE2 on cores without AVX2.
std::string kernel_isa(const std::string& core_isa, int lanes) {
  return lanes == 8 ? "avx512" : core_isa == "sse2" ? "sse2" : "avx2";
}

}  // namespace

double gravity_section(const models::GravityField& field, bool quick, std::ostream& out, nlohmann::json& j) {
  const std::vector<Eigen::Vector3d> pts = bench_points();
  const int calls = quick ? 500 : 5000, repeats = quick ? 5 : 9;
  std::map<int, double> ours, geolib;
  std::map<int, Spread> ratio_spread;
  out << "gravity, LP165P, ns per evaluation (same 1000 points, 10-100 km):\n"
      << "  degree    Perilune  GeographicLib   ratio (median of " << repeats << " interleaved repeats, range)\n";
  for (int n : {20, 50, 100, 165}) {
    models::SphericalHarmonicGravity kernel(field, n, n);
    auto ws = kernel.make_workspace();
    volatile double sink = 0;
    std::vector<double> C, S;
    field.column_major(n, C, S);
    const GeographicLib::SphericalHarmonic sh(C, S, n, field.radius_km, GeographicLib::SphericalHarmonic::FULL);
    const int gcalls = std::max(100, calls / 4);
    // Interleaved: each repeat times both, so a neighbour's burst hits one ratio, not one side.
    std::vector<double> ratios;
    ours[n] = geolib[n] = 1e300;
    for (int r = 0; r < repeats; ++r) {
      const double o = kernel_ns(kernel, ws, pts, calls);
      const double g = best_ns_per_call([&](int k) {
        double gx, gy, gz;
        const auto& p = pts[static_cast<std::size_t>(k) % 1000];
        sink = sink + sh(p.x(), p.y(), p.z(), gx, gy, gz) + gx;
      }, gcalls, 1);
      ours[n] = std::min(ours[n], o);
      geolib[n] = std::min(geolib[n], g);
      ratios.push_back(g / o);
    }
    ratio_spread[n] = spread_of(ratios);
    out << "  " << std::setw(6) << n << std::setw(12) << std::fixed << std::setprecision(0) << ours[n] << std::setw(15)
        << geolib[n] << "   " << spread_text(ratio_spread[n]) << "\n";
  }

  nlohmann::json ratios = nlohmann::json::object();
  for (const auto& [n, sp] : ratio_spread) ratios[std::to_string(n)] = spread_json(sp);
  j["gravity_ns_per_eval"] = by_key(ours);
  j["geographiclib_ns_per_eval"] = by_key(geolib);
  j["gravity_ratio_vs_geographiclib"] = ratios;
  return ours[165];
}

void kernel_peak_section(const models::GravityField& field, double ns_165, bool quick, std::ostream& out,
                         nlohmann::json& j) {
  const models::SphericalHarmonicGravity widest(field, 165, 165);
  const int lanes = widest.lanes();
  const double flops_165 = widest.flops_per_evaluation();
  const double gflops_165 = flops_165 / ns_165;
  const auto [core_isa, ghz] = core_isa_and_ghz();
  const std::string isa = kernel_isa(core_isa, lanes);
  // Peaks measured by an FMA-bound loop at the core's widest vectors and at the kernel's; the
  // nominal-clock figures only where no such loop can run (SSE2 cores).
  const double nominal_core = peak_gflops(core_isa, ghz, 2), nominal_kernel = peak_gflops(isa, ghz, 2);
  // NaN where the loop cannot run (plain doubles: GCC 12 warns falsely on optionals here).
  const double nan = std::nan(""), fma8 = core_isa == "avx512" ? measured_fma_gflops(8).value_or(nan) : nan,
               fma4 = measured_fma_gflops(4).value_or(nan);
  const double core_peak = std::isfinite(fma8) ? fma8 : std::isfinite(fma4) ? fma4 : nominal_core;
  const double code_fma = lanes == 8 ? fma8 : fma4;
  const double kernel_peak = std::isfinite(code_fma) ? code_fma : nominal_kernel;
  out << "\nexact kernel at degree 165, " << lanes << " orders per block (" << isa << "): " << std::setprecision(0)
      << flops_165 << " flops per evaluation, " << std::setprecision(2) << gflops_165 << " GFLOP/s; core peak "
      << core_peak << " GFLOP/s (" << core_isa << ", "
      << (std::isfinite(fma4) ? "measured by an FMA-bound loop" : "nominal clock, 2 FMA units assumed") << "; "
      << std::setprecision(0) << 100.0 * gflops_165 / core_peak << "%), " << std::setprecision(2) << kernel_peak
      << " GFLOP/s for the kernel's " << isa << " code (" << std::setprecision(0)
      << 100.0 * gflops_165 / kernel_peak << "%); the nominal " << std::setprecision(2) << ghz << " GHz would give "
      << nominal_core << " and " << nominal_kernel << "\n" << std::setprecision(2);
  j["gravity_flops_per_eval_165"] = flops_165;
  j["gravity_gflops_165"] = gflops_165;
  j["core_peak_gflops"] = core_peak;
  j["kernel_code_peak_gflops"] = kernel_peak;
  j["core_isa"] = core_isa;
  j["kernel_isa"] = isa;
  j["gravity_kernel_lanes"] = lanes;

  // The fraction of the core's peak, each repeat timing the kernel and the FMA loop back to back:
  // on a shared machine the clock drifts between sections, so the two best values above can come
  // from different moments; this ratio cannot.
  const std::vector<Eigen::Vector3d> pts = bench_points();
  const int calls = quick ? 500 : 5000, repeats = quick ? 5 : 9;
  auto ww = widest.make_workspace();
  const auto widest_ns = [&] { return kernel_ns(widest, ww, pts, calls); };
  std::vector<double> fractions;
  if (std::isfinite(core_isa == "avx512" ? fma8 : fma4))
    for (int r = 0; r < repeats; ++r) {
      const double ns = widest_ns();
      fractions.push_back(flops_165 / ns / measured_fma_gflops(core_isa == "avx512" ? 8 : 4).value_or(nan));
    }
  const Spread fraction = spread_of(fractions);
  if (fraction.n)
    out << "  fraction of the core's peak, kernel and FMA loop timed back to back: " << std::setprecision(3)
        << fraction.median << " (range " << fraction.min << "-" << fraction.max << " over " << fraction.n
        << " repeats)\n" << std::setprecision(2);
  j["gravity_peak_fraction_165"] = spread_json(fraction);

  // The block width's own effect: the same points through 4-lane blocks and the widest, timed
  // interleaved, and every acceleration and potential compared bit for bit.
  if (lanes == 4) {
    j["gravity_lanes_speedup_165"] = nullptr;
    j["gravity_lanes_bit_identical"] = nullptr;
    return;
  }
  const models::SphericalHarmonicGravity four(field, 165, 165, 4);
  auto w4 = four.make_workspace();
  long differing = 0;
  for (const auto& p : pts) {
    double u4 = 0, uw = 0;
    differing += four.acceleration(p, w4, &u4) != widest.acceleration(p, ww, &uw) || u4 != uw;
  }
  std::vector<double> speedups;
  for (int r = 0; r < repeats; ++r) {
    const double t4 = kernel_ns(four, w4, pts, calls);
    speedups.push_back(t4 / widest_ns());
  }
  const Spread sp = spread_of(speedups);
  out << "  " << lanes << " lanes against 4: " << spread_text(sp) << " faster; accelerations and potentials at "
      << pts.size() << " points " << (differing == 0 ? "equal to the bit" : "DIFFERENT") << " (" << differing
      << " differ)\n";
  j["gravity_lanes_speedup_165"] = spread_json(sp);
  j["gravity_lanes_bit_identical"] = differing == 0;
}

}  // namespace perilune::machine_bench
