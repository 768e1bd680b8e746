#pragma once
// The lunar kind's feed of [coverage] (kinds/common/coverage_section.hpp): the flown orbit's
// Moon-fixed track, sampled every coverage.record_step_s from the dense output (the body frame
// of the campaign's orientation model: LunarEnvironment::icrf_to_body at each sample time). It
// feeds the swath raster of a nadir camera of half-cone coverage.half_cone_deg
// (models/coverage/swath.hpp; Song et al. 2019, section 4.3: a 30 km polar orbit, 30 deg) with
// the covered fraction every swath_every_days, and, when stations or a map are asked, the
// visibility of the one satellite from them over the flight (satellites must be 1: a maintained
// orbit is not periodic, so no phased constellation is made of it).
#include <limits>
#include <optional>
#include <vector>

#include "engine/propagator.hpp"
#include "kinds/common/coverage_section.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "models/coverage/swath.hpp"
#include "models/lunar_dynamics.hpp"

namespace perilune::lunar {

struct LunarCoverageResult {
  std::vector<double> swath_fraction;  // at CoverageSettings::swath_days(max_days), NaN after the end
  double swath_final = std::numeric_limits<double>::quiet_NaN();
  double swath_days_to_99 = std::numeric_limits<double>::quiet_NaN();
  std::optional<models::coverage::SampledConstellation> track;  // when stations or a map are asked
};

class LunarCoverageSampler final
    : public engine::StepHandler<models::LunarDynamics::kDim, models::LunarDynamics::kSecondOrderDim> {
 public:
  using Segment = engine::HermiteSegment<models::LunarDynamics::kDim, models::LunarDynamics::kSecondOrderDim>;
  LunarCoverageSampler(const kinds::CoverageSettings& s, const LunarInputs& in, const models::LunarDynamics& d);
  void on_step(const Segment& seg) override;
  LunarCoverageResult result() const;

 private:
  void sample(double t, const models::LunarDynamics::State& y);
  const kinds::CoverageSettings& s_;
  const models::LunarDynamics& d_;
  double step_, day_units_;
  std::vector<double> days_;
  std::optional<models::coverage::SwathCoverage> swath_;
  LunarCoverageResult out_;
  std::size_t next_ = 0, next_day_ = 0;
  double previous_z_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace perilune::lunar
