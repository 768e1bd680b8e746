#pragma once
// [dispersion]: samples_per_point draws around every grid point.
//
// Distributions, each sampled through its inverse CDF x = F^-1(u) (Boost.Math's quantiles), so
// every sampler below works with every distribution:
//   { normal = sigma }                 nominal + sigma z
//   { normal_pct = p }                 nominal + (p / 100) nominal z
//   { uniform = [lo, hi] }             nominal + lo + (hi - lo) u  (offsets)
//   { truncated_normal = { sigma = S, min = LO, max = HI } }
//                                      normal(nominal, S) restricted to [LO, HI] (absolute
//                                      values, either bound optional): F^-1 of the renormalised
//                                      CDF, computed on the lower tail so bounds 30 sigma out
//                                      stay exact
//   { lognormal = { median = M, sigma_ln = S } }
//                                      M exp(S z), M > 0 (default: the nominal value)
//   { rayleigh = S }                   S sqrt(-2 ln(1 - u)): the magnitude of a two-dimensional
//                                      normal error of sigma S per component, the eccentricity
//                                      of an injection error about a circular orbit (the
//                                      nominal is not added; disperse the argument of periapsis
//                                      uniformly beside it)
//   { discrete = { values = [...], weights = [...] } }
//                                      values[j] with probability weights[j] / sum (equal
//                                      weights when absent): the first j whose cumulative
//                                      weight exceeds u
// where z = Phi^-1(u). Samplers produce one unit variate u in (0, 1) per (key, sample):
//   random - Philox stream of the key, counter (global sample index);
//   lhs    - Latin hypercube per grid point: stratum perm_key,point[j] from a Philox-driven
//            Fisher-Yates shuffle, u = (stratum + v) / N, v from the key's stream;
//   sobol  - Boost.Random's Sobol sequence; each key uses the Sobol dimension picked by its
//            name's hash, scrambled by a random digital shift (XOR) per (key, grid point).
// Every key's draws depend only on (seed, key name, sample index), never on other keys.
// With [statistics] sensitivity = "sobol" each grid point draws two such sets, A and B
// (campaigns/sensitivity.hpp).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "campaigns/valid_range.hpp"

namespace perilune::campaigns {

enum class Distribution { kNormal, kNormalPct, kUniform, kTruncatedNormal, kLognormal, kRayleigh, kDiscrete };
enum class Sampler { kRandom, kLhs, kSobol };

struct DispersionSpec {
  std::string key;  // dotted numeric key
  Distribution dist = Distribution::kNormal;
  // normal, truncated_normal: sigma; normal_pct: p; uniform: [a, b]; lognormal: sigma_ln, b
  // the median (NaN: the nominal value); rayleigh: S.
  double a = 0.0, b = 0.0;
  // truncated_normal: the bounds (infinite when absent).
  double min = -std::numeric_limits<double>::infinity(), max = std::numeric_limits<double>::infinity();
  std::vector<double> values, weights;  // discrete (weights normalised to sum 1)
  std::string text;  // the specification as the campaign file gave it (recorded in /inputs)
};

struct DispersionSet {
  std::size_t samples_per_point = 1;
  Sampler sampler = Sampler::kRandom;
  std::vector<DispersionSpec> keys;

  // Unit variates u[g * N + j] in (0, 1) of key k for every sample j < N of every grid
  // point g < n_points (N = samples_per_point). `matrix` 1 draws an independent second set
  // (the Saltelli design's B): the key's stream salted with "/saltelli_B", and with the
  // Sobol sampler the dimension 512 away from the key's own.
  std::vector<double> units(std::uint64_t seed, const DispersionSpec& k, std::size_t n_points, int matrix = 0) const;
  // The dispersed value for unit variate u around `nominal`.
  static double value(const DispersionSpec& k, double u, double nominal);
  // P(X <= x) of the dispersed value around `nominal`.
  static double cdf(const DispersionSpec& k, double nominal, double x);
  // The probability that a draw around `nominal` falls below / above / outside `range`.
  static double probability_below(const DispersionSpec& k, double nominal, const ValidRange& range);
  static double probability_above(const DispersionSpec& k, double nominal, const ValidRange& range);
  static double probability_outside(const DispersionSpec& k, double nominal, const ValidRange& range);
  // Mean and standard deviation of the dispersed value (for the moment tests and validate).
  static double mean(const DispersionSpec& k, double nominal);
  static double standard_deviation(const DispersionSpec& k, double nominal);
  // "normal(1768, 40)", "truncated_normal(1768, 40, [1740, inf])", ...: the distribution of
  // the value around `nominal`, for messages.
  static std::string describe(const DispersionSpec& k, double nominal);
};

}  // namespace perilune::campaigns
