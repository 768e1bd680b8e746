#include "kinds/cr3bp/moon_frame.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace perilune::cr3bp {

Eigen::Vector3d moon_frame_position(const Eigen::Vector3d& offset_km, double t_tu, const MoonFrameGeometry& g) {
  const Eigen::Vector3d c1(1, 0, 0), c2(0, 1, 0), c3(0, 0, 1);
  const double ci = std::cos(g.inclination_rad), si = std::sin(g.inclination_rad);
  const Eigen::Vector3d p1 = c1, p2 = ci * c2 + si * c3, p3 = -si * c2 + ci * c3;
  const double th = g.phase_rad + t_tu;
  const Eigen::Vector3d u = std::cos(th) * p1 + std::sin(th) * p2;
  const Eigen::Vector3d v = p3.cross(u);
  const Eigen::Vector3d e3 = -std::sin(g.obliquity_rad) * c2 + std::cos(g.obliquity_rad) * c3;
  const Eigen::Vector3d i1 = (u - u.dot(e3) * e3).normalized();
  const Eigen::Vector3d i2 = e3.cross(i1);
  const Eigen::Vector3d r = offset_km.x() * u + offset_km.y() * v + offset_km.z() * p3;
  return {r.dot(i1), r.dot(i2), r.dot(e3)};
}

}  // namespace perilune::cr3bp
