#pragma once
// Reductions of a campaign's rows (/statistics), and the estimators behind them, with their
// uncertainty so a user can tell whether enough samples were run:
//   - mean with a normal-theory 95% interval (mean +- 1.96 s / sqrt(n));
//   - quantiles (type 7, linear interpolation) with the distribution-free 95% interval from
//     order statistics (ranks n q -+ 1.96 sqrt(n q (1 - q)), Conover 1999, sec. 3.2);
//   - proportions with the Wilson score interval (Wilson 1927) and the exact Clopper-Pearson
//     interval (Clopper & Pearson 1934: the alpha/2 and 1 - alpha/2 quantiles of Beta(k, n - k + 1)
//     and Beta(k + 1, n - k), Boost.Math's ibeta_inv; k = 0 of n = 200 gives [0, 0.018275]);
//   - the Kaplan-Meier survival curve of lifetime (impact = event, max_duration = censored)
//     with Greenwood's variance (95% pointwise band, clipped to [0, 1]).
#include <map>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/mission_kind.hpp"
#include "campaigns/row_source.hpp"
#include "io/results_file.hpp"

namespace perilune::campaigns {

struct Interval {
  double estimate, low, high;
};

// The kind's reductions plus the campaign's [events], each a proportion.
StatisticsSpec statistics_of(const Campaign& c);

Interval mean_interval(const std::vector<double>& x);
// Type-7 quantile (linear interpolation) of sorted values; NaN when empty.
double quantile_sorted(const std::vector<double>& sorted, double q);
// The /statistics scale name of each grid axis (dots as underscores), outermost first.
std::vector<std::string> grid_scale_names(const Campaign& c);
double standard_deviation(const std::vector<double>& x);
Interval quantile_interval(std::vector<double> x, double q);
Interval quantile_interval_sorted(const std::vector<double>& sorted, double q);
Interval wilson_interval(std::size_t successes, std::size_t n);
Interval clopper_pearson_interval(std::size_t successes, std::size_t n);

struct SurvivalCurve {
  std::vector<double> survival, low, high;  // on the given time grid
};
// times: lifetimes; event[k]: true if sample k impacted (false: censored at times[k]).
SurvivalCurve kaplan_meier(const std::vector<double>& times, const std::vector<bool>& event,
                           const std::vector<double>& grid);
// The first grid time at which the curve is at or below one half (NaN: it never is).
double survival_median(const SurvivalCurve& s, const std::vector<double>& grid);

// Datasets and scales /statistics will hold (known before the run, as SWMR requires), from
// the kind's StatisticsSpec: per grid point each metric column (and with dispersions its
// std, quantiles and intervals), each proportion (with Wilson intervals), and the survival
// curve of the survival column (split by the group key when it takes several values).
void plan_statistics(const Campaign& c, io::ResultsLayout& layout);
// Their values from the final rows (indexed by sample; pending or failed rows are skipped),
// read from `src` in blocks of grid points (campaigns/row_source.hpp). Memory: one block of
// at most `block` samples, or the samples of one grid point when it has more (its
// quantiles are exact: the values are sorted), plus 9 bytes per base sample for the
// Kaplan-Meier curve.
std::map<std::string, std::vector<double>> compute_statistics(const Campaign& c, const io::ResultSchema& schema,
                                                              const RowSource& src, std::size_t block = kRowBlock);
// The same from rows in memory (merge, tests).
std::map<std::string, std::vector<double>> compute_statistics(const Campaign& c, const io::ResultSchema& schema,
                                                              const std::vector<io::SampleRow>& rows);

}  // namespace perilune::campaigns
