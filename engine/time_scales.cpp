#include "engine/time_scales.hpp"

#include <erfa.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace perilune::engine {
namespace {

struct CivilTime {
  int year, month, day, hour, minute;
  double second;
};

CivilTime parse_iso(std::string_view text) {
  std::string s(text);
  if (!s.empty() && (s.back() == 'Z' || s.back() == 'z')) s.pop_back();
  CivilTime c{};
  char sep = 0;
  int consumed = 0;
  const int n = std::sscanf(s.c_str(), "%4d-%2d-%2d%c%2d:%2d:%lf%n", &c.year, &c.month, &c.day,
                            &sep, &c.hour, &c.minute, &c.second, &consumed);
  CivilTime d{};
  int consumed_date = 0;
  const bool date_only =
      std::sscanf(s.c_str(), "%4d-%2d-%2d%n", &d.year, &d.month, &d.day, &consumed_date) == 3 &&
      consumed_date == static_cast<int>(s.size());
  if (date_only) return d;
  if (n != 7 || (sep != 'T' && sep != ' ') || consumed != static_cast<int>(s.size())) {
    throw std::invalid_argument("invalid UTC epoch '" + std::string(text) +
                                "': expected ISO-8601 'YYYY-MM-DDTHH:MM:SS[.fff]'");
  }
  return c;
}

struct UtcJd {
  double u1, u2;
  bool dubious;
};

UtcJd utc_jd(std::string_view text) {
  const CivilTime c = parse_iso(text);
  double u1 = 0, u2 = 0;
  const int st = eraDtf2d("UTC", c.year, c.month, c.day, c.hour, c.minute, c.second, &u1, &u2);
  if (st < 0) {
    throw std::invalid_argument("invalid UTC epoch '" + std::string(text) +
                                "': date or time out of range (ERFA eraDtf2d status " +
                                std::to_string(st) + ")");
  }
  return {u1, u2, st == 1};
}

}  // namespace

Epoch Epoch::plus_seconds(double dt) const {
  Epoch e = *this;
  e.jd2 += dt / kSecondsPerDay;
  return e;
}

Epoch epoch_from_utc_iso(std::string_view text) {
  const UtcJd u = utc_jd(text);
  double a1, a2, t1, t2;
  const int st = eraUtctai(u.u1, u.u2, &a1, &a2);
  if (st < 0) throw std::invalid_argument("UTC->TAI failed for '" + std::string(text) + "'");
  eraTaitt(a1, a2, &t1, &t2);
  // TDB-TT at the geocentre (observer terms are below a microsecond here).
  const double ut_frac = std::fmod(u.u1 - 0.5, 1.0) + u.u2;
  const double dtdb = eraDtdb(t1, t2, ut_frac, 0.0, 0.0, 0.0);
  double b1, b2;
  eraTttdb(t1, t2, dtdb, &b1, &b2);
  Epoch e{b1, b2, {}};
  if (u.dubious || st == 1) {
    e.warning = "UTC epoch '" + std::string(text) +
                "' lies beyond ERFA's leap-second table; TAI-UTC = 37 s assumed";
  }
  return e;
}

ScaleOffsets scale_offsets_at_utc(std::string_view text) {
  const UtcJd u = utc_jd(text);
  double a1, a2, t1, t2;
  eraUtctai(u.u1, u.u2, &a1, &a2);
  eraTaitt(a1, a2, &t1, &t2);
  const double ut_frac = std::fmod(u.u1 - 0.5, 1.0) + u.u2;
  ScaleOffsets o{};
  o.tai_minus_utc_s = ((a1 - u.u1) + (a2 - u.u2)) * kSecondsPerDay;
  o.tt_minus_tai_s = ((t1 - a1) + (t2 - a2)) * kSecondsPerDay;
  o.tdb_minus_tt_s = eraDtdb(t1, t2, ut_frac, 0.0, 0.0, 0.0);
  return o;
}

std::string epoch_to_iso_tdb(const Epoch& e) {
  int iy, im, id, ihmsf[4];
  eraD2dtf("TDB", 3, e.jd1, e.jd2, &iy, &im, &id, ihmsf);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03d TDB", iy, im, id, ihmsf[0],
                ihmsf[1], ihmsf[2], ihmsf[3]);
  return buf;
}

std::string epoch_to_iso_utc(const Epoch& e) {
  // TDB -> TT (TDB - TT evaluated at the TDB date: it varies by < 2 ms over a year, the
  // difference between the two arguments is negligible), TT -> TAI -> UTC (leap seconds).
  const double ut_frac = std::fmod(e.jd1 - 0.5, 1.0) + e.jd2;
  const double dtdb = eraDtdb(e.jd1, e.jd2, ut_frac - std::floor(ut_frac), 0.0, 0.0, 0.0);
  double t1, t2, a1, a2, u1, u2;
  eraTdbtt(e.jd1, e.jd2, dtdb, &t1, &t2);
  eraTttai(t1, t2, &a1, &a2);
  eraTaiutc(a1, a2, &u1, &u2);
  int iy, im, id, ihmsf[4];
  eraD2dtf("UTC", 3, u1, u2, &iy, &im, &id, ihmsf);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", iy, im, id, ihmsf[0], ihmsf[1], ihmsf[2], ihmsf[3]);
  return buf;
}

}  // namespace perilune::engine
