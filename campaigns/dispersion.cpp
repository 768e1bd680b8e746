#include "campaigns/dispersion.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>

#include <numeric>

#include "engine/random_streams.hpp"

namespace perilune::campaigns {
namespace {

constexpr unsigned kSobolDimensions = 1024;

// Fisher-Yates permutation of 0..n-1 driven by the key's stream at counter (g, i, 1).
std::vector<std::size_t> lhs_permutation(const engine::RandomStream& rs, std::size_t g, std::size_t n) {
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (std::size_t i = n; i-- > 1;) {
    const std::size_t r = static_cast<std::size_t>(rs.bits(g, i, 1)[0] % (i + 1));
    std::swap(perm[i], perm[r]);
  }
  return perm;
}

// The first n points of Sobol dimension `dim` (0-based), as 64-bit digit words (Boost's
// `sobol` is sobol_engine<uint_least64_t, 64>).
std::vector<std::uint64_t> sobol_digits(unsigned dim, std::size_t n) {
  boost::random::sobol gen(dim + 1);
  // Boost starts at the sequence's second point; the first is the origin. Putting it back
  // makes the first 2^m points a complete (0, m, 1)-net, one point per stratum.
  std::vector<std::uint64_t> out(n, 0);
  for (std::size_t j = 1; j < n; ++j) {
    std::uint64_t x = 0;
    for (unsigned d = 0; d <= dim; ++d) {
      const std::uint64_t v = gen();
      if (d == dim) x = v;
    }
    out[j] = x;
  }
  return out;
}

}  // namespace

std::vector<double> DispersionSet::units(std::uint64_t seed, const DispersionSpec& k, std::size_t n_points, int matrix) const {
  const std::uint64_t id = engine::stream_id(matrix == 0 ? k.key : k.key + "/saltelli_B");
  const engine::RandomStream rs(seed, id);
  const std::size_t N = samples_per_point;
  std::vector<double> u(n_points * N);
  std::vector<std::uint64_t> digits;
  const std::uint64_t own_dim = engine::stream_id(k.key) % kSobolDimensions;
  const std::uint64_t dim = matrix == 0 ? own_dim : (own_dim + kSobolDimensions / 2) % kSobolDimensions;
  if (sampler == Sampler::kSobol) digits = sobol_digits(static_cast<unsigned>(dim), N);
  for (std::size_t g = 0; g < n_points; ++g) {
    std::vector<std::size_t> perm;
    if (sampler == Sampler::kLhs) perm = lhs_permutation(rs, g, N);
    const std::uint64_t shift = rs.bits(g, 0, 2)[0];
    for (std::size_t j = 0; j < N; ++j) {
      const std::uint64_t global = static_cast<std::uint64_t>(g) * N + j;
      double& x = u[g * N + j];
      switch (sampler) {
        case Sampler::kRandom: x = rs.uniform(global, 0, 0); break;
        case Sampler::kLhs: x = (static_cast<double>(perm[j]) + rs.uniform(global, 0, 0)) / static_cast<double>(N); break;
        case Sampler::kSobol: x = engine::RandomStream::to_unit(digits[j] ^ shift); break;
      }
    }
  }
  return u;
}

double DispersionSet::value(const DispersionSpec& k, double u, double nominal) {
  static const boost::math::normal standard(0.0, 1.0);
  switch (k.dist) {
    case Distribution::kNormal:
      return nominal + k.a * boost::math::quantile(standard, u);
    case Distribution::kNormalPct:
      return nominal + nominal * k.a / 100.0 * boost::math::quantile(standard, u);
    case Distribution::kUniform:
      return nominal + k.a + (k.b - k.a) * u;
  }
  return nominal;
}

}  // namespace perilune::campaigns
