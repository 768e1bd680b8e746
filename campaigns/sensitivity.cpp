#include "campaigns/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "campaigns/mission_kind.hpp"
#include "campaigns/statistics.hpp"
#include "engine/random_streams.hpp"

namespace perilune::campaigns {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kGroup = "sensitivity";   // the results file's group
constexpr const char* kInputScale = "input";    // its string scale: the dispersed inputs
const char* const kPerInput[] = {"first_order",          "first_order_ci_low", "first_order_ci_high",
                                 "total_order",          "total_order_ci_low", "total_order_ci_high"};

// Percentile of the finite values (type 7).
double percentile(std::vector<double>& v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  std::sort(v.begin(), v.end());
  return quantile_sorted(v, q);
}

}  // namespace

SobolIndices sobol_indices(const std::vector<double>& fA, const std::vector<double>& fB,
                           const std::vector<std::vector<double>>& fAB) {
  const std::size_t n = fA.size(), d = fAB.size();
  SobolIndices out{std::vector<double>(d, kNaN), std::vector<double>(d, kNaN)};
  if (n < 2) return out;
  // Variance over A and B together (both are samples of the input distribution).
  double mean = 0.0;
  for (std::size_t j = 0; j < n; ++j) mean += fA[j] + fB[j];
  mean /= 2.0 * static_cast<double>(n);
  double var = 0.0;
  for (std::size_t j = 0; j < n; ++j) var += (fA[j] - mean) * (fA[j] - mean) + (fB[j] - mean) * (fB[j] - mean);
  var /= 2.0 * static_cast<double>(n) - 1.0;
  // A column that does not vary (to rounding: relative spread below 1e-12) has no indices.
  if (!(var > 1e-24 * mean * mean) || !(var > 0.0)) return out;
  for (std::size_t i = 0; i < d; ++i) {
    double first = 0.0, total = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      // f(B) centred: the estimator's expectation does not change, its variance does not grow
      // with the mean (a 50 km altitude varying by 1 km would otherwise swamp it).
      first += (fB[j] - mean) * (fAB[i][j] - fA[j]);
      total += (fA[j] - fAB[i][j]) * (fA[j] - fAB[i][j]);
    }
    out.first[i] = first / static_cast<double>(n) / var;
    out.total[i] = total / (2.0 * static_cast<double>(n)) / var;
  }
  return out;
}

void draw_saltelli_design(Campaign& c) {
  const std::size_t d = c.dispersion.keys.size(), N = c.sensitivity.base_samples, M = N * (d + 2);
  const std::size_t points = c.grid_point_count();
  DispersionSet base = c.dispersion;
  base.samples_per_point = N;
  c.dispersion.samples_per_point = M;
  c.dispersed.assign(points * M * d, 0.0);
  for (std::size_t i = 0; i < d; ++i) {
    const DispersionSpec& spec = c.dispersion.keys[i];
    const std::vector<double> uA = base.units(c.seed, spec, points, 0);
    const std::vector<double> uB = base.units(c.seed, spec, points, 1);
    const std::size_t field = c.key_index(spec.key);
    for (std::size_t g = 0; g < points; ++g) {
      const double nominal = c.grid_point(g)[field];
      for (std::size_t m = 0; m < d + 2; ++m) {
        // Column i comes from B in B itself and in A_B^(i); from A everywhere else.
        const bool from_b = m == 1 || m == i + 2;
        for (std::size_t r = 0; r < N; ++r) {
          const double u = (from_b ? uB : uA)[g * N + r];
          c.dispersed[(g * M + m * N + r) * d + i] = DispersionSet::value(spec, u, nominal);
        }
      }
    }
  }
}

std::pair<int, std::size_t> saltelli_role(const Campaign& c, std::size_t k) {
  const std::size_t N = c.sensitivity.base_samples;
  const std::size_t local = k % c.dispersion.samples_per_point;
  return {static_cast<int>(local / N), local % N};
}

void plan_sensitivity(const Campaign& c, io::ResultsLayout& L) {
  if (!c.sensitivity.enabled()) return;
  io::AnalysisGroupLayout& S = L.analysis_groups.emplace_back();
  S.name = kGroup;
  S.label_scale = kInputScale;
  S.label_description = "the dispersed inputs, in the order of [dispersion]";
  for (const DispersionSpec& k : c.dispersion.keys) S.labels.push_back(k.key);
  for (const std::string& col : c.sensitivity.columns) S.subgroups.push_back({col, L.schema.column(col).units});
  S.labelled_datasets.assign(std::begin(kPerInput), std::end(kPerInput));
  S.grid_datasets = {{"rows_used", false}, {"std", true}};
  S.grid_dims = grid_scale_names(c);
  const std::size_t n = c.sample_count();
  io::AnalysisGroupLayout::PerSample matrix{"saltelli_matrix", "Saltelli design matrix of the sample: 0 = A, 1 = B, 2 + i = A_B^(i) (input i from B)", {}};
  io::AnalysisGroupLayout::PerSample row{"saltelli_row", "row of the sample within its design matrix", {}};
  matrix.values.resize(n);
  row.values.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [m, r] = saltelli_role(c, k);
    matrix.values[k] = m;
    row.values[k] = static_cast<std::int32_t>(r);
  }
  S.per_sample = {std::move(matrix), std::move(row)};
  S.string_attrs["method"] = "sobol";
  S.string_attrs["first_order_estimator"] = "Saltelli et al. 2010, table 2 (b)";
  S.string_attrs["total_order_estimator"] = "Jansen 1999 (Saltelli et al. 2010, table 2 (f))";
  S.string_attrs["interval"] = "95% percentile bootstrap over design rows";
  S.number_attrs["base_samples"] = static_cast<double>(c.sensitivity.base_samples);
  S.number_attrs["bootstrap_resamples"] = static_cast<double>(c.sensitivity.bootstrap);
}

