#pragma once
// Equations of motion of a spacecraft about the Moon (reference section 1), as an engine
// OdeSystem in normalized units: length L = 1738 km, time T = sqrt(L^3 / mu_M), mass in
// units of the initial mass. State y = (r / L, v / (L/T), m / m0), ICRF axes, Moon-centred.
//
//   r'' = a_M + a_E + a_S [+ a_SRP + a_tide] + a_T,    m' = -|T| f_lit / (Isp g0) while thrust is produced
//
// a_M: spherical-harmonic field evaluated in the body-fixed frame and rotated back;
// a_E, a_S: third bodies (direct minus indirect); a_SRP: cannonball solar radiation pressure
// with the Moon and the Earth as occulters (models/solar_radiation_pressure.hpp), off by
// default; a_tide: the degree-2 solid tide raised by the Earth and the Sun
// (models/solid_tide.hpp), off by default; a_T = |T| f_lit / m along the direction a
// ThrustDirection gives (the maintenance strategy's: models/maintenance_strategy.hpp; the
// dynamics does not know which strategy it flies). The discrete mode (engine commanded on,
// fuel left, light) changes only at events, so within a step the right-hand side is smooth.
#include <functional>
#include <limits>
#include <optional>

#include "engine/ode_types.hpp"
#include "models/constants.hpp"
#include "models/orbital_elements.hpp"
#include "models/gravity_surrogate.hpp"
#include "models/environment_interpolant.hpp"
#include "models/lunar_environment.hpp"
#include "models/shadow.hpp"
#include "models/spacecraft.hpp"
#include "models/spherical_harmonic_gravity.hpp"

