#pragma once
// Gravitational acceleration and potential of a fully normalized spherical-harmonic field,
// singularity-free at the poles (Pines 1973 formulation, normalized).
//
//   U(r) = (mu / r) sum_{n=0..N} (R/r)^n sum_{m=0..min(n,M)} Abar_nm(u) [C_nm r_m + S_nm i_m]
//
// with s, t, u = x/r, y/r, z/r, r_m + i i_m = (s + i t)^m (= cos^m(phi) e^{i m lambda}) and
// Abar_nm = Pbar_nm(u) / cos^m(phi), the "derived" normalized Legendre functions, which are
// polynomials in u and therefore finite at the poles. The gradient is (Pines):
//   a = mu/r^2 (a1 + s a4, a2 + t a4, a3 + u a4),
//   a1 = sum rho^n m Abar_nm (C r_{m-1} + S i_{m-1}),  a2 = sum rho^n m Abar_nm (S r_{m-1} - C i_{m-1})
//   a3 = sum rho^n k3_nm Abar_{n,m+1} D_nm,           a4 = -sum rho^n (n+m+1) Abar_nm D_nm - u a3
// where D_nm = C r_m + S i_m and k3 = sqrt((2-d_m0)/2 (n-m)(n+m+1)) is the normalization ratio
// Nbar_nm / Nbar_{n,m+1}. (Derivation: differentiate the homogeneous form; Pines' a4 term
// -sum rho^n A_{n+1,m+1} D_nm is rewritten with (n+m+1) A_nm + u A_{n,m+1} = A_{n+1,m+1} for
// the unnormalized A_nm = d^m P_n / du^m, so column m+1 is needed at degree n only.)
//
// Algorithm: forward column recursion in n for rho^n Abar_nm (the standard normalized
// three-term recursion, stable to high degree), run for blocks of consecutive orders at once in
// one SIMD vector (GCC vector extensions), so the sequential dependency of one column is hidden
// behind the others. A block is 8 orders on a core with AVX-512 (x86-64-v4: two 512-bit FMA
// units do twice the work per cycle of the AVX2 code) and 4 elsewhere (x86-64-v3 AVX2 + FMA,
// or the SSE2 baseline), chosen when the kernel is built; every lane does the same operations
// in the same order at either width, so the result does not depend on it (bit-identical at
// degree 165, tests/gravity_vs_geographiclib_test.cpp: LaneWidthDoesNotChangeABit).
// Coefficients (C, S, recursion factors, k3) are laid out per block in exactly the order the
// loop reads them. No allocation, no division, no branch in the inner loop.
//
// Range: Abar_nm at the poles grows like sqrt((n+m)!/(n-m)!) / (2^m m!), about 1e251 at
// degree 1200 and beyond double range near degree 1450; models up to degree ~1400 are
// therefore safe without extra scaling.
// Accuracy: agrees with GeographicLib's Clenshaw summation to ~1e-14 relative at degree 165
// (tests/gravity_vs_geographiclib_test.cpp).
#include <Eigen/Dense>

#include <variant>
#include <vector>

#include "models/gravity_field.hpp"

namespace perilune::models {

class SphericalHarmonicGravity {
 public:
  static constexpr int kMaxLanes = 8;

  struct Workspace {
    std::vector<double> rm, im;  // real/imag parts of (s + i t)^m, m = 0..M+1
  };

  // Orders per block the CPU runs at its widest: 8 with AVX-512 (x86-64-v4), else 4. The
  // environment variable PERILUNE_KERNEL_LANES=4 caps it (for A/B measurements).
  static int widest_lanes();

  // lanes: 4 or 8 orders per block, 0 for widest_lanes(); 8 needs an x86-64-v4 CPU.
  SphericalHarmonicGravity(const GravityField& field, int degree, int order, int lanes = 0);

  int degree() const { return degree_; }
  int lanes() const { return rows_.index() == 1 ? 8 : 4; }
  int order() const { return order_; }
  double mu() const { return mu_; }
  double radius() const { return radius_; }

  Workspace make_workspace() const;

  // r in the body-fixed frame of the field, km. Returns the acceleration in km/s^2 and,
  // if potential != nullptr, the potential in km^2/s^2 (positive convention, U = mu/r + ...).
  Eigen::Vector3d acceleration(const Eigen::Vector3d& r, Workspace& ws,
                               double* potential = nullptr) const;

