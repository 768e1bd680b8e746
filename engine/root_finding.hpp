#pragma once
// Bracketed scalar root finding for event location: the Illinois variant of regula falsi
// (Dowell & Jarratt 1971), superlinear (order ~1.44) and never leaving the bracket, so it
// converges on the smooth switching functions seen here in a handful of evaluations of
// the dense output (no force evaluations).
#include <cmath>

namespace perilune::engine {

// Finds t in [a, b] with g(t) = 0 given ga = g(a), gb = g(b) of opposite sign (or zero).
// Returns the right end of the final bracket (the first time g has taken the sign of gb),
// within tol of the root.
template <class G>
double locate_root(G&& g, double a, double b, double ga, double gb, double tol,
                   int max_iter = 100) {
  if (gb == 0.0) return b;
  if (ga == 0.0) return a;
  int side = 0;
  for (int it = 0; it < max_iter && std::abs(b - a) > tol; ++it) {
    double t = (a * gb - b * ga) / (gb - ga);
    // Keep a bisection safeguard so a badly scaled g cannot stall at one end.
    if (!(t > a && t < b)) t = 0.5 * (a + b);
    const double gt = g(t);
    if (gt == 0.0) return t;
    if ((gt > 0.0) == (gb > 0.0)) {
      b = t;
      gb = gt;
      if (side == 1) ga *= 0.5;
      side = 1;
    } else {
      a = t;
      ga = gt;
      if (side == -1) gb *= 0.5;
      side = -1;
    }
  }
  return b;
}

}  // namespace perilune::engine
