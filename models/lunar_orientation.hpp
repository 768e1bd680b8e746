#pragma once
// Orientation of the Moon: rotation from the ICRF to a Moon body-fixed frame.
//
// - IAU WGCCRE 2009 (Archinal et al. 2011, Table 2): R = R3(W) R1(90 - delta0) R3(90 + alpha0),
//   the approximate mean-Earth/polar-axis frame (series in ../shared/reference, section 6).
// - DE405 physical librations (Euler angles phi, theta, psi from the ephemeris): R = R3(psi)
//   R1(theta) R3(phi), the principal-axis (PA) frame LP165P is referenced to.
// The two differ by a nearly fixed rotation of about 100 arcseconds over 2025-2035
// (tests/frames_test.cpp).
//
// The "lunar equator of epoch" frame (where orbit elements are given): z along the lunar
// pole at the epoch, x along the ascending node of the lunar equator on the ICRF equator
// (the IAU "body equator and node of epoch" frame).
#include <Eigen/Dense>

namespace perilune::models {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Elementary rotations of the frame (passive): R1(a), R3(a) with angles in radians.
Mat3 rot1(double a);
Mat3 rot3(double a);

// IAU 2009 angles (radians) at TDB seconds since J2000: alpha0, delta0, W.
// The Moon's mean sidereal rotation rate in the IAU 2009 model: W's linear term, deg/day.
inline constexpr double kIau2009MoonRotationDegPerDay = 13.17635815;
Vec3 iau2009_moon_angles(double tdb_seconds);
Mat3 icrf_to_body_iau2009_from_angles(const Vec3& alpha_delta_w);
Mat3 icrf_to_body_iau2009(double tdb_seconds);

// DE405 libration Euler angles (phi, theta, psi), radians.
Mat3 icrf_to_body_from_librations(const Vec3& phi_theta_psi);

// Columns: x (node), y, z (pole) of the equator-of-epoch frame expressed in ICRF, built from
// an ICRF->body rotation at the epoch. Multiply equator-of-epoch vectors by it to get ICRF.
Mat3 equator_of_epoch_to_icrf(const Mat3& icrf_to_body_at_epoch);

// Angle (radians) of the rotation taking frame a to frame b (both ICRF->body).
double rotation_angle_between(const Mat3& a, const Mat3& b);

}  // namespace perilune::models
