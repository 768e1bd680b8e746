#pragma once
// Moon-fixed directions of a synodic (rotating-frame) position, for coverage
// (../shared/reference/coverage-visibility.md, section 2; De Leo & Pontani 2022, section 4.4).
//
// ECI c1 (vernal axis), c3 (Earth pole). The lunar spin axis is taken as the ecliptic pole
// e3 = -sin(eps) c2 + cos(eps) c3 (the study's reading). The synodic plane (the Moon's orbit)
// is inclined i to the Earth equator with its node on c1:
//   p1 = c1,  p2 = cos i c2 + sin i c3,  p3 = -sin i c2 + cos i c3.
// Earth->Moon direction u = cos th p1 + sin th p2, synodic y-axis v = p3 x u, th = th0 + t
// (t in TU: the synodic frame turns at 1 rad/TU). Moon frame: i3 = e3, i1 = u projected onto the
// plane normal to e3 (normalised; from the Earth towards the Moon, so longitude 0 is the far-side
// centre and + the Moon's direction of motion), i2 = i3 x i1. A synodic offset (xi, eta, zeta)
// from the Moon is r = xi u + eta v + zeta p3; its Moon-frame coordinates are (r.i1, r.i2, r.i3).
// The synodic plane is then tilted by d = i - eps to the lunar equator about a node line fixed in
// inertial space: a satellite at synodic longitude lam has latitude asin(sin d sin(th + lam)).
// Exact (rotations): the accuracy is that of the synodic positions.
#include <Eigen/Core>

namespace perilune::cr3bp {

struct MoonFrameGeometry {
  double inclination_rad = 23.4 * M_PI / 180.0;  // i: the Moon's orbit to the Earth equator
  double obliquity_rad = 23.4 * M_PI / 180.0;    // eps: the lunar spin axis from the Earth pole
  double phase_rad = M_PI;                        // th0 (choice of the reference: 180 deg)
};

// Moon-frame position (km) of the synodic offset from the Moon `offset_km` at t_tu.
Eigen::Vector3d moon_frame_position(const Eigen::Vector3d& offset_km, double t_tu, const MoonFrameGeometry& g);

}  // namespace perilune::cr3bp
