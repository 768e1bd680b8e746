// The tuning horizon rule (kinds/lunar/tuning_horizon.hpp) against the model it stands for:
// the nodal cycle relative to the rotating Moon, checked analytically at the pole and against
// periodograms of uncontrolled flights, where the inclination's strongest line must sit at the
// rule's period (order-1 terms, low inclination) or half of it (order-2 terms).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "io/gravity_readers.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/tuning_horizon.hpp"
#include "process_support.hpp"
#include "test_support.hpp"

using namespace perilune;

namespace {

constexpr double kDeg = M_PI / 180.0;

// Period [days] of the strongest line of y (sampled every dt days) between p_lo and p_hi days:
// a Hann-windowed discrete Fourier sum over a fine period grid, after removing a quadratic
// trend (the secular drift would otherwise leak into the long periods).
double strongest_period(std::vector<double> y, double dt, double p_lo, double p_hi) {
  const std::size_t n = y.size();
  // Least-squares quadratic through the samples (normal equations on t scaled to [-1, 1]).
  double S[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 2.0 * static_cast<double>(k) / static_cast<double>(n - 1) - 1.0;
    double tp = 1.0;
    for (int j = 0; j < 5; ++j, tp *= t) S[j] += tp;
    b[0] += y[k], b[1] += y[k] * t, b[2] += y[k] * t * t;
  }
  Eigen::Matrix3d A;
  A << S[0], S[1], S[2], S[1], S[2], S[3], S[2], S[3], S[4];
  const Eigen::Vector3d c = A.ldlt().solve(Eigen::Vector3d(b[0], b[1], b[2]));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 2.0 * static_cast<double>(k) / static_cast<double>(n - 1) - 1.0;
    y[k] -= c[0] + c[1] * t + c[2] * t * t;
    y[k] *= 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n - 1));
  }
  double best_p = 0.0, best_power = -1.0;
  for (double p = p_lo; p <= p_hi; p += 0.005) {
    std::complex<double> sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) sum += y[k] * std::polar(1.0, -2.0 * M_PI * dt * static_cast<double>(k) / p);
    if (std::norm(sum) > best_power) best_power = std::norm(sum), best_p = p;
  }
  return best_p;
}

}  // namespace

TEST(TuningHorizon, NodalCycleFormula) {
  const models::GravityField f = io::load_gravity_model("LP165P", io::DataPath());
  // Polar: the node does not move, the cycle is the Moon's sidereal rotation.
  EXPECT_NEAR(lunar::nodal_cycle_days(f, 1788.0, 0.0005, 90.0 * kDeg), 360.0 / 13.17635815, 1e-9);
  // Prograde: the node regresses, so the plane meets the field's order-1 pattern sooner.
  // dOmega/dt at a = 1788 km, i = 3 deg: -(3/2) n J2 (R/a)^2 cos i = -1.31 deg/day.
  const double p3 = lunar::nodal_cycle_days(f, 1788.0, 0.0005, 3.0 * kDeg);
  EXPECT_NEAR(p3, 360.0 / (13.17635815 + 1.31), 0.02);
  // Retrograde: it advances, the other way round.
  EXPECT_GT(lunar::nodal_cycle_days(f, 1788.0, 0.0005, 150.0 * kDeg), 360.0 / 13.17635815);
}

TEST(TuningHorizon, AutoHorizonIsTheDefaultRule) {
  const char* text = R"([campaign]
name = "horizon-auto"
seed = 3
max_days = 1.0
[orbit]
a_km = 1788.0
e = 0.0005
i_deg = 3.0
raan_deg = 240.0
[gravity]
degree = 4
[control]
law = "liu2022"
weights = "optimize"
[tuning]
budget = 4
)";
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(text, "auto.toml");
  ASSERT_TRUE(c.settings().tuning.horizon_auto);
  const lunar::LunarModels m(c, io::DataPath());
  const lunar::LunarInputs s = lunar::lunar_inputs(c.base);
  const double rule = std::ceil(1.2 * lunar::nodal_cycle_days(m.field(), s.a_km, s.e, s.i_deg * kDeg));
  EXPECT_EQ(lunar::tuning_horizon_days(m, s), rule);
  EXPECT_EQ(rule, 30.0);  // 1.2 x 24.9 days
  // A number overrides the rule; anything else is refused with the key and what is valid.
  std::string fixed = text;
  fixed += "horizon_days = 12.5\n";
  const lunar::LunarCampaign cf = lunar::parse_lunar_campaign(fixed, "fixed.toml");
  const lunar::LunarModels mf(cf, io::DataPath());
  EXPECT_EQ(lunar::tuning_horizon_days(mf, s), 12.5);
  std::string bad = text;
  bad += "horizon_days = \"long\"\n";
  try {
    (void)kinds::parse_campaign(bad, "bad.toml");
    FAIL() << "accepted horizon_days = \"long\"";
  } catch (const campaigns::CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("tuning.horizon_days"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"auto\""), std::string::npos) << e.what();
  }
}

// Uncontrolled LP165P 8x8 + Earth + Sun at 100 km, 150 days (the order-1 terms C31, S31, ...
// are in; i = 27 and 89 deg survive the whole span, 3 deg 76 days: three order-1 cycles).
// Measured peaks: 24.83 d (rule 25.07) at 3 deg; 12.64 (12.64) at 27 deg; 13.64 (13.64) at 89.
TEST(TuningHorizon, RuleMatchesTheInclinationCycleOfTheModel) {
  const auto dir = perilune::testing::temp_dir("tuning-horizon-cycle");
  std::ofstream(dir / "c.toml") << R"([campaign]
name = "nodal-cycle"
seed = 1
max_days = 150.0
[epoch]
utc = "2030-01-01T00:00:00"
[orbit]
a_km = 1838.0
e = 0.0005
i_deg = 3.0
raan_deg = 240.0
[gravity]
degree = 8
order = 8
[perturbations]
earth = true
sun = true
[control]
law = "none"
[output]
trajectory_step_min = 60.0
trajectory = ["i_deg"]
[grid]
"orbit.i_deg" = [3.0, 27.0, 89.0]
)";
  ASSERT_EQ(perilune::testing::run_perilune({"run", dir / "c.toml", "--out", dir / "r.h5", "--progress", "none"}).exit_status, 0);
  const auto f = perilune::testing::read_file(dir / "r.h5");
  const models::GravityField field = io::load_gravity_model("LP165P", io::DataPath());
  const double inclinations[] = {3.0, 27.0, 89.0};
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<double> y;
    for (float v : f.contents.rows.at(k).trajectory.at(0))
      if (std::isfinite(v)) y.push_back(v);
    ASSERT_GT(y.size(), 24u * 70u) << "i = " << inclinations[k] << " deg impacted early";
    const double P = lunar::nodal_cycle_days(field, 1838.0, 0.0005, inclinations[k] * kDeg);
    if (k == 0) {
      // Low inclination: the order-1 line dominates. 2 %: the trend removal and the window
      // shift a line of three cycles by about 1 %.
      EXPECT_NEAR(strongest_period(y, 1.0 / 24.0, 8.0, 40.0), P, 0.02 * P);
    } else {
      EXPECT_NEAR(strongest_period(y, 1.0 / 24.0, 8.0, 40.0), P / 2.0, 0.01 * P / 2.0) << "i = " << inclinations[k];
    }
  }
}
