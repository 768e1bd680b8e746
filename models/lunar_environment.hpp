#pragma once
// Everything the force model needs as a function of time alone, tabulated once per
// campaign span and shared read-only by all threads: Earth and Sun positions relative to
// the Moon, Earth's pole of date, and the Moon's orientation angles. Chebyshev segments of
// half a day with 14 coefficients reproduce the sources to well under a metre and a
// micro-radian (tests/ephemeris_test.cpp), at a fraction of a microsecond per evaluation,
// where calling eraMoon98/eraEpv00/eraPnm06a directly would cost more than the gravity field.
#include <memory>
#include <string>

#include "engine/chebyshev.hpp"
#include "models/ephemeris.hpp"
#include "models/lunar_orientation.hpp"

namespace perilune::models {

enum class OrientationModel { kIau2009, kDe405 };

struct EnvironmentState {
  Vec3 earth_km;    // Earth relative to the Moon, ICRF
  Vec3 sun_km;      // Sun relative to the Moon, ICRF
  Vec3 earth_pole;  // unit vector, ICRF
  Mat3 icrf_to_body;
};

class LunarEnvironment {
 public:
  // Tabulates over [t_begin, t_end] (TDB seconds since J2000). `librations` is required for
  // OrientationModel::kDe405.
  LunarEnvironment(const EphemerisSource& ephemeris, OrientationModel orientation,
                   const De405Ephemeris* librations, double t_begin, double t_end);

  EnvironmentState at(double tdb_seconds) const;
  Mat3 icrf_to_body(double tdb_seconds) const;
  double t_begin() const { return table_.t_begin(); }
  double t_end() const { return table_.t_end(); }
  OrientationModel orientation() const { return orientation_; }
  // Components: Earth [0, 3), Sun [3, 6) in km, Earth's pole [6, 9), orientation angles [9, 12).
  const engine::SegmentedChebyshev<12>& chebyshev_table() const { return table_; }
  const std::string& ephemeris_name() const { return ephemeris_name_; }

  static constexpr double kSegmentSeconds = 43200.0;
  static constexpr int kCoefficients = 14;

 private:
  Mat3 rotation_from_angles(const Vec3& angles) const;
  OrientationModel orientation_;
  std::string ephemeris_name_;
  engine::SegmentedChebyshev<12> table_;
};

}  // namespace perilune::models
