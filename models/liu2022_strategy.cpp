#include "models/liu2022_strategy.hpp"

namespace perilune::models {

void attach_shadow_detectors(LunarDynamics& dyn, const LunarState& y0, EventLog& log,
                             std::vector<std::unique_ptr<LunarDetector>>& detectors) {
  const Vec3 sun0 = dyn.sun_km(0.0);
  const ShadowModel shadow = dyn.shadow_model();
  if (shadow == ShadowModel::kCylindrical) {
    if (cylindrical_shadow_function(dyn.position_km(y0), sun0, constants::kRadiusMoon) < 0) dyn.mode().light = LightMode::kUmbra;
    detectors.push_back(std::make_unique<CylindricalShadowDetector>(dyn, log));
  } else if (shadow == ShadowModel::kConical) {
    const auto geo = conical_geometry(dyn.position_km(y0), sun0, constants::kRadiusMoon, constants::kRadiusSun);
    if (geo.separation < geo.a_moon - geo.a_sun) dyn.mode().light = LightMode::kUmbra;
    else if (geo.separation < geo.a_sun + geo.a_moon) dyn.mode().light = LightMode::kPenumbra;
    using B = ConicalBoundaryDetector::Boundary;
    detectors.push_back(std::make_unique<ConicalBoundaryDetector>(dyn, log, B::kPenumbra));
    detectors.push_back(std::make_unique<ConicalBoundaryDetector>(dyn, log, B::kUmbra));
  }
}

void Liu2022Strategy::attach(LunarDynamics& dyn, const LunarState& y0, EventLog& log,
                             std::vector<std::unique_ptr<LunarDetector>>& detectors) {
  d_ = &dyn;
  dyn.use_thrust(this);
  dyn.mode().fuel_left = fuel_kg_ > 0.0 && thrust_mN_ > 0.0;
  dyn.mode().engine_commanded = law_.deviation_ratio(dyn.osculating_equatorial(y0), law_.start_tol) > 1.0;
  attach_shadow_detectors(dyn, y0, log, detectors);
  detectors.push_back(std::make_unique<SwitchingDetector>(dyn, law_, log));
  if (dyn.mode().fuel_left) detectors.push_back(std::make_unique<FuelDetector>(dyn, log));
}

Vec3 Liu2022Strategy::direction(const Vec3& r, const Vec3& v) const {
  const Mat3& eq = d_->equator_to_icrf();
  const Vec3 r_eq = eq.transpose() * r;
  const Vec3 v_eq = eq.transpose() * v;
  return eq * law_.direction(d_->osculating_equatorial_km(r, v), r_eq, v_eq);
}

Vec3 Liu2022Strategy::direction_estimate(const Vec3& r, const Vec3& v) const {
  const Mat3& eq = d_->equator_to_icrf();
  // The shape through the dynamics' memo: at a step's end the switching function reads it too.
  return eq * law_.direction_from_shape(d_->shape_equatorial_km(r, v), eq.transpose() * r, eq.transpose() * v);
}

}  // namespace perilune::models
