#pragma once
// Butcher tableaus of the embedded explicit Runge-Kutta pairs the engine offers.
//
// RKF7(8): E. Fehlberg, "Classical fifth-, sixth-, seventh-, and eighth-order Runge-Kutta
// formulas with stepsize control", NASA TR R-287 (1968), Table X. 13 stages; the 8th-order
// solution is propagated (local extrapolation, as Boost.Odeint's runge_kutta_fehlberg78
// does) and the difference to the 7th-order one, (41/840)(k1 + k11 - k12 - k13), is the
// error estimate.
#include <array>

namespace perilune::engine {

struct Rkf78Tableau {
  static constexpr int kStages = 13;
  static constexpr int kOrder = 8;       // order of the propagated solution
  static constexpr int kErrorOrder = 7;  // order of the embedded estimate
  static constexpr std::array<double, kStages> c = {
      0.0, 2.0 / 27.0, 1.0 / 9.0, 1.0 / 6.0, 5.0 / 12.0, 1.0 / 2.0, 5.0 / 6.0,
      1.0 / 6.0, 2.0 / 3.0, 1.0 / 3.0, 1.0, 0.0, 1.0};
  // a[i][j], j < i
  static constexpr std::array<std::array<double, kStages>, kStages> a = {{
      {},
      {2.0 / 27.0},
      {1.0 / 36.0, 1.0 / 12.0},
      {1.0 / 24.0, 0.0, 1.0 / 8.0},
      {5.0 / 12.0, 0.0, -25.0 / 16.0, 25.0 / 16.0},
      {1.0 / 20.0, 0.0, 0.0, 1.0 / 4.0, 1.0 / 5.0},
      {-25.0 / 108.0, 0.0, 0.0, 125.0 / 108.0, -65.0 / 27.0, 125.0 / 54.0},
      {31.0 / 300.0, 0.0, 0.0, 0.0, 61.0 / 225.0, -2.0 / 9.0, 13.0 / 900.0},
      {2.0, 0.0, 0.0, -53.0 / 6.0, 704.0 / 45.0, -107.0 / 9.0, 67.0 / 90.0, 3.0},
      {-91.0 / 108.0, 0.0, 0.0, 23.0 / 108.0, -976.0 / 135.0, 311.0 / 54.0, -19.0 / 60.0,
       17.0 / 6.0, -1.0 / 12.0},
      {2383.0 / 4100.0, 0.0, 0.0, -341.0 / 164.0, 4496.0 / 1025.0, -301.0 / 82.0,
       2133.0 / 4100.0, 45.0 / 82.0, 45.0 / 164.0, 18.0 / 41.0},
      {3.0 / 205.0, 0.0, 0.0, 0.0, 0.0, -6.0 / 41.0, -3.0 / 205.0, -3.0 / 41.0, 3.0 / 41.0,
       6.0 / 41.0, 0.0},
      {-1777.0 / 4100.0, 0.0, 0.0, -341.0 / 164.0, 4496.0 / 1025.0, -289.0 / 82.0,
       2193.0 / 4100.0, 51.0 / 82.0, 33.0 / 164.0, 12.0 / 41.0, 0.0, 1.0},
  }};
  static constexpr std::array<double, kStages> b = {
      0.0, 0.0, 0.0, 0.0, 0.0, 34.0 / 105.0, 9.0 / 35.0, 9.0 / 35.0, 9.0 / 280.0, 9.0 / 280.0,
      0.0, 41.0 / 840.0, 41.0 / 840.0};
  // b - b_hat (8th minus 7th order weights)
  static constexpr std::array<double, kStages> e = {
      -41.0 / 840.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
      -41.0 / 840.0, 41.0 / 840.0, 41.0 / 840.0};
};

}  // namespace perilune::engine
