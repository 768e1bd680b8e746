#include "models/lunar_environment.hpp"

#include <stdexcept>

namespace perilune::models {

LunarEnvironment::LunarEnvironment(const EphemerisSource& eph, OrientationModel orientation,
                                   const De405Ephemeris* librations, double t_begin, double t_end)
    : orientation_(orientation), ephemeris_name_(eph.name()) {
  if (orientation == OrientationModel::kDe405 && librations == nullptr) {
    throw std::invalid_argument("orientation 'de405' needs the DE405 ephemeris file");
  }
  auto f = [&](double t) {
    Eigen::Matrix<double, 12, 1> v;
    v.segment<3>(0) = eph.earth_from_moon_km(t);
    v.segment<3>(3) = eph.sun_from_moon_km(t);
    v.segment<3>(6) = earth_pole_of_date(t);
    v.segment<3>(9) = orientation == OrientationModel::kIau2009 ? iau2009_moon_angles(t)
                                                                : librations->librations(t);
    return v;
  };
  table_ = engine::SegmentedChebyshev<12>(f, t_begin, std::max(t_end, t_begin + 1.0),
                                          kSegmentSeconds, kCoefficients);
}

Mat3 LunarEnvironment::rotation_from_angles(const Vec3& a) const {
  return orientation_ == OrientationModel::kIau2009 ? icrf_to_body_iau2009_from_angles(a)
                                                    : icrf_to_body_from_librations(a);
}

EnvironmentState LunarEnvironment::at(double t) const {
  const auto v = table_(t);
  EnvironmentState s;
  s.earth_km = v.segment<3>(0);
  s.sun_km = v.segment<3>(3);
  s.earth_pole = v.segment<3>(6).normalized();
  s.icrf_to_body = rotation_from_angles(v.segment<3>(9));
  return s;
}

Mat3 LunarEnvironment::icrf_to_body(double t) const {
  return rotation_from_angles(table_(t).segment<3>(9));
}

}  // namespace perilune::models
