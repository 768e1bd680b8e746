#include "models/lunar_dynamics.hpp"

#include <cmath>

#include "models/constants.hpp"
#include "models/solar_radiation_pressure.hpp"
#include "models/solid_tide.hpp"
#include "models/third_body.hpp"

namespace perilune::models {

LunarDynamics::LunarDynamics(const SphericalHarmonicGravity& gravity,
                             const LunarEnvironment& env, PerturbationSwitches perturbations,
                             double epoch_tdb_seconds, const Spacecraft& craft,
                             ShadowModel shadow, const Mat3& equator_to_icrf)
    : gravity_(gravity),
      env_(env),
      ws_(gravity.make_workspace()),
      pert_(perturbations),
      epoch_(epoch_tdb_seconds),
      craft_(craft),
      shadow_(shadow),
      eq_to_icrf_(equator_to_icrf) {
  units_.length_km = constants::kRadiusMoon;
  units_.time_s = std::sqrt(units_.length_km * units_.length_km * units_.length_km / gravity.mu());
  units_.mass_kg = craft.mass_kg;
}

LunarDynamics::State LunarDynamics::initial_state(const Vec3& r_km, const Vec3& v_kms) const {
  State y;
  y.segment<3>(0) = r_km / units_.length_km;
  y.segment<3>(3) = v_kms / units_.velocity_kms();
  y[6] = 1.0;
  return y;
}

OsculatingDetail LunarDynamics::osculating_equatorial(const State& y) const {
  return osculating_equatorial_km(position_km(y), velocity_kms(y));
}

OsculatingDetail LunarDynamics::osculating_shape_equatorial(const State& y) const {
  const Vec3 r = position_km(y), v = velocity_kms(y);
  if (r == osc_memo_.r && v == osc_memo_.v) return osc_memo_.osc;
  return shape_equatorial_km(r, v).shape;  // the full conversion's bits on the exact route
}

const ShapeWithVectors& LunarDynamics::shape_equatorial_km(const Vec3& r_icrf, const Vec3& v_icrf) const {
  if (r_icrf != shape_memo_.r || v_icrf != shape_memo_.v) {
    shape_memo_.r = r_icrf;
    shape_memo_.v = v_icrf;
    const Vec3 r = eq_to_icrf_.transpose() * r_icrf, v = eq_to_icrf_.transpose() * v_icrf;
    shape_memo_.sv = direction_estimate_ ? cartesian_to_shape_with_vectors_estimate(r, v, gravity_.mu())
                                         : cartesian_to_shape_with_vectors(r, v, gravity_.mu());
  }
  return shape_memo_.sv;
}

const OsculatingDetail& LunarDynamics::osculating_equatorial_km(const Vec3& r_icrf, const Vec3& v_icrf) const {
  if (r_icrf != osc_memo_.r || v_icrf != osc_memo_.v) {
    osc_memo_.r = r_icrf;
    osc_memo_.v = v_icrf;
    osc_memo_.osc = cartesian_to_osculating(eq_to_icrf_.transpose() * r_icrf, eq_to_icrf_.transpose() * v_icrf,
                                            gravity_.mu());
  }
  return osc_memo_.osc;
}

const EnvironmentState& LunarDynamics::environment_at(double t_sec) const {
  if (t_sec != env_memo_.t) {
    env_memo_.t = t_sec;
    env_memo_.state = env_interp_ ? env_interp_->at(t_sec) : env_.at(t_sec);
  }
  return env_memo_.state;
}

void LunarDynamics::set_environment_interpolation(bool on) {
  if (on == env_interp_.has_value()) return;
  if (on) env_interp_.emplace(env_);
  else env_interp_.reset();
  env_memo_.t = std::numeric_limits<double>::quiet_NaN();
}

double LunarDynamics::lit_fraction(const Vec3& r_km, const Vec3& sun_km) const {
  switch (mode_.light) {
    case LightMode::kLit:
      return 1.0;
    case LightMode::kUmbra:
      return 0.0;
    case LightMode::kPenumbra:
      return conical_lit_fraction(
          conical_geometry(r_km, sun_km, constants::kRadiusMoon, constants::kRadiusSun));
  }
  return 1.0;
}

void LunarDynamics::derivative(double t, const State& y, State& dy) {
  const double t_sec = tdb_seconds(t);
  const EnvironmentState& env = environment_at(t_sec);
  const Vec3 r = position_km(y);
  const Vec3 r_body = env.icrf_to_body * r;
  Vec3 acc = env.icrf_to_body.transpose() *
             (surrogate_  ? (prefetch_ ? surrogate_->acceleration(r_body, ws_, track_) : surrogate_->acceleration(r_body, ws_))
              : external_ ? (*external_)(r_body)
                          : gravity_.acceleration(r_body, ws_));
  if (pert_.earth) {
    acc += pert_.earth_j2 ? third_body_oblate(constants::kMuEarth, constants::kJ2Earth,
                                              constants::kRadiusEarth, env.earth_pole, r,
                                              env.earth_km)
                          : third_body_point_mass(constants::kMuEarth, r, env.earth_km);
  }
  if (pert_.sun) acc += third_body_point_mass(constants::kMuSun, r, env.sun_km);
  if (pert_.srp) acc += srp_acceleration(r, env.sun_km, env.earth_km, pert_.cr * pert_.area_m2 / mass_kg(y));
  if (pert_.solid_tide) {
    acc += solid_tide_acceleration(r, env.earth_km, constants::kMuEarth, pert_.love_k2, gravity_.radius()) +
           solid_tide_acceleration(r, env.sun_km, constants::kMuSun, pert_.love_k2, gravity_.radius());
  }

  double mdot = 0.0;
  Vec3 thrust_acc = Vec3::Zero();
  if (memo_.holds(t, y, mode_) && memo_.estimate == direction_estimate_) {  // switched_derivative's, same bits
    thrust_acc = memo_.acc_kms2;
    mdot = memo_.mdot_kgs;
  } else {
    thrust_term(r, velocity_kms(y), mass_kg(y), env.sun_km, thrust_acc, mdot, direction_estimate_);
    remember_thrust(t, y, direction_estimate_, thrust_acc, mdot);
  }
  acc += thrust_acc;
  dy.segment<3>(0) = y.segment<3>(3);
  dy.segment<3>(3) = acc / units_.accel_kms2();
  dy[6] = mdot * units_.time_s / units_.mass_kg;
}

void LunarDynamics::remember_thrust(double t, const State& y, bool estimate, const Vec3& acc_kms2, double mdot_kgs) {
  memo_.t = t;
  memo_.y = y;
  memo_.mode = mode_;
  memo_.estimate = estimate;
  memo_.acc_kms2 = acc_kms2;
  memo_.mdot_kgs = mdot_kgs;
}

void LunarDynamics::thrust_term(const Vec3& r, const Vec3& v, double m, const Vec3& sun_km, Vec3& acc,
                                double& mdot, bool estimate) const {
  const double lit = thrust_ && mode_.engine_commanded && mode_.fuel_left ? lit_fraction(r, sun_km) : 0.0;
  if (lit > 0.0) {
    const Vec3 dir = estimate ? thrust_->direction_estimate(r, v) : thrust_->direction(r, v);
    const double thrust_n = craft_.thrust_N() * lit;
    acc = (thrust_n / m * 1e-3) * dir;  // N/kg = m/s^2 -> km/s^2
    mdot = -thrust_n / (craft_.isp_s * constants::kG0);
  }
}

void LunarDynamics::switched_derivative(double t, const State& y, State& fs) {
  fs.setZero();
  if (memo_.holds(t, y, mode_)) {  // either route: a direction at a predicted state suffices
    fs.segment<3>(3) = memo_.acc_kms2 / units_.accel_kms2();
    fs[6] = memo_.mdot_kgs * units_.time_s / units_.mass_kg;
    return;
  }
  if (!switched_active()) return;
  const Vec3 r = position_km(y);
  // The Sun only in penumbra: lit and umbra need no position.
  const Vec3 sun = mode_.light == LightMode::kPenumbra ? environment_at(tdb_seconds(t)).sun_km : Vec3::Zero();
  Vec3 acc = Vec3::Zero();
  double mdot = 0.0;
  thrust_term(r, velocity_kms(y), mass_kg(y), sun, acc, mdot, /*estimate=*/true);
  remember_thrust(t, y, true, acc, mdot);
  fs.segment<3>(3) = acc / units_.accel_kms2();
  fs[6] = mdot * units_.time_s / units_.mass_kg;
}

}  // namespace perilune::models
