#pragma once
// Variance-based (Sobol') sensitivity of result columns to the dispersed inputs:
// [statistics] sensitivity = "sobol".
//
// Design (Saltelli 2002; Saltelli et al. 2010, Comput. Phys. Commun. 181, 259): per grid point
// two independent N x d matrices A and B of the d dispersed inputs ([dispersion], each key's
// own stream or Sobol' dimension, so reproducible per key), and for every input i the matrix
// A_B^(i): A with column i taken from B. The campaign flies the N (d + 2) rows of A, B and
// the A_B^(i), so samples_per_point in the file is N (d + 2); /sensitivity/saltelli_matrix and
// saltelli_row say which row of which matrix each sample is.
//
// Estimators, f the column's value, V the variance of f over A and B together:
//   first order  S_i  = (1/N) sum_j (f(B)_j - f0) (f(A_B^(i))_j - f(A)_j) / V   (Saltelli 2010,
//                table 2 b; f0 the mean over A and B, subtracted so the estimator's variance does
//                not grow with the column's mean)
//   total order  ST_i = (1/2N) sum_j (f(A)_j - f(A_B^(i))_j)^2 / V       (Jansen 1999, table 2 f)
// Rows j with any of their d + 2 samples failed, pending or non-finite are left out (rows_used);
// a column that does not vary (relative spread below 1e-12) has NaN indices.
// 95% intervals: percentile bootstrap over the rows (Efron & Tibshirani 1993), resamples drawn
// from the Philox stream "sensitivity.bootstrap" at counter (grid point, resample, draw), so
// they are the same for every thread count, shard split and resume.
// Accuracy: the estimators' error falls like 1/sqrt(N) for random and LHS designs and faster
// for Sobol' points; tests/sensitivity_test.cpp checks the Ishigami function's analytic
// indices (Ishigami & Homma 1990) through a whole campaign.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/row_source.hpp"
#include "io/results_file.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

struct SobolIndices {
  std::vector<double> first, total;  // [d]
};
// The estimators above on one design: fA, fB [n], fAB [d][n].
SobolIndices sobol_indices(const std::vector<double>& fA, const std::vector<double>& fB,
                           const std::vector<std::vector<double>>& fAB);

// Fills c.dispersed with the Saltelli design and sets samples_per_point to N (d + 2)
// (N = c.sensitivity.base_samples). Called by the parser.
void draw_saltelli_design(Campaign& c);

// Matrix (0 = A, 1 = B, 2 + i = A_B^(i)) and row of sample k.
std::pair<int, std::size_t> saltelli_role(const Campaign& c, std::size_t k);

// The /sensitivity analysis group (io::AnalysisGroupLayout; nothing when sensitivity is off):
// saltelli_matrix and saltelli_row per sample, one subgroup per analysed column with the
// indices over [grid..., input] and rows_used, std over the grid.
void plan_sensitivity(const Campaign& c, io::ResultsLayout& layout);
// Its values, keyed "sensitivity/<column>/<dataset>", from the final rows.
std::map<std::string, std::vector<double>> compute_sensitivity(const Campaign& c, const RowSource& src);

// /sensitivity of a results file (empty `inputs` when the campaign had none): the input
// names and every index dataset keyed "<column>/<dataset>", row-major [grid..., input].
struct SensitivityContents {
  std::vector<std::string> inputs;
  std::vector<std::string> columns;
  std::map<std::string, std::vector<double>> values;
};
SensitivityContents read_sensitivity(const std::filesystem::path& path);

}  // namespace perilune::campaigns