namespace perilune::models {

// Which terms beyond the Moon's field are on, and the parameters of the optional ones.
struct PerturbationSwitches {
  bool earth = true;
  bool earth_j2 = true;
  bool sun = true;
  bool srp = false;
  bool solid_tide = false;
  double cr = 1.0;        // SRP: radiation pressure coefficient (1 absorber, 2 mirror)
  double area_m2 = 0.0;   // SRP: cross-section; divided by the current mass
  double love_k2 = 0.0;   // solid tide: degree-2 Love number
};

enum class LightMode { kLit, kPenumbra, kUmbra };

struct DynamicsMode {
  bool engine_commanded = false;  // hysteresis state of the switching law
  bool fuel_left = true;
  LightMode light = LightMode::kLit;
};

struct NormalizedUnits {
  double length_km = constants::kRadiusMoon;
  double time_s = 0.0;
  double mass_kg = 1.0;
  double velocity_kms() const { return length_km / time_s; }
  double accel_kms2() const { return length_km / (time_s * time_s); }
};

// Where a continuously thrusting strategy points the engine: a unit vector (ICRF) at an
// ICRF position (km) and velocity (km/s); the zero vector when there is no preferred
// direction. Called once per force evaluation while thrust is produced.
class ThrustDirection {
 public:
  virtual ~ThrustDirection() = default;
  virtual Vec3 direction(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const = 0;
  // The same direction by a cheaper route that may differ in the last bits; used where a
  // value at a predicted state suffices (the switched-part quadrature). Default: direction().
  virtual Vec3 direction_estimate(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const {
    return direction(r_icrf_km, v_icrf_kms);
  }
};

class LunarDynamics {
 public:
  static constexpr int kDim = 7;
  static constexpr int kSecondOrderDim = 3;
  using State = engine::Vec<kDim>;

  LunarDynamics(const SphericalHarmonicGravity& gravity, const LunarEnvironment& env,
                PerturbationSwitches perturbations, double epoch_tdb_seconds,
                const Spacecraft& craft, ShadowModel shadow, const Mat3& equator_to_icrf);

  void derivative(double t, const State& y, State& dy);

  // False while a thrust law steers: its direction can swing within seconds (the liu2022
  // out-of-plane term changes sign at the nodes), which multistep methods must not
  // difference across (engine/stormer_cowell.hpp).
  bool rhs_smooth() const {
    return !(thrust_ && mode_.engine_commanded && mode_.fuel_left && mode_.light != LightMode::kUmbra);
  }

  // The thrust term of derivative() alone (acceleration and mass rate, zero elsewhere and
  // while the engine does not fire): the switched part that engine/split_stormer.hpp
  // integrates by quadrature. Right after derivative() at the same (t, y) and mode it
  // returns that call's term without recomputing it; otherwise the direction comes from
  // ThrustDirection::direction_estimate (the quadrature's states are predictions anyway).
  void switched_derivative(double t, const State& y, State& fs);
  bool switched_active() const { return !rhs_smooth(); }

  // The engine's direction while it thrusts (nullptr: no continuous thrust). Not owned.
  void use_thrust(const ThrustDirection* t) { thrust_ = t; }
  bool thrust_attached() const { return thrust_ != nullptr; }

  // Every derivative takes the thrust direction by ThrustDirection::direction_estimate (for
  // liu2022 the state route, equal to the angle route to 1e-12 and ~4x cheaper) instead of
  // direction(). For the fixed-step methods, whose quadrature nodes already do; RKF7(8) keeps
  // direction(), so its trajectories stay bit-identical.
  // The shapes (osculating_shape_equatorial, shape_equatorial_km) then take the estimate route too.
  void set_direction_estimate(bool on) {
    direction_estimate_ = on;
    shape_memo_.r = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  // Every environment lookup by cubic interpolation between exact lookups 300 s apart
  // (models/environment_interpolant.hpp: 3e-6 km, 8e-12 rad off the table) instead of the table
  // at each time. For the maintained fixed-step method ("stormer_thrust"), one force
  // evaluation a step; RKF7(8), the reference, keeps the table, so it stays bit-identical.
  void set_environment_interpolation(bool on);
  // Evaluate the field through this surrogate of the same kernel (nullptr: the exact kernel).
  void use_surrogate(const GravitySurrogate* s) { surrogate_ = s; }
  // Each surrogate evaluation starts the loads of the next one's rows, at the point
  // extrapolated from the last three (GravitySurrogate::acceleration with a Track): for the
  // fixed-step methods, one evaluation a step, evenly spaced. Results never depend on it.
  void set_surrogate_prefetch(bool on) {
    prefetch_ = on;
    track_ = {};
  }
  // Or through another implementation of the same field (body-fixed km -> km/s^2): the
  // peer-pipeline bench flies GeographicLib's this way. nullptr: back to the kernel.
  using GravityFunction = std::function<Vec3(const Vec3&)>;
  void use_external_gravity(const GravityFunction* f) { external_ = f; }

  const NormalizedUnits& units() const { return units_; }
  double epoch_seconds() const { return epoch_; }
  double tdb_seconds(double t) const { return epoch_ + t * units_.time_s; }

  DynamicsMode& mode() { return mode_; }
  const DynamicsMode& mode() const { return mode_; }
  ShadowModel shadow_model() const { return shadow_; }
  const Spacecraft& spacecraft() const { return craft_; }
  const LunarEnvironment& environment() const { return env_; }
  const Mat3& equator_to_icrf() const { return eq_to_icrf_; }
  double mu() const { return gravity_.mu(); }  // km^3/s^2 of the field flown

  // Lit fraction of the Sun's disc in the current light mode: 1 lit, 0 umbra, the conical
  // overlap formula in penumbra (the thrust is scaled by it).
  double lit_fraction(const Vec3& r_km, const Vec3& sun_km) const;
  // Osculating elements in the lunar-equator-of-epoch frame (km, km/s units). The last
  // conversion is kept: the law's direction, its switching function and the recorder ask
  // for the same step-end state in turn.
  OsculatingDetail osculating_equatorial(const State& y) const;
  // a, e, i (and radius, mean motion) alone, equal to the bit to osculating_equatorial's (under
  // set_direction_estimate by the estimate route, within 2 ulp, unless the full conversion of
  // the same state is at hand).
  OsculatingDetail osculating_shape_equatorial(const State& y) const;
  // The same from an ICRF position (km) and velocity (km/s).
  const OsculatingDetail& osculating_equatorial_km(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const;
  // The shape with h and the eccentricity vector (cartesian_to_shape_with_vectors, equator of
  // epoch) from an ICRF position (km) and velocity (km/s); the last one is kept: at a step's end
  // the thrust direction (direction_estimate) and the switching function read the same state.
  // Under set_direction_estimate by cartesian_to_shape_with_vectors_estimate.
  const ShapeWithVectors& shape_equatorial_km(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const;
  // Physical position (km) and velocity (km/s), ICRF.
  Vec3 position_km(const State& y) const { return y.segment<3>(0) * units_.length_km; }
  Vec3 velocity_kms(const State& y) const { return y.segment<3>(3) * units_.velocity_kms(); }
  double mass_kg(const State& y) const { return y[6] * units_.mass_kg; }
  double dry_mass_normalized() const { return craft_.dry_mass_kg() / units_.mass_kg; }
  Vec3 sun_km(double t) const { return environment_at(tdb_seconds(t)).sun_km; }
  // The environment at TDB seconds; the last lookup is kept (a step's end is asked for by
  // the force evaluation and then the shadow detectors).
  const EnvironmentState& environment_at(double t_tdb_seconds) const;

  State initial_state(const Vec3& r_km, const Vec3& v_kms) const;

 private:
  const SphericalHarmonicGravity& gravity_;
  const GravitySurrogate* surrogate_ = nullptr;
  bool prefetch_ = false;
  GravitySurrogate::Track track_;
  bool direction_estimate_ = false;
  const GravityFunction* external_ = nullptr;
  const LunarEnvironment& env_;
  SphericalHarmonicGravity::Workspace ws_;
  PerturbationSwitches pert_;
  double epoch_;
  Spacecraft craft_;
  const ThrustDirection* thrust_ = nullptr;
  ShadowModel shadow_;
  Mat3 eq_to_icrf_;
  NormalizedUnits units_;
  DynamicsMode mode_;
  // The last thrust term computed (by derivative() or switched_derivative()), where, and how
  // (km/s^2, kg/s). Each call reuses the other's at the same (t, y, mode): the fixed-step method
  // asks for F at a step's end before the propagator evaluates the derivative there.
  struct ThrustMemo {
    double t = 0.0;
    State y = State::Constant(std::numeric_limits<double>::quiet_NaN());
    DynamicsMode mode;
    bool estimate = false;  // the direction by direction_estimate
    Vec3 acc_kms2 = Vec3::Zero();
    double mdot_kgs = 0.0;
    bool holds(double t_, const State& y_, const DynamicsMode& m) const {
      return t_ == t && y_ == y && m.engine_commanded == mode.engine_commanded && m.fuel_left == mode.fuel_left &&
             m.light == mode.light;
    }
  } memo_;
  void remember_thrust(double t, const State& y, bool estimate, const Vec3& acc_kms2, double mdot_kgs);
  mutable struct {
    Vec3 r = Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), v;
    OsculatingDetail osc;
  } osc_memo_;
  mutable struct {
    Vec3 r = Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), v;
    ShapeWithVectors sv;
  } shape_memo_;
  mutable struct {
    double t = std::numeric_limits<double>::quiet_NaN();
    EnvironmentState state;
  } env_memo_;
  mutable std::optional<EnvironmentInterpolant> env_interp_;
  // The thrust term at (r, m) with the Sun at sun_km in the current mode, km/s^2 and kg/s.
  // estimate: the direction by ThrustDirection::direction_estimate.
  void thrust_term(const Vec3& r_km, const Vec3& v_kms, double mass_kg, const Vec3& sun_km, Vec3& acc,
                   double& mdot, bool estimate = false) const;
};

}  // namespace perilune::models
