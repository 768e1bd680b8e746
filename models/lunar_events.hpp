#pragma once
// Event detectors of a lunar propagation, each one switching function and one mode change:
//   impact (|r| = R_M, stop), switching law hysteresis (engine on/off), cylindrical shadow
//   (entry/exit), conical penumbra and umbra boundaries, fuel depletion (m = m_dry).
// The switching functions depend only on the state and the current mode, and each mode
// change flips to a function with the opposite sign at the event, so no detector can
// chatter (see the hysteresis test).
#include <cmath>
#include <limits>

#include "engine/propagator.hpp"
#include "models/constants.hpp"
#include "models/control_liu2022.hpp"
#include "models/lunar_dynamics.hpp"

namespace perilune::models {

using LunarState = LunarDynamics::State;
using LunarDetector = engine::EventDetector<LunarDynamics::kDim>;

// What the detectors record for the results.
struct EventLog {
  double fuel_depleted_t = std::numeric_limits<double>::quiet_NaN();  // normalized time
  long engine_on_switches = 0;
  long engine_off_switches = 0;
  long shadow_entries = 0;
};

class ImpactDetector final : public LunarDetector {
 public:
  ImpactDetector(const LunarDynamics& d, double radius_km) : r_(radius_km / d.units().length_km) {}
  double g(double, const LunarState& y) override { return y.segment<3>(0).norm() - r_; }
  engine::EventAction on_event(double, const LunarState&) override { return engine::EventAction::kStop; }
  // A grazing impact can dip below the surface and back within one step; at 1.6 km/s a
  // 10 s check interval keeps any missed excursion to a few metres of depth.
  double max_check() const override { return max_check_; }
  void set_max_check(double t) { max_check_ = t; }

 private:
  double r_;
  double max_check_ = std::numeric_limits<double>::infinity();
};

// A guard (engine/propagator.hpp): positive while the commanded state holds - ON: some
// deviation above its stop tolerance; OFF: every deviation below its start tolerance.
class SwitchingDetector final : public LunarDetector {
 public:
  SwitchingDetector(LunarDynamics& d, const Liu2022Law& law, EventLog& log) : d_(d), law_(law), log_(log) {}
  double g(double, const LunarState& y) override {
    const Liu2022Law& law = law_;
    const OsculatingDetail osc = d_.osculating_shape_equatorial(y);  // a, e, i suffice
    return d_.mode().engine_commanded ? law.deviation_ratio(osc, law.stop_tol) - 1.0
                                      : 1.0 - law.deviation_ratio(osc, law.start_tol);
  }
  bool is_guard() const override { return true; }
  engine::EventAction on_event(double, const LunarState&) override {
    d_.mode().engine_commanded = !d_.mode().engine_commanded;
    (d_.mode().engine_commanded ? log_.engine_on_switches : log_.engine_off_switches)++;
    return engine::EventAction::kContinue;
  }

 private:
  LunarDynamics& d_;
  const Liu2022Law& law_;
  EventLog& log_;
};

class CylindricalShadowDetector final : public LunarDetector {
 public:
  CylindricalShadowDetector(LunarDynamics& d, EventLog& log) : d_(d), log_(log) {}
  double g(double t, const LunarState& y) override {
    return cylindrical_shadow_function(d_.position_km(y), d_.sun_km(t), constants::kRadiusMoon) /
           (constants::kRadiusMoon * constants::kRadiusMoon);
  }
  engine::EventAction on_event(double, const LunarState&) override {
    const bool entering = d_.mode().light == LightMode::kLit;
    d_.mode().light = entering ? LightMode::kUmbra : LightMode::kLit;
    if (entering) ++log_.shadow_entries;
    return engine::EventAction::kContinue;
  }

 private:
  LunarDynamics& d_;
  EventLog& log_;
};

// Conical model: one detector per boundary. g > 0 outside the region it bounds.
class ConicalBoundaryDetector final : public LunarDetector {
 public:
  enum class Boundary { kPenumbra, kUmbra };
  ConicalBoundaryDetector(LunarDynamics& d, EventLog& log, Boundary b) : d_(d), log_(log), b_(b) {}
  double g(double t, const LunarState& y) override {
    const ConicalGeometry geo = conical_geometry(d_.position_km(y), d_.sun_km(t),
                                                 constants::kRadiusMoon, constants::kRadiusSun);
    return b_ == Boundary::kPenumbra ? geo.separation - (geo.a_sun + geo.a_moon)
                                     : geo.separation - (geo.a_moon - geo.a_sun);
  }
  engine::EventAction on_event(double, const LunarState&) override {
    LightMode& light = d_.mode().light;
    if (b_ == Boundary::kPenumbra) {
      if (light == LightMode::kLit) {
        light = LightMode::kPenumbra;
        ++log_.shadow_entries;
      } else {
        light = LightMode::kLit;
      }
    } else {
      light = light == LightMode::kUmbra ? LightMode::kPenumbra : LightMode::kUmbra;
    }
    return engine::EventAction::kContinue;
  }

 private:
  LunarDynamics& d_;
  EventLog& log_;
  Boundary b_;
};

class FuelDetector final : public LunarDetector {
 public:
  FuelDetector(LunarDynamics& d, EventLog& log) : d_(d), log_(log), dry_(d.dry_mass_normalized()) {}
  double g(double, const LunarState& y) override { return y[6] - dry_; }
  engine::EventAction on_event(double t, const LunarState&) override {
    d_.mode().fuel_left = false;
    log_.fuel_depleted_t = t;
    return engine::EventAction::kContinue;
  }

 private:
  LunarDynamics& d_;
  EventLog& log_;
  double dry_;
};

}  // namespace perilune::models
