#include "models/lunar_orientation.hpp"

#include <algorithm>
#include <cmath>

#include "models/constants.hpp"

namespace perilune::models {

using constants::kDeg;

Mat3 rot1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << 1, 0, 0, 0, c, s, 0, -s, c;
  return r;
}

Mat3 rot3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, s, 0, -s, c, 0, 0, 0, 1;
  return r;
}

Vec3 iau2009_moon_angles(double tdb_seconds) {
  const double d = tdb_seconds / 86400.0;
  const double T = d / 36525.0;
  const double E1 = (125.045 - 0.0529921 * d) * kDeg, E2 = (250.089 - 0.1059842 * d) * kDeg;
  const double E3 = (260.008 + 13.0120009 * d) * kDeg, E4 = (176.625 + 13.3407154 * d) * kDeg;
  const double E5 = (357.529 + 0.9856003 * d) * kDeg, E6 = (311.589 + 26.4057084 * d) * kDeg;
  const double E7 = (134.963 + 13.0649930 * d) * kDeg, E8 = (276.617 + 0.3287146 * d) * kDeg;
  const double E9 = (34.226 + 1.7484877 * d) * kDeg, E10 = (15.134 - 0.1589763 * d) * kDeg;
  const double E11 = (119.743 + 0.0036096 * d) * kDeg, E12 = (239.961 + 0.1643573 * d) * kDeg;
  const double E13 = (25.053 + 12.9590088 * d) * kDeg;
  using std::cos;
  using std::sin;
  const double alpha0 = 269.9949 + 0.0031 * T - 3.8787 * sin(E1) - 0.1204 * sin(E2) +
                        0.0700 * sin(E3) - 0.0172 * sin(E4) + 0.0072 * sin(E6) -
                        0.0052 * sin(E10) + 0.0043 * sin(E13);
  const double delta0 = 66.5392 + 0.0130 * T + 1.5419 * cos(E1) + 0.0239 * cos(E2) -
                        0.0278 * cos(E3) + 0.0068 * cos(E4) - 0.0029 * cos(E6) +
                        0.0009 * cos(E7) + 0.0008 * cos(E10) - 0.0009 * cos(E13);
  const double W = 38.3213 + kIau2009MoonRotationDegPerDay * d - 1.4e-12 * d * d + 3.5610 * sin(E1) +
                   0.1208 * sin(E2) - 0.0642 * sin(E3) + 0.0158 * sin(E4) + 0.0252 * sin(E5) -
                   0.0066 * sin(E6) - 0.0047 * sin(E7) - 0.0046 * sin(E8) + 0.0028 * sin(E9) +
                   0.0052 * sin(E10) + 0.0040 * sin(E11) + 0.0019 * sin(E12) -
                   0.0044 * sin(E13);
  return {alpha0 * kDeg, delta0 * kDeg, W * kDeg};
}

Mat3 icrf_to_body_iau2009_from_angles(const Vec3& adw) {
  return rot3(adw[2]) * rot1(90.0 * kDeg - adw[1]) * rot3(90.0 * kDeg + adw[0]);
}

Mat3 icrf_to_body_iau2009(double tdb_seconds) {
  return icrf_to_body_iau2009_from_angles(iau2009_moon_angles(tdb_seconds));
}

Mat3 icrf_to_body_from_librations(const Vec3& ptp) {
  return rot3(ptp[2]) * rot1(ptp[1]) * rot3(ptp[0]);
}

Mat3 equator_of_epoch_to_icrf(const Mat3& icrf_to_body) {
  const Vec3 pole = icrf_to_body.row(2).transpose();  // body z in ICRF
  Vec3 node = Vec3::UnitZ().cross(pole);
  node.normalize();
  const Vec3 y = pole.cross(node);
  Mat3 m;
  m.col(0) = node;
  m.col(1) = y;
  m.col(2) = pole;
  return m;
}

double rotation_angle_between(const Mat3& a, const Mat3& b) {
  const Mat3 d = b * a.transpose();
  const double c = std::clamp((d.trace() - 1.0) / 2.0, -1.0, 1.0);
  // acos is ill-conditioned near 0; use the antisymmetric part for small angles.
  const Vec3 w(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  return std::atan2(0.5 * w.norm(), c);
}

}  // namespace perilune::models
