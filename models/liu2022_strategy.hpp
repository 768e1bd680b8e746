#pragma once
// The liu2022 low-thrust feedback law (models/control_liu2022.hpp) as a maintenance
// strategy: its thrust direction (osculating elements in the lunar equator of epoch, the
// law's optimal direction, rotated to ICRF), the shadow detectors, the hysteresis switching
// guard and fuel depletion. Initial mode: engine commanded when some deviation already
// exceeds its start tolerance; fuel left when there is fuel and thrust.
#include "models/control_liu2022.hpp"
#include "models/maintenance_strategy.hpp"

namespace perilune::models {

class Liu2022Strategy final : public MaintenanceStrategy, public ThrustDirection {
 public:
  Liu2022Strategy(const Liu2022Law& law, double fuel_kg, double thrust_mN) : law_(law), fuel_kg_(fuel_kg), thrust_mN_(thrust_mN) {}

  std::string name() const override { return "liu2022"; }
  void attach(LunarDynamics& d, const LunarState& y0, EventLog& log,
              std::vector<std::unique_ptr<LunarDetector>>& detectors) override;
  bool maintains() const override { return true; }
  bool out_of_band(const OsculatingDetail& osc) const override { return law_.deviation_ratio(osc, law_.start_tol) > 1.0; }

  Vec3 direction(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const override;
  Vec3 direction_estimate(const Vec3& r_icrf_km, const Vec3& v_icrf_kms) const override;

  void report(StrategyReport& r) const override { r.control_weights = {{law_.weights.a_km, law_.weights.e, law_.weights.i_rad}}; }

 private:
  Liu2022Law law_;
  double fuel_kg_, thrust_mN_;
  const LunarDynamics* d_ = nullptr;
};

}  // namespace perilune::models
