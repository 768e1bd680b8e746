// Dispersed inputs: the distributions' inverse CDFs against Boost.Math's distributions, their
// sample moments with every sampler, invalid initial states refused with their reason, orbits
// by altitude, "did you mean", the validate warning's probability, Clopper-Pearson against
// published values.
#include <gtest/gtest.h>

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/rayleigh.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/dispersion_risk.hpp"
#include "campaigns/statistics.hpp"
#include "kinds/registry.hpp"
#include "models/constants.hpp"
#include "test_support.hpp"

using namespace perilune::campaigns;
using perilune::kinds::parse_campaign;

namespace {

std::string error_of(const std::string& text) { return perilune::testing::campaign_error_of(text); }

DispersionSpec spec_of(const std::string& key, const std::string& dist) {
  const Campaign c = parse_campaign("[dispersion]\nsamples_per_point = 2\n\"" + key + "\" = " + dist + "\n", "d.toml");
  return c.dispersion.keys.at(0);
}

const std::vector<double> kUnits = {1e-12, 1e-6, 0.001, 0.025, 0.1, 0.3, 0.5, 0.7, 0.9, 0.975, 0.999, 1 - 1e-6, 1 - 1e-12};

}  // namespace

// Each quantile against Boost.Math's distribution of the same law (relative 1e-12: both are
// the same closed forms or inversions at double precision; the truncated normal's F^-1 is
// checked by its CDF, F(F^-1(u)) = u, to 1e-9 absolute since its tails are inverted through
// the complement).
TEST(Distributions, InverseCdfsAgainstBoostMath) {
  const DispersionSpec ln = spec_of("spacecraft.isp_s", "{ lognormal = { median = 1000.0, sigma_ln = 0.05 } }");
  const boost::math::lognormal lognormal(std::log(1000.0), 0.05);
  const DispersionSpec ray = spec_of("orbit.e", "{ rayleigh = 0.002 }");
  const boost::math::rayleigh rayleigh(0.002);
  const DispersionSpec tn = spec_of("orbit.a_km", "{ truncated_normal = { sigma = 40.0, min = 1740.0 } }");
  const boost::math::normal normal(1788.0, 40.0);
  const double below = boost::math::cdf(normal, 1740.0);
  for (double u : kUnits) {
    EXPECT_NEAR(DispersionSet::value(ln, u, 0.0), boost::math::quantile(lognormal, u), 1e-12 * boost::math::quantile(lognormal, u)) << u;
    EXPECT_NEAR(DispersionSet::value(ray, u, 0.0), boost::math::quantile(rayleigh, u), 1e-12 * boost::math::quantile(rayleigh, u)) << u;
    const double x = DispersionSet::value(tn, u, 1788.0);
    EXPECT_GE(x, 1740.0);
    EXPECT_NEAR((boost::math::cdf(normal, x) - below) / (1.0 - below), u, 1e-9) << u;
    EXPECT_NEAR(DispersionSet::cdf(tn, 1788.0, x), u, 1e-9) << u;
  }
  // A bound 30 sigma above the mean: every draw stays inside it, monotone in u.
  const DispersionSpec far = spec_of("orbit.a_km", "{ truncated_normal = { sigma = 1.0, min = 1818.0 } }");
  double last = 0.0;
  for (double u : kUnits) {
    const double x = DispersionSet::value(far, u, 1788.0);
    EXPECT_GE(x, 1818.0);
    EXPECT_LT(x, 1819.0);  // the tail decays as exp(-30 (x - 1818)): u = 1 - 1e-12 is 0.92 sigma in
    EXPECT_GE(x, last);
    last = x;
  }
  // Lognormal without a median: the nominal value is the median.
  const DispersionSpec ln0 = spec_of("spacecraft.isp_s", "{ lognormal = { sigma_ln = 0.05 } }");
  EXPECT_DOUBLE_EQ(DispersionSet::value(ln0, 0.5, 1200.0), 1200.0);
  // Discrete: the cumulative weights split the unit interval.
  const DispersionSpec dd = spec_of("spacecraft.thrust_mN", "{ discrete = { values = [10.0, 20.0, 30.0], weights = [1.0, 2.0, 1.0] } }");
  EXPECT_EQ(DispersionSet::value(dd, 0.2499, 0.0), 10.0);
  EXPECT_EQ(DispersionSet::value(dd, 0.2501, 0.0), 20.0);
  EXPECT_EQ(DispersionSet::value(dd, 0.7501, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(DispersionSet::cdf(dd, 0.0, 20.0), 0.75);
}

// 10^5 draws with each sampler: mean and standard deviation within 3 standard errors of the
// distribution's (the standard error of the mean sigma / sqrt(N), of the standard deviation
// sigma / sqrt(2 (N - 1)) for a normal-like law; lhs and sobol are more accurate than iid draws,
// so the bound is conservative for them).
TEST(Distributions, SampleMomentsWithEverySampler) {
  const char* dists[] = {"{ truncated_normal = { sigma = 40.0, min = 1740.0, max = 1830.0 } }",
                         "{ lognormal = { median = 1790.0, sigma_ln = 0.01 } }", "{ rayleigh = 20.0 }",
                         "{ discrete = { values = [1760.0, 1790.0, 1800.0], weights = [0.2, 0.5, 0.3] } }"};
  const std::size_t N = 100000;
  for (const char* sampler : {"random", "lhs", "sobol"}) {
    for (const char* dist : dists) {
      const Campaign c = parse_campaign(std::string("[campaign]\nseed = 11\n[dispersion]\nsamples_per_point = 100000\nsampler = \"") + sampler +
                                            "\"\n\"orbit.a_km\" = " + dist + "\n",
                                        "m.toml");
      const DispersionSpec& d = c.dispersion.keys[0];
      double sum = 0.0, sum2 = 0.0;
      for (std::size_t k = 0; k < N; ++k) {
        const double x = c.dispersed[k];  // the one dispersed key's draw of sample k
        sum += x;
        sum2 += x * x;
      }
      const double mean = sum / N, sd = std::sqrt((sum2 - N * mean * mean) / (N - 1));
      const double mu = DispersionSet::mean(d, 1788.0), sigma = DispersionSet::standard_deviation(d, 1788.0);
      EXPECT_NEAR(mean, mu, 3 * sigma / std::sqrt(N)) << sampler << " " << dist;
      // The discrete law's fourth moment is not a normal's: its own standard error of s.
      EXPECT_NEAR(sd, sigma, 4 * sigma / std::sqrt(2.0 * (N - 1))) << sampler << " " << dist;
    }
  }
}

TEST(Distributions, RecordedAsGivenAndRefusedWhenMalformed) {
  EXPECT_EQ(spec_of("orbit.a_km", "{ truncated_normal = { sigma = 40.0, min = 1740.0 } }").text,
            "{ truncated_normal = { sigma = 40.0, min = 1740.0 } }");
  EXPECT_NE(error_of("[dispersion]\n\"orbit.a_km\" = { truncated_normal = { sigma = 1.0, min = 5.0, max = 4.0 } }\n").find("min < max"),
            std::string::npos);
  EXPECT_NE(error_of("[dispersion]\n\"orbit.a_km\" = { lognormal = { median = -1.0, sigma_ln = 0.1 } }\n").find("median"), std::string::npos);
  EXPECT_NE(error_of("[dispersion]\n\"orbit.a_km\" = { discrete = { values = [1.0, 2.0], weights = [1.0] } }\n").find("2 weights"),
            std::string::npos);
  const std::string typo = error_of("[dispersion]\n\"orbit.a_km\" = { normall = 1.0 }\n");
  EXPECT_NE(typo.find("did you mean 'normal'"), std::string::npos) << typo;
}

TEST(DidYouMean, UnknownKeysNameTheClosest) {
  const std::string e1 = error_of("[orbit]\ni_dge = 3.0\n");
  EXPECT_NE(e1.find("did you mean 'i_deg'"), std::string::npos) << e1;
  const std::string e2 = error_of("[dispersion]\n\"orbit.i_dge\" = { normal = 1.0 }\n");
  EXPECT_NE(e2.find("'orbit.i_deg'"), std::string::npos) << e2;
  EXPECT_EQ(e2.find("spacecraft.thrust_mN"), std::string::npos) << e2;  // the closest, not all keys
  const std::string e3 = error_of("[grid]\n\"orbit.raan_dge\" = [0.0]\n");
  EXPECT_NE(e3.find("'orbit.raan_deg'"), std::string::npos) << e3;
}

// Samples drawn under the surface fail with the key and the drawn value; above it they fly.
TEST(InvalidStart, DrawsBelowTheSurfaceAreRefusedWithTheirOrigin) {
  const std::string base = "[campaign]\nseed = 0\n[orbit]\na_km = 1768.0\ne = 0.001\ni_deg = 90.0\n[dispersion]\nsamples_per_point = 200\n";
  const Campaign c = parse_campaign(base + "\"orbit.a_km\" = { normal = 40.0 }\n", "t.toml");
  const double R = perilune::models::constants::kRadiusMoon;
  std::size_t refused = 0;
  for (std::size_t k = 0; k < c.sample_count(); ++k) {
    const Scenario s = c.sample(k);
    const std::string why = invalid_sample(c, s);
    const double a = c.value(s, "orbit.a_km");
    if (a * (1 - 0.001) <= R) {
      ++refused;
      EXPECT_NE(why.find("the dispersion of orbit.a_km drew"), std::string::npos) << why;
      EXPECT_NE(why.find("initial altitude -"), std::string::npos) << why;
      EXPECT_NE(why.find("1738.0 km surface"), std::string::npos) << why;
    } else {
      EXPECT_EQ(why, "") << a;
    }
  }
  EXPECT_GT(refused, 20u);  // P(a (1 - e) < R) = 23 %
  const Campaign t = parse_campaign(base + "\"orbit.a_km\" = { truncated_normal = { sigma = 40.0, min = 1740.0 } }\n", "t.toml");
  for (std::size_t k = 0; k < t.sample_count(); ++k) EXPECT_EQ(invalid_sample(t, t.sample(k)), "");
  // A negative eccentricity: the key, the value and the way out.
  const Campaign e = parse_campaign(base + "\"orbit.e\" = { normal = 0.002 }\n", "e.toml");
  std::size_t negative = 0;
  for (std::size_t k = 0; k < e.sample_count(); ++k) {
    const Scenario s = e.sample(k);
    if (e.value(s, "orbit.e") >= 0) continue;
    ++negative;
    const std::string why = invalid_sample(e, s);
    EXPECT_NE(why.find("the dispersion of orbit.e drew"), std::string::npos) << why;
    EXPECT_NE(why.find("rayleigh"), std::string::npos) << why;
  }
  EXPECT_GT(negative, 50u);
  // A periapsis below the surface with the spacecraft above it is an orbit: it flies.
  const Campaign apo = parse_campaign("[orbit]\na_km = 1760.0\ne = 0.02\nmean_anomaly_deg = 180.0\n", "p.toml");
  EXPECT_EQ(invalid_sample(apo, apo.sample(0)), "");
  EXPECT_NE(error_of("[orbit]\na_km = 1760.0\ne = 0.02\nmean_anomaly_deg = 0.0\n").find("initial altitude"), std::string::npos);
}

TEST(InvalidStart, ValidateWarnsWithTheProbability) {
  const Campaign c = parse_campaign(
      "[orbit]\na_km = 1768.0\ni_deg = 90.0\n[dispersion]\nsamples_per_point = 200\n\"orbit.a_km\" = { normal = 40.0 }\n\"orbit.i_deg\" = { normal = 0.5 }\n",
      "w.toml");
  const std::vector<DispersionRisk> risks = dispersion_risks(c);
  ASSERT_EQ(risks.size(), 1u);  // i_deg = 90 +- 0.5 stays in [0, 180]
  EXPECT_NEAR(risks[0].p_below, 0.2266, 1e-4);  // Phi(-30 / 40)
  EXPECT_NE(risks[0].message.find("orbit.a_km ~ normal(1768, 40): P(orbit.a_km <= 1738 km) = 22.7 %"), std::string::npos)
      << risks[0].message;
  EXPECT_NE(risks[0].message.find("truncated_normal"), std::string::npos);
}

TEST(OrbitByAltitude, AltitudesGiveAAndE) {
  const double R = perilune::models::constants::kRadiusMoon;
  const Campaign c = parse_campaign("[orbit]\naltitude_km = 30.0\n", "h.toml");
  EXPECT_DOUBLE_EQ(c.value(c.sample(0), "orbit.a_km"), R + 30.0);
  EXPECT_EQ(c.value(c.sample(0), "orbit.e"), 0.0);
  const Campaign p = parse_campaign("[orbit]\nperiapsis_altitude_km = 20.0\napoapsis_altitude_km = 60.0\n", "p.toml");
  EXPECT_DOUBLE_EQ(p.value(p.sample(0), "orbit.a_km"), R + 40.0);
  EXPECT_DOUBLE_EQ(p.value(p.sample(0), "orbit.e"), 40.0 / (2 * (R + 40.0)));
  // A grid and a dispersion over the altitude move a.
  const Campaign g = parse_campaign("[grid]\n\"orbit.altitude_km\" = [20.0, 50.0]\n[dispersion]\nsamples_per_point = 3\n"
                                    "\"orbit.altitude_km\" = { normal = 1.0 }\n",
                                    "g.toml");
  for (std::size_t k = 0; k < g.sample_count(); ++k)
    EXPECT_DOUBLE_EQ(g.value(g.sample(k), "orbit.a_km"), R + g.value(g.sample(k), "orbit.altitude_km"));
  const std::string both = error_of("[orbit]\na_km = 1790.0\naltitude_km = 30.0\n");
  EXPECT_NE(both.find("orbit.a_km"), std::string::npos) << both;
  EXPECT_NE(both.find("orbit.altitude_km"), std::string::npos) << both;
  EXPECT_NE(error_of("[orbit]\naltitude_km = 30.0\nperiapsis_altitude_km = 20.0\napoapsis_altitude_km = 40.0\n").find("both give the orbit"),
            std::string::npos);
  EXPECT_NE(error_of("[orbit]\nperiapsis_altitude_km = 20.0\n").find("together"), std::string::npos);
}

// Clopper-Pearson: exact binomial bounds (k = 0 of 200: 1 - 0.025^(1/200) = 0.018275;
// k = 5 of 20: [0.0866, 0.4910], Clopper & Pearson's tables as quoted by Brown, Cai & DasGupta 2001).
TEST(Statistics, ClopperPearsonAgainstPublishedValues) {
  const Interval z = clopper_pearson_interval(0, 200);
  EXPECT_EQ(z.low, 0.0);
  EXPECT_NEAR(z.high, 1.0 - std::pow(0.025, 1.0 / 200.0), 1e-12);
  EXPECT_NEAR(z.high, 0.018275, 5e-7);
  const Interval all = clopper_pearson_interval(200, 200);
  EXPECT_NEAR(all.low, std::pow(0.025, 1.0 / 200.0), 1e-12);
  EXPECT_EQ(all.high, 1.0);
  const Interval f = clopper_pearson_interval(5, 20);
  EXPECT_NEAR(f.low, 0.0866, 5e-5);
  EXPECT_NEAR(f.high, 0.4910, 5e-5);
  // Wilson, k = 200 of 200: [0.981, 1].
  EXPECT_NEAR(wilson_interval(200, 200).low, 0.9812, 1e-4);
}
