#include "campaigns/dispersion.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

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

namespace {

const boost::math::normal& standard_normal() {
  static const boost::math::normal n(0.0, 1.0);
  return n;
}
double Phi(double z) {
  if (z == -std::numeric_limits<double>::infinity()) return 0.0;
  if (z == std::numeric_limits<double>::infinity()) return 1.0;
  return boost::math::cdf(standard_normal(), z);
}
double phi(double z) { return std::isfinite(z) ? boost::math::pdf(standard_normal(), z) : 0.0; }
double Phi_inv(double u) { return boost::math::quantile(standard_normal(), u); }

// The standard normal restricted to [alpha, beta] at unit variate u, monotone in u. Lower
// bounds above the mean are mirrored onto the lower tail, where Phi keeps its relative
// precision, and the upper half of the probability range is inverted through the complement,
// so a bound 30 sigma out still gives draws inside it.
double truncated_standard_quantile(double alpha, double beta, double u) {
  if (alpha > 0.0) return -truncated_standard_quantile(-beta, -alpha, 1.0 - u);
  const double pa = Phi(alpha), pb = Phi(beta), mass = pb - pa;
  const double p = pa + u * mass;
  double z;
  if (p < 0.5) {
    z = p > 0.0 ? Phi_inv(p) : alpha;
  } else {
    const double q = Phi(-beta) + (1.0 - u) * mass;  // 1 - p without the cancellation
    z = q > 0.0 ? -Phi_inv(q) : beta;
  }
  return std::clamp(z, alpha, beta);
}

double sigma_of(const DispersionSpec& k, double nominal) {
  return k.dist == Distribution::kNormalPct ? std::abs(nominal) * k.a / 100.0 : k.a;
}
double median_of(const DispersionSpec& k, double nominal) { return std::isnan(k.b) ? nominal : k.b; }

// A distribution that puts all its mass on one value (sigma 0, an empty uniform range, ...).
bool is_point(const DispersionSpec& k, double nominal) {
  switch (k.dist) {
    case Distribution::kNormal:
    case Distribution::kNormalPct:
    case Distribution::kTruncatedNormal:
    case Distribution::kRayleigh: return sigma_of(k, nominal) == 0.0;
    case Distribution::kLognormal: return k.a == 0.0;
    case Distribution::kUniform: return k.a == k.b;
    case Distribution::kDiscrete: return false;
  }
  return false;
}

}  // namespace

double DispersionSet::value(const DispersionSpec& k, double u, double nominal) {
  switch (k.dist) {
    case Distribution::kNormal:
      return nominal + k.a * Phi_inv(u);
    case Distribution::kNormalPct:
      return nominal + nominal * k.a / 100.0 * Phi_inv(u);
    case Distribution::kUniform:
      return nominal + k.a + (k.b - k.a) * u;
    case Distribution::kTruncatedNormal: {
      if (k.a == 0.0) return std::clamp(nominal, k.min, k.max);
      const double z = truncated_standard_quantile((k.min - nominal) / k.a, (k.max - nominal) / k.a, u);
      return std::clamp(nominal + k.a * z, k.min, k.max);
    }
    case Distribution::kLognormal:
      return median_of(k, nominal) * std::exp(k.a * Phi_inv(u));
    case Distribution::kRayleigh:
      return k.a * std::sqrt(-2.0 * std::log1p(-u));
    case Distribution::kDiscrete: {
      double cumulative = 0.0;
      for (std::size_t j = 0; j + 1 < k.values.size(); ++j) {
        cumulative += k.weights[j];
        if (u < cumulative) return k.values[j];
      }
      return k.values.back();
    }
  }
  return nominal;
}

double DispersionSet::cdf(const DispersionSpec& k, double nominal, double x) {
  if (k.dist == Distribution::kDiscrete) {
    double p = 0.0;
    for (std::size_t j = 0; j < k.values.size(); ++j)
      if (k.values[j] <= x) p += k.weights[j];
    return std::min(p, 1.0);
  }
  if (is_point(k, nominal)) return x >= value(k, 0.5, nominal) ? 1.0 : 0.0;
  switch (k.dist) {
    case Distribution::kNormal:
    case Distribution::kNormalPct: return Phi((x - nominal) / sigma_of(k, nominal));
    case Distribution::kUniform: return std::clamp((x - nominal - k.a) / (k.b - k.a), 0.0, 1.0);
    case Distribution::kTruncatedNormal: {
      if (x < k.min) return 0.0;
      if (x >= k.max) return 1.0;
      const double alpha = (k.min - nominal) / k.a, beta = (k.max - nominal) / k.a;
      return std::clamp((Phi((x - nominal) / k.a) - Phi(alpha)) / (Phi(beta) - Phi(alpha)), 0.0, 1.0);
    }
    case Distribution::kLognormal: return x <= 0.0 ? 0.0 : Phi(std::log(x / median_of(k, nominal)) / k.a);
    case Distribution::kRayleigh: return x <= 0.0 ? 0.0 : -std::expm1(-x * x / (2.0 * k.a * k.a));
    case Distribution::kDiscrete: break;
  }
  return 0.0;
}