std::map<std::string, std::vector<double>> compute_sensitivity(const Campaign& c, const RowSource& src) {
  std::map<std::string, std::vector<double>> out;
  if (!c.sensitivity.enabled()) return out;
  const std::size_t d = c.dispersion.keys.size(), N = c.sensitivity.base_samples, M = c.dispersion.samples_per_point;
  const std::size_t points = c.grid_point_count(), B = c.sensitivity.bootstrap;
  const engine::RandomStream rs(c.seed, engine::stream_id("sensitivity.bootstrap"));

  for (const std::string& col : c.sensitivity.columns) {
    const std::string prefix = std::string(kGroup) + "/" + col + "/";
    for (const char* ds : kPerInput) out[prefix + ds].assign(points * d, kNaN);
    out[prefix + "rows_used"].assign(points, 0.0);
    out[prefix + "std"].assign(points, kNaN);
    for (std::size_t g = 0; g < points; ++g) {
      // The grid point's M = (d + 2) N samples, read as one block.
      const std::vector<io::SampleStatus> st = src.statuses(g * M, (g + 1) * M);
      const std::vector<double> v = src.column(col, g * M, (g + 1) * M);
      auto value = [&](std::size_t m, std::size_t r) { return v[m * N + r]; };
      // The usable design rows: all d + 2 samples of the row finished with a finite value.
      std::vector<double> fA, fB;
      std::vector<std::vector<double>> fAB(d);
      for (std::size_t r = 0; r < N; ++r) {
        bool ok = true;
        for (std::size_t m = 0; m < d + 2 && ok; ++m) {
          const io::SampleStatus s = st[m * N + r];
          ok = io::flown_to_end(s) && std::isfinite(value(m, r));
        }
        if (!ok) continue;
        fA.push_back(value(0, r));
        fB.push_back(value(1, r));
        for (std::size_t i = 0; i < d; ++i) fAB[i].push_back(value(i + 2, r));
      }
      const std::size_t n = fA.size();
      out[prefix + "rows_used"][g] = static_cast<double>(n);
      if (n < 2) continue;
      std::vector<double> both = fA;
      both.insert(both.end(), fB.begin(), fB.end());
      out[prefix + "std"][g] = standard_deviation(both);
      const SobolIndices est = sobol_indices(fA, fB, fAB);
      std::vector<std::vector<double>> boot_first(d), boot_total(d);
      std::vector<double> bA(n), bB(n);
      std::vector<std::vector<double>> bAB(d, std::vector<double>(n));
      for (std::size_t b = 0; b < B; ++b) {
        for (std::size_t j = 0; j < n; ++j) {
          const std::size_t pick = static_cast<std::size_t>(rs.bits(g, b, j)[0] % n);
          bA[j] = fA[pick];
          bB[j] = fB[pick];
          for (std::size_t i = 0; i < d; ++i) bAB[i][j] = fAB[i][pick];
        }
        const SobolIndices bs = sobol_indices(bA, bB, bAB);
        for (std::size_t i = 0; i < d; ++i) {
          boot_first[i].push_back(bs.first[i]);
          boot_total[i].push_back(bs.total[i]);
        }
      }
      for (std::size_t i = 0; i < d; ++i) {
        const std::size_t at = g * d + i;
        out[prefix + "first_order"][at] = est.first[i];
        out[prefix + "total_order"][at] = est.total[i];
        out[prefix + "first_order_ci_low"][at] = percentile(boot_first[i], 0.025);
        out[prefix + "first_order_ci_high"][at] = percentile(boot_first[i], 0.975);
        out[prefix + "total_order_ci_low"][at] = percentile(boot_total[i], 0.025);
        out[prefix + "total_order_ci_high"][at] = percentile(boot_total[i], 0.975);
      }
    }
  }
  return out;
}

SensitivityContents read_sensitivity(const std::filesystem::path& path) {
  io::AnalysisGroupContents g = io::read_analysis_group(path, kGroup, kInputScale);
  return {std::move(g.labels), std::move(g.subgroups), std::move(g.values)};
}

}  // namespace perilune::campaigns
