#include "models/environment_interpolant.hpp"

#include <cmath>

namespace perilune::models {

EnvironmentInterpolant::Packed EnvironmentInterpolant::node(long k) const {
  const EnvironmentState s = env_->at(static_cast<double>(k) * kSpacing);
  Packed p;
  p.segment<3>(0) = s.earth_km;
  p.segment<3>(3) = s.sun_km;
  p.segment<3>(6) = s.earth_pole;
  p.segment<9>(9) = s.icrf_to_body.reshaped();
  return p;
}

EnvironmentState EnvironmentInterpolant::at(double t) {
  const double x = t / kSpacing;
  const long k = static_cast<long>(std::floor(x));
  const double u = x - static_cast<double>(k);
  if (k - 1 != first_) {
    if (k - 1 == first_ + 1) {  // the next interval: three nodes carry over
      node_[0] = node_[1];
      node_[1] = node_[2];
      node_[2] = node_[3];
      node_[3] = node(k + 2);
    } else {
      for (int j = 0; j < 4; ++j) node_[j] = node(k - 1 + j);
    }
    first_ = k - 1;
  }
  const double w0 = -u * (u - 1.0) * (u - 2.0) / 6.0, w1 = (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0,
               w2 = -(u + 1.0) * u * (u - 2.0) / 2.0, w3 = (u + 1.0) * u * (u - 1.0) / 6.0;
  const Packed p = w0 * node_[0] + w1 * node_[1] + w2 * node_[2] + w3 * node_[3];
  EnvironmentState s;
  s.earth_km = p.segment<3>(0);
  s.sun_km = p.segment<3>(3);
  s.earth_pole = p.segment<3>(6);
  s.icrf_to_body = p.segment<9>(9).reshaped(3, 3);
  return s;
}

}  // namespace perilune::models
