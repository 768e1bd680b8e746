#pragma once
// [dispersion]: samples_per_point draws around every grid point.
//
// Distributions (offsets added to the grid point's value, in the key's unit):
//   { normal = sigma }, { normal_pct = p } (sigma = p% of the value), { uniform = [lo, hi] }.
// Samplers produce one unit variate u in (0, 1) per (key, sample), mapped through the
// distribution's inverse CDF (Boost.Math's normal quantile for the normal ones):
//   random - Philox stream of the key, counter (global sample index);
//   lhs    - Latin hypercube per grid point: stratum perm_key,point[j] from a Philox-driven
//            Fisher-Yates shuffle, u = (stratum + v) / N, v from the key's stream;
//   sobol  - Boost.Random's Sobol sequence; each key uses the Sobol dimension picked by its
//            name's hash, scrambled by a random digital shift (XOR) per (key, grid point).
// Every key's draws depend only on (seed, key name, sample index), never on other keys.
// With [statistics] sensitivity = "sobol" each grid point draws two such sets, A and B
// (campaigns/sensitivity.hpp).
#include <cstdint>
#include <string>
#include <vector>

namespace perilune::campaigns {

enum class Distribution { kNormal, kNormalPct, kUniform };
enum class Sampler { kRandom, kLhs, kSobol };

struct DispersionSpec {
  std::string key;  // dotted numeric key
  Distribution dist = Distribution::kNormal;
  double a = 0.0, b = 0.0;  // sigma / pct / [lo, hi]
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
};

}  // namespace perilune::campaigns
