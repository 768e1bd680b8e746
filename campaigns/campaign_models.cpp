#include "campaigns/campaign_models.hpp"

#include <algorithm>

#include "io/chebyshev_file.hpp"
#include "io/gravity_readers.hpp"

namespace perilune::campaigns {

CampaignModels::CampaignModels(const Campaign& c, const io::DataPath& data)
    : field_(io::load_gravity_model(c.gravity_model, data)) {
  try {
    epoch_ = engine::epoch_from_utc_iso(c.epoch_utc);
  } catch (const std::invalid_argument& e) {
    throw CampaignError(c.path.string() + ": key 'epoch.utc': " + e.what());
  }
  if (!epoch_.warning.empty()) warnings.push_back(epoch_.warning);

  auto add_kernel = [&](const Scenario& s) {
    const int n = static_cast<int>(s.degree), m = static_cast<int>(s.order);
    if (n > field_.degree || m > field_.order) {
      throw CampaignError(c.path.string() + ": key 'gravity.degree': " + field_.name +
                          " holds degree " + std::to_string(field_.degree) + " and order " +
                          std::to_string(field_.order) + "; requested " + std::to_string(n) +
                          "x" + std::to_string(m));
    }
    if (!kernels_.count({n, m}))
      kernels_[{n, m}] = std::make_unique<models::SphericalHarmonicGravity>(field_, n, m);
  };
  double max_days = c.base.max_days;
  add_kernel(c.base);
  for (std::size_t k = 0; k < c.sample_count() && !c.grid.empty(); ++k) {
    const Scenario s = c.sample(k);
    max_days = std::max(max_days, s.max_days);
    add_kernel(s);
  }

  const bool need_de405 = c.ephemeris == "de405" || c.orientation == "de405";
  std::unique_ptr<models::De405Ephemeris> de405_eph;
  if (need_de405) {
    de405_ = io::load_de405(data);
    de405_eph = std::make_unique<models::De405Ephemeris>(de405_);
  }
  if (c.ephemeris == "de405") {
    ephemeris_ = std::make_unique<models::De405Ephemeris>(de405_);
  } else {
    ephemeris_ = std::make_unique<models::ErfaEphemeris>();
  }
  const auto orientation = c.orientation == "de405" ? models::OrientationModel::kDe405
                                                    : models::OrientationModel::kIau2009;
  const double t0 = epoch_.tdb_seconds_since_j2000();
  // One segment of margin on both sides: events and dense output never look outside.
  const double margin = models::LunarEnvironment::kSegmentSeconds;
  env_ = std::make_unique<models::LunarEnvironment>(*ephemeris_, orientation, de405_eph.get(),
                                                    t0 - margin, t0 + max_days * 86400.0 + margin);
  eq_to_icrf_ = models::equator_of_epoch_to_icrf(env_->icrf_to_body(t0));
}

const models::SphericalHarmonicGravity& CampaignModels::kernel(int degree, int order) const {
  return *kernels_.at({degree, order});
}

}  // namespace perilune::campaigns
