#pragma once
// The immutable models a campaign shares across all its samples and threads: the gravity
// field and one kernel per distinct (degree, order), the ephemeris and orientation
// tabulated over the campaign's span, the epoch and the lunar-equator-of-epoch frame.
#include <map>
#include <memory>
#include <utility>

#include "campaigns/mission_kind.hpp"
#include "engine/time_scales.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/registry.hpp"
#include "io/data_path.hpp"
#include "models/frozen/averaged_zonal_hill.hpp"
#include "models/gravity_field.hpp"
#include "models/gravity_surrogate.hpp"
#include "models/lunar_environment.hpp"
#include "models/spherical_harmonic_gravity.hpp"

namespace perilune::lunar {

class LunarKind;

class LunarModels final : public campaigns::KindModels {
 public:
  // build_surrogates = false (perilune validate): only describe what a run would build.
  // `settings`: the campaign's, handed over by its kind (LunarKind::build_models) and kept here,
  // so that the code flying a sample reads them from the models it is given (settings()),
  // never by looking the kind up.
  LunarModels(const campaigns::Campaign& c, const LunarSettings& settings, const io::DataPath& data, bool build_surrogates = true);
  // For callers that parsed the campaign themselves as kind lunar (tests, benches, perilune
  // tune): its kind's settings.
  LunarModels(const kinds::CampaignOf<LunarKind>& c, const io::DataPath& data, bool build_surrogates = true);

  const LunarSettings& settings() const { return settings_; }

  const models::GravityField& field() const { return field_; }
  const models::SphericalHarmonicGravity& kernel(int degree, int order) const;
  // The surrogate of that kernel when [gravity] surrogate is set, else nullptr.
  const models::GravitySurrogate* surrogate(int degree, int order) const;
  const models::LunarEnvironment& environment() const { return *env_; }
  const engine::Epoch& epoch() const { return epoch_; }
  const models::Mat3& equator_to_icrf() const { return eq_to_icrf_; }
  // Axes of [orbit] frame in ICRF (columns x, y, z): the orbit elements' frame. "icrf": the
  // identity; "moon_equator_epoch": equator_to_icrf(); "moon_equator_j2000": the lunar equator
  // and its ICRF node at J2000.0 (IAU 2009 pole); "moon_fixed_epoch": the body-fixed axes of
  // the orientation model at the epoch, frozen (elements against those axes, inertial velocity).
  const models::Mat3& elements_to_icrf() const { return elements_to_icrf_; }
  // One line per surrogate for the results file: spec, cache file, measured error.
  std::string surrogate_summary;
  // The averaged zonal + Hill theory of frozen seeding, when some sample has orbit.frozen = 1.
  const models::AveragedZonalHill* frozen_theory() const { return frozen_.get(); }

 private:
  LunarSettings settings_;
  models::GravityField field_;
  models::Mat3 elements_to_icrf_ = models::Mat3::Identity();
  std::unique_ptr<models::AveragedZonalHill> frozen_;
  std::map<std::pair<int, int>, std::unique_ptr<models::SphericalHarmonicGravity>> kernels_;
  std::map<std::pair<int, int>, std::unique_ptr<models::GravitySurrogate>> surrogates_;
  std::shared_ptr<const models::De405Data> de405_;
  std::unique_ptr<models::EphemerisSource> ephemeris_;
  std::unique_ptr<models::LunarEnvironment> env_;
  engine::Epoch epoch_;
  models::Mat3 eq_to_icrf_;
};

}  // namespace perilune::lunar
