#pragma once
// A spacecraft with one constant-thrust electric engine.
// Mass is a state variable; the engine burns |T| / (Isp g0) only while thrust is produced.
namespace perilune::models {

struct Spacecraft {
  double mass_kg = 100.0;   // initial (wet) mass
  double fuel_kg = 10.0;    // usable propellant
  double thrust_mN = 20.0;  // thrust magnitude
  double isp_s = 1000.0;    // specific impulse

  double dry_mass_kg() const { return mass_kg - fuel_kg; }
  double thrust_N() const { return thrust_mN * 1e-3; }
};

}  // namespace perilune::models
