#pragma once
// The tuning horizon rule, [tuning] horizon_days = "auto" (the default): the objective must see
// a whole cycle of the element excursions the liu2022 law fights, or the tuner optimizes part
// of a cycle (measured: a 20-day horizon at i = 3 deg tuned weights that flew 1.1 % shorter
// than the defaults, docs/maintenance.md).
//
// The cycle. A low orbit's elements oscillate with the orbit plane's motion relative to the
// Moon's field: the node regresses at the J2 secular rate while the Moon turns at its sidereal
// rate (synchronous, so the Earth's tide, fixed in the Moon's frame up to the librations,
// repeats with it too). The order-1 terms of the field (C31, S31, ... and the Earth's
// declination) repeat with
//     P = 2 pi / (omega_M - dOmega/dt),    dOmega/dt = -(3/2) n J2 (R / p)^2 cos i,
// n = sqrt(mu / a^3), p = a (1 - e^2), J2 = -sqrt(5) Cbar20 (Kaula 1966, "Theory of Satellite
// Geodesy", sec. 3.3: the argument (m (Omega - theta) + ...) of the order-m terms), and the
// order-2 terms (C22, the Earth's tidal quadrupole) with P / 2. omega_M = 13.17635815 deg/day
// (IAU 2009 W rate). At a = 1788 km, P = 24.9 days at i = 3 deg and 27.3 days polar.
// Measured against the model (tests/tuning_horizon_test.cpp): periodograms of uncontrolled
// flights (LP165P 8x8 + Earth + Sun, 100 km) put the inclination's peak at P within 2 % (i = 3)
// and at P/2 within 1 % (i = 27-89 deg).
//
// The horizon is 1.2 P rounded up to a whole day (30 days at i = 3 deg, a = 1788 km; 33 days
// polar), capped at 365 days (near-resonant retrograde orbits, omega_M ~ dOmega/dt).
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/lunar/lunar_models.hpp"

namespace perilune::lunar {

// P above, in days, from the field's mu, radius and C20 and the orbit's a [km], e, i [rad]
// measured from the Moon's equator.
double nodal_cycle_days(const models::GravityField& field, double a_km, double e, double i_rad);

// The horizon a sample is tuned over: [tuning] horizon_days when given, else the rule above
// applied to its initial orbit (inclination taken in the Moon's equator of epoch, whatever
// orbit.frame the campaign uses).
double tuning_horizon_days(const LunarModels& m, const LunarInputs& s);

}  // namespace perilune::lunar
