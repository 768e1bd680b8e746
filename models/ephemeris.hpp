#pragma once
// Positions of the Earth and the Sun relative to the Moon (ICRF axes, km) and the Moon's
// orientation, from either source the study allows:
//   - ERFA (default, needs no data): eraMoon98 (Meeus/ELP2000-82B truncated, ~1 km versus
//     DE405 for the Moon) and eraEpv00 (Bretagnon & Francou VSOP2000 fit, Earth heliocentric
//     ~5e-7 au), GCRS/BCRS axes ~= ICRF to tens of mas;
//   - DE405 (JPL): Chebyshev records converted once from Debian's casacore table by
//     tools/convert-de405 and read by io/chebyshev_file.
// Time arguments are TDB seconds since J2000.0.
#include <Eigen/Dense>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace perilune::models {

using Vec3 = Eigen::Vector3d;

class EphemerisSource {
 public:
  virtual ~EphemerisSource() = default;
  virtual Vec3 earth_from_moon_km(double tdb_seconds) const = 0;
  virtual Vec3 sun_from_moon_km(double tdb_seconds) const = 0;
  virtual std::string name() const = 0;
};

class ErfaEphemeris final : public EphemerisSource {
 public:
  Vec3 earth_from_moon_km(double tdb_seconds) const override;
  Vec3 sun_from_moon_km(double tdb_seconds) const override;
  std::string name() const override { return "erfa"; }
};

// One JPL-style Chebyshev series set: records of equal length, each split into n_sub
// sub-intervals with n_coef coefficients per component.
struct ChebyshevBody {
  int n_components = 3;
  int n_coef = 0;
  int n_sub = 1;
  std::vector<double> coef;  // [record][sub][component][coef]
};

struct De405Data {
  double jd_start = 0.0;      // TDB Julian date of the first record's start
  double record_days = 32.0;  // record length
  int n_records = 0;
  double emrat = 0.0;         // Earth/Moon mass ratio
  double au_km = 0.0;
  ChebyshevBody moon;        // geocentric Moon, km
  ChebyshevBody emb;         // Earth-Moon barycentre, barycentric, km
  ChebyshevBody sun;         // Sun, barycentric, km
  ChebyshevBody librations;  // phi, theta, psi, radians
  std::string source;
  double jd_end() const { return jd_start + n_records * record_days; }
  // Evaluates a body at TDB Julian date jd; throws std::out_of_range outside the data.
  Vec3 evaluate(const ChebyshevBody& body, double jd) const;
};

class De405Ephemeris final : public EphemerisSource {
 public:
  explicit De405Ephemeris(std::shared_ptr<const De405Data> data) : data_(std::move(data)) {}
  Vec3 earth_from_moon_km(double tdb_seconds) const override;
  Vec3 sun_from_moon_km(double tdb_seconds) const override;
  std::string name() const override { return "de405"; }
  // Libration angles (phi, theta, psi) in radians.
  Vec3 librations(double tdb_seconds) const;
  const De405Data& data() const { return *data_; }

 private:
  std::shared_ptr<const De405Data> data_;
};

// Earth's pole of date (CIP direction in GCRS ~ ICRF) from ERFA's IAU 2006/2000A
// bias-precession-nutation matrix.
Vec3 earth_pole_of_date(double tdb_seconds);

}  // namespace perilune::models
