#pragma once
// Gauss-Legendre nodes and weights on [-1, 1] (exact for polynomials of degree <= 2Q - 1),
// computed once by Newton's iteration on the Legendre polynomial P_Q from Tricomi's initial
// guess cos(pi (i + 3/4) / (Q + 1/2)); converged to ~1e-16. The multistep methods' coefficient
// integrals use it (engine/stormer_cowell.hpp, engine/split_stormer.hpp).
#include <array>
#include <cmath>

namespace perilune::engine {

template <int Q>
struct GaussLegendre {
  std::array<double, Q> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < Q; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (Q + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int n = 2; n <= Q; ++n) {
          const double p2 = ((2.0 * n - 1.0) * z * p1 - (n - 1.0) * p0) / n;
          p0 = p1;
          p1 = p2;
        }
        dp = Q * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

}  // namespace perilune::engine
