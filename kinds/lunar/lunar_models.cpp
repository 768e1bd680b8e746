#include "kinds/lunar/lunar_models.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "io/chebyshev_file.hpp"
#include "io/gravity_readers.hpp"
#include "campaigns/progress.hpp"
#include "io/surrogate_cache.hpp"
#include "kinds/common/frozen_seeding.hpp"
#include "kinds/lunar/lunar_kind.hpp"

#include <sstream>

namespace perilune::lunar {

using campaigns::Campaign;
using campaigns::CampaignError;

LunarModels::LunarModels(const kinds::CampaignOf<LunarKind>& c, const io::DataPath& data, bool build_surrogates)
    : LunarModels(c, c.settings(), data, build_surrogates) {}

LunarModels::LunarModels(const Campaign& c, const LunarSettings& settings, const io::DataPath& data, bool build_surrogates)
    : settings_(settings), field_(io::load_gravity_model(settings.gravity_model, data)) {
  const LunarSettings& L = settings_;
  try {
    epoch_ = engine::epoch_from_utc_iso(L.epoch_utc);
  } catch (const std::invalid_argument& e) {
    throw CampaignError(c.path.string() + ": key 'epoch.utc': " + e.what());
  }
  const bool beyond_table = !epoch_.warning.empty();
  if (beyond_table && L.leap_seconds == "error") {
    throw CampaignError(c.path.string() + ": key 'epoch.utc': " + epoch_.warning +
                        " and 'epoch.leap_seconds' is \"error\"; set it to \"hold\" to accept the held offset");
  }
  if (beyond_table && L.leap_seconds == "warn") {
    warnings.push_back(epoch_.warning + " (state [epoch] leap_seconds = \"hold\" to accept it without this warning)");
  }

  auto add_kernel = [&](const LunarInputs& s) {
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
  const LunarInputs base = lunar_inputs(c.base);
  // The tables cover the tuner's propagations too (up to 365 days with horizon "auto").
  const TuningSpec& tuning = L.tuning;
  const double max_days = !tuning.enabled ? c.horizon_days
                                          : std::max(c.horizon_days, tuning.horizon_auto ? 365.0 : tuning.horizon_days);
  double max_apoapsis_km = base.a_km * (1.0 + base.e);
  add_kernel(base);
  for (std::size_t k = 0; k < c.sample_count() && (!c.grid.empty() || !c.dispersion.keys.empty()); ++k) {
    const LunarInputs s = lunar_inputs(c.sample(k));
    max_apoapsis_km = std::max(max_apoapsis_km, s.a_km * (1.0 + s.e));
    add_kernel(s);
  }
  if (L.surrogate == "grid") {
    const std::array<double, 2> band = L.surrogate_altitude_km.value_or(
        std::array<double, 2>{20.0, std::max(40.0, max_apoapsis_km - field_.radius_km + 30.0)});
    const std::filesystem::path dir = L.surrogate_cache.empty() ? io::default_surrogate_cache_dir()
                                                                : std::filesystem::path(L.surrogate_cache);
    for (const auto& [key, kernel] : kernels_) {
      const models::SurrogateSpec spec =
          models::default_surrogate_spec(field_.radius_km, band[0], band[1], kernel->degree());
      if (!build_surrogates) {
        std::size_t floats = 0;
        const auto levels = models::GravitySurrogate::layout(spec, floats);
        const std::filesystem::path file = io::surrogate_cache_file(dir, field_, *kernel, spec);
        // Build cost: one degree recursion per latitude row (an exact evaluation, about 10 us
        // at degree 165, quadratic in the degree) and an O(order) sum per node, about 1 ns
        // per order on this class of machine with the nodes of a row in SIMD lanes
        // (docs/performance.md, "Building the surrogate").
        double rows = 0.0;
        for (const auto& l : levels) rows += l.nlat;
        const double core_s = rows * 10e-6 * std::pow((kernel->degree() + 2.0) / 167.0, 2) +
                              floats / 3.0 * 1e-9 * (kernel->order() + 1.0);
        std::ostringstream o;
        o.precision(3);
        o << "gravity surrogate " << key.first << "x" << key.second << ", altitude " << band[0] << "-" << band[1]
          << " km: " << floats * sizeof(float) / 1e6 << " MB, ";
        if (std::filesystem::exists(file)) {
          o << "cached in " << file.string();
        } else {
          o << "to be built (about " << static_cast<long>(core_s + 0.5) << " core-seconds) into " << file.string();
        }
        notes.push_back(o.str());
        continue;
      }
      // A build takes minutes at degree 165: its progress on the set-up channel (perilune run
      // --progress), and SIGINT/SIGTERM stop it.
      // Only a build reports (a cache read does not), with the row total: the line starts then.
      std::unique_ptr<campaigns::ProgressLine> line;
      std::once_flag line_started;
      const auto size = key;  // a structured binding is not capturable before Clang 16
      models::SurrogateBuildMonitor monitor;
      monitor.cancel = campaigns::setup_cancel();
      monitor.progress = [&](std::size_t done, std::size_t total) {
        std::call_once(line_started, [&] {
          std::ostringstream label;
          label << "gravity surrogate " << size.first << "x" << size.second << " build";
          line = campaigns::setup_progress(label.str(), static_cast<double>(total), "latitude rows");
        });
        if (line) line->update(static_cast<double>(done));
      };
      io::SurrogateLoad got = io::load_or_build_surrogate(dir, field_, *kernel, spec, monitor);
      if (line) line->finish();
      if (!got.warning.empty()) warnings.push_back(got.warning);
      std::ostringstream o;
      o.precision(3);
      o << "gravity surrogate " << key.first << "x" << key.second << ", altitude " << band[0] << "-" << band[1]
        << " km, " << spec.levels() << " levels, " << got.surrogate->bytes() / 1e6 << " MB, ";
      if (got.built) {
        o << "built in " << static_cast<int>(got.surrogate->build_seconds + 0.5) << " s";
      } else {
        o << "read";
      }
      o << " (" << got.file.string() << "), worst error at 20000 random points " << got.max_error_kms2 * 1e3 << " m/s^2";
      notes.push_back(o.str());
      if (!surrogate_summary.empty()) surrogate_summary += '\n';
      surrogate_summary += o.str();
      surrogates_[key] = std::move(got.surrogate);
    }
  }

  const bool need_de405 = L.ephemeris == "de405" || L.orientation == "de405";
  std::unique_ptr<models::De405Ephemeris> de405_eph;
  if (need_de405) {
    de405_ = io::load_de405(data);
    de405_eph = std::make_unique<models::De405Ephemeris>(de405_);
  }
  if (L.ephemeris == "de405") {
    ephemeris_ = std::make_unique<models::De405Ephemeris>(de405_);
  } else {
    ephemeris_ = std::make_unique<models::ErfaEphemeris>();
  }
  const auto orientation = L.orientation == "de405" ? models::OrientationModel::kDe405
                                                    : models::OrientationModel::kIau2009;
  const double t0 = epoch_.tdb_seconds_since_j2000();
  // One segment of margin on both sides: events and dense output never look outside.
  const double margin = models::LunarEnvironment::kSegmentSeconds;
  env_ = std::make_unique<models::LunarEnvironment>(*ephemeris_, orientation, de405_eph.get(),
                                                    t0 - margin, t0 + max_days * 86400.0 + margin);
  eq_to_icrf_ = models::equator_of_epoch_to_icrf(env_->icrf_to_body(t0));
  if (L.frame == ElementsFrame::kMoonEquatorEpoch) elements_to_icrf_ = eq_to_icrf_;
  if (L.frame == ElementsFrame::kMoonEquatorJ2000) elements_to_icrf_ = models::equator_of_epoch_to_icrf(models::icrf_to_body_iau2009(0.0));
  if (L.frame == ElementsFrame::kMoonFixedEpoch) elements_to_icrf_ = env_->icrf_to_body(t0).transpose();

  if (kinds::wants_frozen(c)) {
    // Frozen seeding (models/frozen/): the zonals of the named field, or of the flown one.
    const models::GravityField zf = L.frozen_model.empty() ? field_ : io::load_gravity_model(L.frozen_model, data);
    const int n = L.frozen_degree > 0 ? std::min(L.frozen_degree, zf.degree) : zf.degree;
    const std::vector<double> cn = zf.unnormalized_zonals(n);
    const double nu = L.earth ? 2.0 * M_PI / (27.321661 * 86400.0) : 0.0;
    frozen_ = std::make_unique<models::AveragedZonalHill>(zf.mu_km3s2, zf.radius_km, cn, nu);
    std::ostringstream o;
    o << "frozen seeding from " << zf.name << " " << n << "x0" << (L.earth ? " + Hill (Earth)" : "") << ", branch " << L.frozen_branch
      << (L.frozen_correction == "averaged" ? ", mean-to-osculating by averaging over " + std::to_string(L.frozen_average_days) + " d flights"
                                             : ", mean elements as osculating");
    notes.push_back(o.str());
  }
  string_attrs = {{"gravity_model", field_.name},
                  {"gravity_sha256", field_.sha256},
                  {"gravity_file", field_.source},
                  {"gravity_surrogate", surrogate_summary.empty() ? "none" : surrogate_summary},
                  {"epoch_utc", L.epoch_utc},
                  {"epoch_leap_seconds", L.leap_seconds},
                  {"epoch_leap_second_table", beyond_table ? "beyond ERFA's table: last TAI-UTC held" : "within ERFA's table"},
                  {"ephemeris", L.ephemeris},
                  {"orientation", L.orientation},
                  {"control_law", campaigns::choice_name(L.law, kControlLaws)},
                  {"integrator_method", campaigns::choice_name(L.method, kIntegratorMethods)},
                  {"integrator_error_control", campaigns::choice_name(L.error_control, kErrorNorms)},
                  {"srp", L.srp ? "cannonball, conical shadow of the Moon and the Earth, geometric Sun, L = 3.839e26 W" : "off"},
                  {"solid_tide", L.solid_tide ? "degree 2, Earth and Sun, elastic, full tide (permanent part not removed)" : "off"}};
  if (L.law == ControlLaw::kDeadband) {  // the reading of the station-keeping study flown (docs/station-keeping.md)
    string_attrs["control_trigger"] = campaigns::choice_name(L.trigger, kApsisTriggers);
    string_attrs["control_prediction"] = campaigns::choice_name(L.prediction, kApsisPredictions);
  }
  number_attrs = {{"gravity_degree", base.degree},
                  {"gravity_order", base.order},
                  {"epoch_tai_minus_utc_s", engine::scale_offsets_at_utc(L.epoch_utc).tai_minus_utc_s}};
  if (L.method == IntegratorMethod::kStormerThrust) number_attrs["integrator_order"] = L.stormer_order;  // the default included
}

const models::GravitySurrogate* LunarModels::surrogate(int degree, int order) const {
  const auto it = surrogates_.find({degree, order});
  return it == surrogates_.end() ? nullptr : it->second.get();
}

const models::SphericalHarmonicGravity& LunarModels::kernel(int degree, int order) const {
  return *kernels_.at({degree, order});
}

}  // namespace perilune::lunar
