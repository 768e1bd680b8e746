#pragma once
// Epochs and time scales.
//
// An Epoch is a two-part Julian date in TDB (jd1 + jd2, ERFA's convention), which keeps
// ~20 us resolution over centuries when stored as one part and sub-nanosecond when split.
// UTC strings go through ERFA's chain UTC -> TAI (leap seconds, eraUtctai) -> TT (+32.184 s,
// eraTaitt) -> TDB (eraDtdb, Fairhead & Bretagnon 1990 series, ~10 ns near the geocentre).
//
// ERFA returns status +1 ("dubious year") for UTC dates beyond its leap-second table (the
// 2030s, for instance); the offset used is the last known TAI-UTC (37 s). That is recorded
// as a warning in the Epoch, never treated as an error.
#include <string>
#include <string_view>

namespace perilune::engine {

inline constexpr double kSecondsPerDay = 86400.0;
inline constexpr double kJ2000 = 2451545.0;

struct Epoch {
  double jd1 = kJ2000;  // TDB two-part Julian date
  double jd2 = 0.0;
  std::string warning;  // non-empty when the UTC conversion was "dubious" (see above)

  // Seconds of TDB since J2000.0 TDB (double: ~0.1 us resolution in this century).
  double tdb_seconds_since_j2000() const {
    return ((jd1 - kJ2000) + jd2) * kSecondsPerDay;
  }
  // The epoch shifted by dt seconds of TDB.
  Epoch plus_seconds(double dt) const;
};

// Parses "YYYY-MM-DDTHH:MM:SS[.fff][Z]" (also with a space instead of T) as UTC.
// Throws std::invalid_argument with a message naming the text and the valid form.
Epoch epoch_from_utc_iso(std::string_view text);

// Time-scale offsets at a UTC instant given as ISO text (for tests and diagnostics).
struct ScaleOffsets {
  double tai_minus_utc_s;
  double tt_minus_tai_s;
  double tdb_minus_tt_s;
};
ScaleOffsets scale_offsets_at_utc(std::string_view text);

// ISO-8601 TDB representation (for logs and result files).
std::string epoch_to_iso_tdb(const Epoch& e);
// ISO-8601 UTC to the millisecond ("2025-01-04T00:04:11.753Z"): the inverse of
// epoch_from_utc_iso to well below a millisecond.
std::string epoch_to_iso_utc(const Epoch& e);

}  // namespace perilune::engine
