#include "bench/machine/fma_peak.hpp"

#include <time.h>

#include <algorithm>

namespace perilune::machine_bench {
namespace {

constexpr int kChains = 12;
constexpr long kIterations = 4'000'000;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The chains start at different values and a, b keep them bounded (|a| < 1), so no value
// becomes denormal or infinite; the sum is returned so nothing is optimized away.
template <class V>
__attribute__((always_inline)) inline double chains(double a_scalar, double b_scalar) {
  const V a = V{} + a_scalar, b = V{} + b_scalar;  // broadcast inside: no vector arguments (ABI)
  V acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = a * (1.0 + c);
  for (long it = 0; it < kIterations; ++it) {
#pragma GCC unroll 12
    for (int c = 0; c < kChains; ++c) acc[c] = acc[c] * a + b;
  }
  V s = acc[0];
  for (int c = 1; c < kChains; ++c) s += acc[c];
  double out = 0.0;
  for (int l = 0; l < static_cast<int>(sizeof(V) / sizeof(double)); ++l) out += s[l];
  return out;
}

typedef double V4 __attribute__((vector_size(32)));
typedef double V8 __attribute__((vector_size(64)));

__attribute__((target("avx2,fma"))) double run4() { return chains<V4>(0.999999, 1e-7); }
__attribute__((target("avx512f"))) double run8() { return chains<V8>(0.999999, 1e-7); }

template <class F>
double gflops(F f, int lanes) {
  double best = 0.0;
  volatile double sink = 0.0;
  for (int r = 0; r < 3; ++r) {  // best of three: a neighbour's burst only lowers a repeat
    const double t0 = thread_cpu_seconds();
    sink = sink + f();
    const double dt = thread_cpu_seconds() - t0;
    best = std::max(best, 2.0 * lanes * kChains * static_cast<double>(kIterations) / dt * 1e-9);
  }
  return best;
}

}  // namespace

std::optional<double> measured_fma_gflops(int lanes) {
  __builtin_cpu_init();
  if (lanes == 4 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return gflops(run4, 4);
  if (lanes == 8 && __builtin_cpu_supports("avx512f")) return gflops(run8, 8);
  return std::nullopt;
}

}  // namespace perilune::machine_bench
