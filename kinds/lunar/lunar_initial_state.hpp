#pragma once
// The lunar kind's initial state: the orbit by altitude (an alternative to a and e), and the
// check that a sample's initial elements describe a state above the surface.
//
// Altitudes are above the reference sphere R = models::constants::kRadiusMoon (1738.0 km, the
// LP165P reference radius and the impact sphere):
//   orbit.altitude_km = h                  -> a = R + h, e = 0 (circular: the parser sets the
//                                             base e to 0; a dispersion of e, rayleigh say,
//                                             adds eccentricity around it, frozen seeding
//                                             sets it from the theory)
//   orbit.periapsis_altitude_km = h_p and
//   orbit.apoapsis_altitude_km = h_a       -> a = R + (h_p + h_a) / 2, e = (h_a - h_p) / (2 a)
//
// A state is refused (the sample fails, never flies) when an element is not finite, a <= 0,
// e is outside [0, 1), or the initial radius r = a (1 - e cos E), E from Kepler's equation
// M = E - e sin E at the initial mean anomaly, is at or below R. A periapsis below the
// surface with the spacecraft above it is a physical orbit: it flies to its impact.
#include <functional>
#include <string>

#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_inputs.hpp"

namespace perilune::lunar {

// The keys complete() derives a and e from.
inline const char* const kAltitudeKeys[] = {"orbit.altitude_km", "orbit.periapsis_altitude_km", "orbit.apoapsis_altitude_km"};

// Sets a (circular altitude) or a and e (apsis altitudes) from the altitude keys when they are
// given; elements given as a and e are left alone.
void orbit_from_altitudes(campaigns::Scenario& s);

// The initial radius a (1 - e cos E) of elements with a > 0 and 0 <= e < 1.
double initial_radius_km(const LunarInputs& x);

// Why the initial elements of `x` are not a state above the surface, or "". `origin(key)`
// says where a key's value came from ("the dispersion of orbit.a_km drew 1694.7 km").
std::string lunar_start_problem(const LunarInputs& x, const std::function<std::string(const std::string&)>& origin,
                                const std::function<bool(const std::string&)>& dispersed);

}  // namespace perilune::lunar
