// Third-body accelerations and shadow geometry against hand-computed configurations.
#include <gtest/gtest.h>

#include <cmath>

#include "models/constants.hpp"
#include "models/shadow.hpp"
#include "models/third_body.hpp"

using namespace perilune::models;

// Spacecraft between Moon and Sun on the line: a = mu [1/(D-R)^2 - 1/D^2] towards the Sun.
TEST(ThirdBody, SunOnTheLineIsTidalDifference) {
  const double D = 1.496e8, R = 1800.0, mu = constants::kMuSun;
  const Vec3 a = third_body_point_mass(mu, Vec3(R, 0, 0), Vec3(D, 0, 0));
  const double expect = mu / ((D - R) * (D - R)) - mu / (D * D);
  EXPECT_NEAR(a.x(), expect, 1e-9 * expect);
  EXPECT_NEAR(a.y(), 0.0, 1e-20);
  // Perpendicular offset: tidal compression -mu R / D^3 (to first order in R/D).
  const Vec3 b = third_body_point_mass(mu, Vec3(0, R, 0), Vec3(D, 0, 0));
  EXPECT_NEAR(b.y(), -mu * R / (D * D * D), 1e-4 * mu * R / (D * D * D));
}

// Earth J2 field: at the pole g_r = -mu/d^2 + 3 J2 mu R^2/d^4; at the equator
// g_r = -mu/d^2 - 1.5 J2 mu R^2/d^4 (gradient of mu/r [1 - J2 (R/r)^2 P2(sin phi)]).
TEST(ThirdBody, EarthJ2FieldAtPoleAndEquator) {
  const double mu = constants::kMuEarth, J2 = constants::kJ2Earth, R = constants::kRadiusEarth, d = 384400.0;
  const Vec3 k(0, 0, 1);
  const Vec3 gp = oblate_field(mu, J2, R, k, Vec3(0, 0, d));
  EXPECT_NEAR(gp.z(), -mu / (d * d) + 3 * J2 * mu * R * R / (d * d * d * d), 1e-15);
  const Vec3 ge = oblate_field(mu, J2, R, k, Vec3(d, 0, 0));
  EXPECT_NEAR(ge.x(), -mu / (d * d) - 1.5 * J2 * mu * R * R / (d * d * d * d), 1e-15);
  EXPECT_NEAR(ge.z(), 0.0, 1e-20);
  // Direct minus indirect vanishes at the Moon's centre.
  EXPECT_LT(third_body_oblate(mu, J2, R, k, Vec3::Zero(), Vec3(d, 1000, 500)).norm(), 1e-20);
}

TEST(Shadow, CylindricalFunctionSignsAndConicalLimits) {
  const Vec3 sun(1.496e8, 0, 0);
  const double R = constants::kRadiusMoon;
  EXPECT_LT(cylindrical_shadow_function(Vec3(-1800, 0, 0), sun, R), 0.0);   // behind the Moon
  EXPECT_GT(cylindrical_shadow_function(Vec3(1800, 0, 0), sun, R), 0.0);    // day side
  EXPECT_GT(cylindrical_shadow_function(Vec3(-1800, 1750, 0), sun, R), 0.0);  // outside the cylinder
  const auto umbra = conical_geometry(Vec3(-1800, 0, 0), sun, R, constants::kRadiusSun);
  EXPECT_DOUBLE_EQ(conical_lit_fraction(umbra), 0.0);
  const auto lit = conical_geometry(Vec3(1800, 0, 0), sun, R, constants::kRadiusSun);
  EXPECT_DOUBLE_EQ(conical_lit_fraction(lit), 1.0);
  // Sun's disc centre exactly on the Moon's limb: a nearly straight limb (a_moon >> a_sun)
  // hides half of it; the limb's curvature changes that by well under 1%.
  const ConicalGeometry half{0.00465, 1.3, 1.3};
  EXPECT_NEAR(conical_lit_fraction(half), 0.5, 0.01);
}