  // The longitude-free part of acceleration(): for one rho = R/r and u = z/r, six sums over
  // the degree per order (the recursion, ~all of the cost). Points that share rho and u (a
  // latitude row of the surrogate's grid) share them: a row of K points costs one recursion
  // plus K O(order) combinations.
  struct OrderSums {
    double rho = 0.0, u = 0.0;
    std::vector<double> v;  // per block of lanes() orders: s1c, s1s, s3c, s3s, s4c, s4s, lanes() each
  };
  void order_sums(double rho, double u, OrderSums& out) const;
  // acceleration() at the point with s, t = x/r, y/r and 1/r = inv_r, from the sums of its rho
  // and u: when those are formed from the point as acceleration() forms them, the result is
  // acceleration()'s up to the last bit (multiply-adds may be contracted differently: < 1e-18
  // relative, tests/surrogate_test.cpp).
  Eigen::Vector3d acceleration_from_sums(const OrderSums& sums, double s, double t, double inv_r,
                                         Workspace& ws) const;

  // acceleration_from_sums() for `count` points that share the sums (a latitude row of the
  // surrogate's grid): s[k], t[k] and the row's 1/r in, out[k] out. The points go through SIMD
  // lanes (lanes() at a time), each lane doing the per-point function's operations in its order,
  // so out[k] equals acceleration_from_sums(sums, s[k], t[k], inv_r, ws) to the bit
  // (tests/surrogate_test.cpp); the per-point order loop is a chain of dependent multiply-adds,
  // the lanes run independent chains side by side.
  void row_from_sums(const OrderSums& sums, const double* s, const double* t, int count, double inv_r,
                     Eigen::Vector3d* out) const;

  // Floating-point operations one acceleration() executes (an FMA counts 2, padded lanes of
  // the last block included: what the hardware does): 25 per lane and recursion step (the two
  // three-term recursions 5 + 5, the degree counter 1, the six sums 6 x 2, the products k3 wn
  // and f v 2), 6 per order for (s + i t)^m, 18 per order for the block ends, about 40 of
  // set-up. 354,808 at degree and order 165 with 4 lanes, 363,208 with 8 (perilune bench:
  // gravity_gflops_165).
  double flops_per_evaluation() const;

 private:
  template <int L>
  struct LanesOf {
    typedef double type __attribute__((vector_size(L * sizeof(double))));
  };
  template <int L>
  using Lanes = typename LanesOf<L>::type;
  template <int L>
  struct alignas(L * sizeof(double)) Row {  // one recursion step k of one block, for all lanes
    Lanes<L> c, s;
    Lanes<L> a0, b0;  // column m recursion at degree n = m + k
    Lanes<L> a1, b1;  // column m + 1 recursion at degree n + 1
    Lanes<L> k3;
  };
  struct Block {
    int m0 = 0;
    int steps = 0;        // rows in this block
    std::size_t first = 0;  // index of its first row
  };
  template <int L>
  void lay_out(const GravityField& field, std::vector<Row<L>>& rows);
  template <int L>
  const Row<L>* rows() const;
  template <int L, class PerBlock>
  void sum_orders(double rho, double u, PerBlock&& per_block) const;
  template <int L>
  Eigen::Vector3d accelerate(const Eigen::Vector3d& r, Workspace& ws, double* potential) const;
  template <int L>
  void sums_into(double rho, double u, OrderSums& out) const;
  template <int L>
  Eigen::Vector3d combine_sums(const OrderSums& sums, double s, double t, double inv_r, Workspace& ws) const;
  template <int L>
  void combine_row(const OrderSums& sums, const double* s, const double* t, int count, double inv_r,
                   Eigen::Vector3d* out) const;
  // The entry points compiled per instruction set (spherical_harmonic_gravity.cpp).
  Eigen::Vector3d acceleration4(const Eigen::Vector3d& r, Workspace& ws, double* potential) const;
  Eigen::Vector3d acceleration8(const Eigen::Vector3d& r, Workspace& ws, double* potential) const;
  void order_sums4(double rho, double u, OrderSums& out) const;
  void order_sums8(double rho, double u, OrderSums& out) const;
  Eigen::Vector3d from_sums4(const OrderSums& sums, double s, double t, double inv_r, Workspace& ws) const;
  Eigen::Vector3d from_sums8(const OrderSums& sums, double s, double t, double inv_r, Workspace& ws) const;
  void row_from_sums4(const OrderSums& sums, const double* s, const double* t, int count, double inv_r,
                      Eigen::Vector3d* out) const;
  void row_from_sums8(const OrderSums& sums, const double* s, const double* t, int count, double inv_r,
                      Eigen::Vector3d* out) const;

  int degree_, order_;
  double mu_, radius_;
  std::variant<std::vector<Row<4>>, std::vector<Row<8>>> rows_;  // the layout of the width in use
  std::vector<Block> blocks_;
  std::vector<double> sectoral_;  // Abar_mm, m = 0..M+1
};

}  // namespace perilune::models
