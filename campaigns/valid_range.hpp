#pragma once
// The values a numeric campaign key may take: an interval, each end open or closed, possibly
// unbounded. A kind's key table holds each key's range once; the parser refuses base and grid
// values outside it, `perilune validate` computes the probability that a dispersion draws
// outside it, the runner records a dispersed sample outside it as failed without flying it,
// and `perilune keys` prints it.
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace perilune::campaigns {

// A number as messages print it (up to 8 significant digits).
inline std::string number_text(double x) {
  std::ostringstream o;
  o.precision(8);
  o << x;
  return o.str();
}

struct ValidRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;

  // Every finite value (the default).
  static ValidRange any() { return {}; }
  static ValidRange closed(double a, double b) { return {a, b, false, false}; }
  static ValidRange open(double a, double b) { return {a, b, true, true}; }
  static ValidRange left_open(double a, double b) { return {a, b, true, false}; }
  static ValidRange right_open(double a, double b) { return {a, b, false, true}; }
  static ValidRange at_least(double a) { return {a, std::numeric_limits<double>::infinity(), false, true}; }
  static ValidRange above(double a) { return {a, std::numeric_limits<double>::infinity(), true, true}; }

  bool bounded_below() const { return std::isfinite(lo); }
  bool bounded_above() const { return std::isfinite(hi); }
  bool bounded() const { return bounded_below() || bounded_above(); }
  // NaN and infinities are never valid.
  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  // "(1738, 1e+06)", "[0, 1)", ">= 0", "> 0", "any finite value".
  std::string describe() const {
    std::ostringstream o;
    o.precision(10);
    if (!bounded()) return "any finite value";
    if (!bounded_above()) {
      o << (lo_open ? "> " : ">= ") << lo;
      return o.str();
    }
    if (!bounded_below()) {
      o << (hi_open ? "< " : "<= ") << hi;
      return o.str();
    }
    o << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    return o.str();
  }
};

}  // namespace perilune::campaigns
