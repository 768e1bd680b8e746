#include "kinds/lunar/lunar_coverage.hpp"

#include <cmath>

namespace perilune::lunar {

LunarCoverageSampler::LunarCoverageSampler(const kinds::CoverageSettings& s, const LunarInputs& in, const models::LunarDynamics& d)
    : s_(s), d_(d) {
  step_ = s.record_step_s / d.units().time_s;
  day_units_ = 86400.0 / d.units().time_s;
  if (s.swath) {
    days_ = s.swath_days(in.max_days);
    swath_.emplace(in.coverage_radius_km, in.coverage_half_cone_deg, s.swath_cell_deg);
    out_.swath_fraction.assign(days_.size(), std::numeric_limits<double>::quiet_NaN());
  }
  if (s.visibility()) {
    out_.track.emplace();
    out_.track->dt_days = s.record_step_s / 86400.0;
    out_.track->r_km.resize(1);
  }
}

void LunarCoverageSampler::on_step(const Segment& seg) {
  while (true) {
    const double t = static_cast<double>(next_) * step_;
    if (t > seg.t1) break;
    sample(t, seg(t));
    ++next_;
  }
}

void LunarCoverageSampler::sample(double t, const models::LunarDynamics::State& y) {
  const Eigen::Vector3d r = d_.environment().icrf_to_body(d_.tdb_seconds(t)) * d_.position_km(y);
  if (out_.track) out_.track->r_km[0].push_back(r);
  if (!swath_) return;
  // Pass direction from the body-frame z between samples (the first sample counts as both).
  const bool ascending = std::isnan(previous_z_) || r.z() >= previous_z_;
  const bool descending = std::isnan(previous_z_) || r.z() <= previous_z_;
  previous_z_ = r.z();
  const bool seen = s_.swath_passes == "both" || (s_.swath_passes == "ascending" ? ascending : descending);
  if (seen) {
    swath_->add(r);
  } else {
    swath_->break_track();
  }
  const double days = t / day_units_;
  const double f = swath_->covered_fraction();
  if (std::isnan(out_.swath_days_to_99) && f >= 0.99) out_.swath_days_to_99 = days;
  while (next_day_ < days_.size() && days + 1e-9 >= days_[next_day_]) out_.swath_fraction[next_day_++] = f;
  out_.swath_final = f;
}

LunarCoverageResult LunarCoverageSampler::result() const { return out_; }

}  // namespace perilune::lunar
