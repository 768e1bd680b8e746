#pragma once
// Chebyshev interpolation of smooth vector functions of time on uniform segments.
//
// Used for everything the force model needs as a function of time only (third-body
// positions, the Moon's orientation angles, Earth's pole): sampled once per campaign at
// Chebyshev nodes (exact interpolation there, near-minimax elsewhere), then evaluated with
// Clenshaw's recurrence in the hot loop at a cost of ~2 flops per coefficient.
#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace perilune::engine {

// Clenshaw evaluation of sum_k c[k] T_k(x), x in [-1, 1].
inline double chebyshev_eval(const double* c, int n, double x) {
  double b1 = 0.0, b2 = 0.0;
  const double x2 = 2.0 * x;
  for (int k = n - 1; k >= 1; --k) {
    const double b0 = x2 * b1 - b2 + c[k];
    b2 = b1;
    b1 = b0;
  }
  return x * b1 - b2 + c[0];
}

template <int Dim>
class SegmentedChebyshev {
 public:
  using Value = Eigen::Matrix<double, Dim, 1>;

  SegmentedChebyshev() = default;

  // Fits f over [t0, t1] with segments of length `segment` and `n_coef` coefficients each.
  template <class F>
  SegmentedChebyshev(F&& f, double t0, double t1, double segment, int n_coef)
      : t0_(t0), seg_(segment), n_coef_(n_coef) {
    if (!(t1 > t0) || !(segment > 0) || n_coef < 2) {
      throw std::invalid_argument("SegmentedChebyshev: invalid span, segment or degree");
    }
    n_seg_ = static_cast<int>(std::ceil((t1 - t0) / segment));
    if (n_seg_ < 1) n_seg_ = 1;
    coef_.assign(static_cast<std::size_t>(n_seg_) * Dim * n_coef, 0.0);
    std::vector<Value> samples(n_coef);
    std::vector<double> nodes(n_coef);
    for (int j = 0; j < n_coef; ++j) nodes[j] = std::cos(M_PI * (j + 0.5) / n_coef);
    for (int s = 0; s < n_seg_; ++s) {
      const double a = t0 + s * segment;
      for (int j = 0; j < n_coef; ++j) samples[j] = f(a + 0.5 * segment * (nodes[j] + 1.0));
      // Layout [segment][k][component]: the evaluation runs the components' recurrences
      // side by side (independent chains, vector registers) instead of one after another.
      double* c = &coef_[static_cast<std::size_t>(s) * Dim * n_coef];
      for (int d = 0; d < Dim; ++d) {
        for (int k = 0; k < n_coef; ++k) {
          double sum = 0.0;
          for (int j = 0; j < n_coef; ++j) sum += samples[j][d] * std::cos(M_PI * k * (j + 0.5) / n_coef);
          c[k * Dim + d] = (k == 0 ? 1.0 : 2.0) * sum / n_coef;
        }
      }
    }
  }

  double t_begin() const { return t0_; }
  double t_end() const { return t0_ + n_seg_ * seg_; }

  int coefficients() const { return n_coef_; }

  // The coefficients [k][component] of the segment holding t and t's position x in [-1, 1]
  // there. Values outside [t_begin, t_end] are extrapolated from the first/last segment;
  // callers build the table over the whole span they integrate (with margin).
  const double* segment_coefficients(double t, double& x) const {
    int s = static_cast<int>(std::floor((t - t0_) / seg_));
    if (s < 0) s = 0;
    if (s >= n_seg_) s = n_seg_ - 1;
    const double a = t0_ + s * seg_;
    x = 2.0 * (t - a) / seg_ - 1.0;
    return &coef_[static_cast<std::size_t>(s) * Dim * n_coef_];
  }

  // Every component by Clenshaw's recurrence, all Dim of them advanced together: per
  // component the same operations in the same order as chebyshev_eval, so the same bits.
  Value operator()(double t) const {
    double x = 0.0;
    const double* c = segment_coefficients(t, x);
    const double x2 = 2.0 * x;
    double b1[Dim] = {}, b2[Dim] = {};
    for (int k = n_coef_ - 1; k >= 1; --k) {
      const double* ck = c + static_cast<std::ptrdiff_t>(k) * Dim;
      for (int d = 0; d < Dim; ++d) {
        const double b0 = x2 * b1[d] - b2[d] + ck[d];
        b2[d] = b1[d];
        b1[d] = b0;
      }
    }
    Value v;
    for (int d = 0; d < Dim; ++d) v[d] = x * b1[d] - b2[d] + c[d];
    return v;
  }

 private:
  double t0_ = 0.0, seg_ = 1.0;
  int n_seg_ = 0, n_coef_ = 0;
  std::vector<double> coef_;
};

}  // namespace perilune::engine
