#pragma once
// Physical constants used by the lunar models (reference: ../shared/reference, section 1).
// GM_Moon and R_Moon come from the gravity model in use (LP165P: 4902.801056 km^3/s^2,
// 1738.0 km); the defaults below are LP165P's, used for normalization and impact.
namespace perilune::models::constants {

inline constexpr double kMuMoon = 4902.801056;     // km^3/s^2 (LP165P)
inline constexpr double kRadiusMoon = 1738.0;      // km (LP165P reference radius; impact sphere)
inline constexpr double kMuEarth = 398600.4415;    // km^3/s^2
inline constexpr double kJ2Earth = 1.0826e-3;      // unnormalized, about Earth's pole of date
inline constexpr double kRadiusEarth = 6378.1363;  // km
inline constexpr double kMuSun = 1.32712440018e11; // km^3/s^2
inline constexpr double kRadiusSun = 696000.0;     // km (IAU 2015 nominal 695700; 696000 is the classical value)
inline constexpr double kG0 = 9.80665;             // m/s^2
inline constexpr double kAuKm = 149597870.700;     // km (IAU 2012)
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;
inline constexpr double kArcsec = kDeg / 3600.0;

}  // namespace perilune::models::constants
