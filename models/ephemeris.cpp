#include "models/ephemeris.hpp"

#include <erfa.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/chebyshev.hpp"
#include "models/constants.hpp"

namespace perilune::models {
namespace {

constexpr double kJ2000 = 2451545.0;

void split_jd(double tdb_seconds, double& d1, double& d2) {
  d1 = kJ2000;
  d2 = tdb_seconds / 86400.0;
}

}  // namespace

Vec3 ErfaEphemeris::earth_from_moon_km(double t) const {
  double d1, d2, pv[2][3];
  split_jd(t, d1, d2);
  eraMoon98(d1, d2, pv);
  return -Vec3(pv[0][0], pv[0][1], pv[0][2]) * constants::kAuKm;
}

Vec3 ErfaEphemeris::sun_from_moon_km(double t) const {
  double d1, d2, pv[2][3], pvh[2][3], pvb[2][3];
  split_jd(t, d1, d2);
  eraMoon98(d1, d2, pv);
  eraEpv00(d1, d2, pvh, pvb);  // Earth heliocentric (BCRS axes)
  // Sun from Moon = -(Earth heliocentric + Moon geocentric)
  return -Vec3(pvh[0][0] + pv[0][0], pvh[0][1] + pv[0][1], pvh[0][2] + pv[0][2]) *
         constants::kAuKm;
}

Vec3 De405Data::evaluate(const ChebyshevBody& body, double jd) const {
  const double offset = jd - jd_start;
  int rec = static_cast<int>(std::floor(offset / record_days));
  if (rec == n_records && offset <= n_records * record_days) rec = n_records - 1;
  if (rec < 0 || rec >= n_records) {
    throw std::out_of_range("DE405 data cover JD " + std::to_string(jd_start) + " to " +
                            std::to_string(jd_end()) + "; requested JD " + std::to_string(jd));
  }
  const double in_rec = offset - rec * record_days;
  const double sub_len = record_days / body.n_sub;
  int sub = static_cast<int>(std::floor(in_rec / sub_len));
  if (sub >= body.n_sub) sub = body.n_sub - 1;
  const double x = 2.0 * (in_rec - sub * sub_len) / sub_len - 1.0;
  Vec3 v;
  const std::size_t base =
      ((static_cast<std::size_t>(rec) * body.n_sub + sub) * body.n_components) * body.n_coef;
  for (int c = 0; c < 3; ++c) {
    v[c] = engine::chebyshev_eval(&body.coef[base + static_cast<std::size_t>(c) * body.n_coef],
                                  body.n_coef, x);
  }
  return v;
}

Vec3 De405Ephemeris::earth_from_moon_km(double t) const {
  return -data_->evaluate(data_->moon, kJ2000 + t / 86400.0);
}

Vec3 De405Ephemeris::sun_from_moon_km(double t) const {
  const double jd = kJ2000 + t / 86400.0;
  const Vec3 moon_geo = data_->evaluate(data_->moon, jd);
  const Vec3 emb = data_->evaluate(data_->emb, jd);
  const Vec3 sun = data_->evaluate(data_->sun, jd);
  const Vec3 moon_bary = emb + moon_geo * (data_->emrat / (1.0 + data_->emrat));
  return sun - moon_bary;
}

Vec3 De405Ephemeris::librations(double t) const {
  return data_->evaluate(data_->librations, kJ2000 + t / 86400.0);
}

Vec3 earth_pole_of_date(double t) {
  double d1, d2, rnpb[3][3];
  split_jd(t, d1, d2);
  eraPnm06a(d1, d2, rnpb);
  return Vec3(rnpb[2][0], rnpb[2][1], rnpb[2][2]);
}

}  // namespace perilune::models
