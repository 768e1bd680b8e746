#pragma once
// A spherical-harmonic gravity model: fully normalized Stokes coefficients C_nm, S_nm
// (geodesy normalization: mean square of Pbar_nm(sin phi) cos(m lambda) over the sphere
// is 1, no Condon-Shortley phase), gravitational parameter and reference radius.
// C_00 is 1 by convention (the central term); models that omit degree 1 have it zero.
#include <cstddef>
#include <cmath>
#include <string>
#include <vector>

namespace perilune::models {

struct GravityField {
  std::string name;        // e.g. "LP165P"
  std::string source;      // file it came from
  std::string sha256;      // of that file
  double mu_km3s2 = 0.0;   // GM
  double radius_km = 0.0;  // reference radius of the expansion
  int degree = 0;          // highest degree held
  int order = 0;           // highest order held
  std::vector<double> C, S;  // triangular: index(n, m) = n (n + 1) / 2 + m

  static std::size_t index(int n, int m) {
    return static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1) / 2 +
           static_cast<std::size_t>(m);
  }
  double c(int n, int m) const { return C[index(n, m)]; }
  double s(int n, int m) const { return S[index(n, m)]; }

  // C and S up to degree n in GeographicLib's SphericalHarmonic layout (column-major over m;
  // S without its m = 0 column), for comparisons against that independent implementation.
  void column_major(int n, std::vector<double>& c_out, std::vector<double>& s_out) const {
    c_out.clear();
    s_out.clear();
    for (int m = 0; m <= n; ++m)
      for (int d = m; d <= n; ++d) c_out.push_back(c(d, m));
    for (int m = 1; m <= n; ++m)
      for (int d = m; d <= n; ++d) s_out.push_back(s(d, m));
  }

  // The unnormalized zonal coefficients C_n = sqrt(2n + 1) Cbar_n0 for n = 2..n_max (index n;
  // 0 and 1 are zero), the form the zonal theories take (models/frozen/). n_max <= degree.
  std::vector<double> unnormalized_zonals(int n_max) const {
    std::vector<double> cn(static_cast<std::size_t>(n_max) + 1, 0.0);
    for (int n = 2; n <= n_max; ++n) cn[static_cast<std::size_t>(n)] = std::sqrt(2.0 * n + 1.0) * c(n, 0);
    return cn;
  }

  // Storage for degree N with every coefficient zero except C_00 = 1.
  void resize(int n_max) {
    degree = order = n_max;
    C.assign(index(n_max, n_max) + 1, 0.0);
    S.assign(index(n_max, n_max) + 1, 0.0);
    C[0] = 1.0;
  }
};

}  // namespace perilune::models