namespace {

// The probability of the values `outside` holds for: summed weights of a discrete law, all or
// nothing for a point, `continuous` (a CDF expression) otherwise.
template <class Outside>
double mass_outside(const DispersionSpec& k, double nominal, Outside outside, double continuous) {
  if (k.dist == Distribution::kDiscrete) {
    double p = 0.0;
    for (std::size_t j = 0; j < k.values.size(); ++j)
      if (outside(k.values[j])) p += k.weights[j];
    return std::min(p, 1.0);
  }
  if (is_point(k, nominal)) return outside(DispersionSet::value(k, 0.5, nominal)) ? 1.0 : 0.0;
  return continuous;  // a continuous distribution puts no mass on the range's end itself
}

}  // namespace

double DispersionSet::probability_below(const DispersionSpec& k, double nominal, const ValidRange& range) {
  if (!range.bounded_below()) return 0.0;
  return mass_outside(k, nominal, [&](double v) { return range.lo_open ? v <= range.lo : v < range.lo; }, cdf(k, nominal, range.lo));
}

double DispersionSet::probability_above(const DispersionSpec& k, double nominal, const ValidRange& range) {
  if (!range.bounded_above()) return 0.0;
  return mass_outside(k, nominal, [&](double v) { return range.hi_open ? v >= range.hi : v > range.hi; }, 1.0 - cdf(k, nominal, range.hi));
}

double DispersionSet::probability_outside(const DispersionSpec& k, double nominal, const ValidRange& range) {
  return std::clamp(probability_below(k, nominal, range) + probability_above(k, nominal, range), 0.0, 1.0);
}

double DispersionSet::mean(const DispersionSpec& k, double nominal) {
  switch (k.dist) {
    case Distribution::kNormal:
    case Distribution::kNormalPct: return nominal;
    case Distribution::kUniform: return nominal + 0.5 * (k.a + k.b);
    case Distribution::kTruncatedNormal: {
      if (k.a == 0.0) return std::clamp(nominal, k.min, k.max);
      const double alpha = (k.min - nominal) / k.a, beta = (k.max - nominal) / k.a;
      return nominal + k.a * (phi(alpha) - phi(beta)) / (Phi(beta) - Phi(alpha));
    }
    case Distribution::kLognormal: return median_of(k, nominal) * std::exp(0.5 * k.a * k.a);
    case Distribution::kRayleigh: return k.a * std::sqrt(M_PI / 2.0);
    case Distribution::kDiscrete: {
      double m = 0.0;
      for (std::size_t j = 0; j < k.values.size(); ++j) m += k.weights[j] * k.values[j];
      return m;
    }
  }
  return nominal;
}

double DispersionSet::standard_deviation(const DispersionSpec& k, double nominal) {
  switch (k.dist) {
    case Distribution::kNormal:
    case Distribution::kNormalPct: return sigma_of(k, nominal);
    case Distribution::kUniform: return (k.b - k.a) / std::sqrt(12.0);
    case Distribution::kTruncatedNormal: {
      if (k.a == 0.0) return 0.0;
      const double alpha = (k.min - nominal) / k.a, beta = (k.max - nominal) / k.a;
      const double Z = Phi(beta) - Phi(alpha);
      const double a_phi = std::isfinite(alpha) ? alpha * phi(alpha) : 0.0, b_phi = std::isfinite(beta) ? beta * phi(beta) : 0.0;
      const double shift = (phi(alpha) - phi(beta)) / Z;
      return k.a * std::sqrt(std::max(0.0, 1.0 + (a_phi - b_phi) / Z - shift * shift));
    }
    case Distribution::kLognormal:
      return median_of(k, nominal) * std::exp(0.5 * k.a * k.a) * std::sqrt(std::expm1(k.a * k.a));
    case Distribution::kRayleigh: return k.a * std::sqrt((4.0 - M_PI) / 2.0);
    case Distribution::kDiscrete: {
      const double m = mean(k, nominal);
      double v = 0.0;
      for (std::size_t j = 0; j < k.values.size(); ++j) v += k.weights[j] * (k.values[j] - m) * (k.values[j] - m);
      return std::sqrt(v);
    }
  }
  return 0.0;
}

std::string DispersionSet::describe(const DispersionSpec& k, double nominal) {
  const auto n = number_text;
  switch (k.dist) {
    case Distribution::kNormal:
    case Distribution::kNormalPct: return "normal(" + n(nominal) + ", " + n(sigma_of(k, nominal)) + ")";
    case Distribution::kUniform: return "uniform(" + n(nominal + k.a) + ", " + n(nominal + k.b) + ")";
    case Distribution::kTruncatedNormal:
      return "truncated_normal(" + n(nominal) + ", " + n(k.a) + ", [" + n(k.min) + ", " + n(k.max) + "])";
    case Distribution::kLognormal: return "lognormal(median " + n(median_of(k, nominal)) + ", sigma_ln " + n(k.a) + ")";
    case Distribution::kRayleigh: return "rayleigh(" + n(k.a) + ")";
    case Distribution::kDiscrete: {
      std::string s = "discrete(";
      for (std::size_t j = 0; j < k.values.size(); ++j) s += (j ? ", " : "") + n(k.values[j]) + ": " + n(k.weights[j]);
      return s + ")";
    }
  }
  return "";
}

}  // namespace perilune::campaigns
