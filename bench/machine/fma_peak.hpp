#pragma once
// A core's measured double-precision FMA throughput, for `perilune bench`: an FMA-bound loop
// (12 independent chains of acc = acc * a + b, more than latency x ports on any current x86
// core, so throughput and not latency bounds it) at a given vector width, timed on the
// thread's CPU clock. 2 flops per lane per FMA. The clock is whatever the core runs at under
// that load (turbo included), which is what a kernel running next to it gets; cpuinfo's
// nominal MHz is not (it put a measured kernel at 109 % of a "peak" once).
#include <optional>

namespace perilune::machine_bench {

// GFLOP/s at 4 lanes (AVX2 + FMA) or 8 lanes (AVX-512F); nullopt when the CPU lacks the ISA.
std::optional<double> measured_fma_gflops(int lanes);

}  // namespace perilune::machine_bench
