#pragma once
// Dense output over one accepted step [t0, t1], built from the step's end points.
//
// Components y[0, K) with K = System::kSecondOrderDim are positions whose derivatives are
// y[K, 2K): they get quintic Hermite interpolation from value, first and second derivative
// at both ends (local error O(h^6)); the matching velocities are the derivative of that
// quintic (O(h^5)). All other components get cubic Hermite from value and derivative.
// Quintic on positions matters: orbital elements computed from the interpolated state
// feed the switching functions, and a cubic's velocity error would move a switch by tens
// of seconds at typical lunar step sizes (h ~ 90 s, omega h ~ 0.08).
#include "engine/ode_types.hpp"

namespace perilune::engine {

template <int N, int K>
struct HermiteSegment {
  static_assert(2 * K <= N, "second-order block must fit in the state");
  double t0 = 0.0, t1 = 0.0;
  Vec<N> y0, y1, f0, f1;

  double duration() const { return t1 - t0; }

  Vec<N> operator()(double t) const {
    Vec<N> y;
    evaluate(t, y);
    return y;
  }

  void evaluate(double t, Vec<N>& y) const {
    const double h = t1 - t0;
    const double s = h != 0.0 ? (t - t0) / h : 0.0;
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    if constexpr (K > 0) {
      const double H0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
      const double H1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
      const double H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
      const double G0 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
      const double G1 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
      const double G2 = 0.5 * s3 - s4 + 0.5 * s5;
      const double dH0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
      const double dH1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
      const double dH2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
      const double dG1 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
      const double dG2 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
      const double h2 = h * h;
      for (int i = 0; i < K; ++i) {
        const double q0 = y0[i], q1 = y1[i];
        const double d0 = h * f0[i], d1 = h * f1[i];
        const double a0 = h2 * f0[K + i], a1 = h2 * f1[K + i];
        y[i] = H0 * q0 + H1 * d0 + H2 * a0 + G0 * q1 + G1 * d1 + G2 * a1;
        const double dq = dH0 * (q0 - q1) + dH1 * d0 + dH2 * a0 + dG1 * d1 + dG2 * a1;
        y[K + i] = h != 0.0 ? dq / h : y0[K + i];
      }
    }
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
    const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
    for (int i = 2 * K; i < N; ++i) {
      y[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    }
  }
};

}  // namespace perilune::engine
