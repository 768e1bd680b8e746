#include "models/deadband_strategy.hpp"

#include <boost/math/distributions/normal.hpp>

#include <cmath>

#include "engine/random_streams.hpp"

namespace perilune::models {
namespace {

// r.v with the type of the extremum decided by the sign change's direction.
class ApsisDetector final : public LunarDetector {
 public:
  ApsisDetector(LunarDynamics& d, DeadbandStrategy& s) : d_(d), s_(s) {}
  double g(double, const LunarState& y) override { return y.segment<3>(0).dot(y.segment<3>(3)); }
  engine::EventAction on_event(double t, const LunarState& y) override {
    // d(r.v)/dt = v^2 + r.a: negative at an apoapsis, positive at a periapsis.
    LunarState dy;
    d_.derivative(t, y, dy);
    const double rate = y.segment<3>(3).squaredNorm() + y.segment<3>(0).dot(dy.segment<3>(3));
    return s_.on_apsis(t, y, rate < 0 ? +1 : -1);
  }
  LunarState reset_state(double, const LunarState&) override { return s_.after_burn(); }

 private:
  LunarDynamics& d_;
  DeadbandStrategy& s_;
};

}  // namespace

void DeadbandStrategy::attach(LunarDynamics& d, const LunarState&, EventLog&, std::vector<std::unique_ptr<LunarDetector>>& detectors) {
  d_ = &d;
  detectors.push_back(std::make_unique<ApsisDetector>(d, *this));
}

bool DeadbandStrategy::out_of_band(const OsculatingDetail& osc) const {
  const double hp = osc.el.a * (1 - osc.el.e) - s_.radius_km, ha = osc.el.a * (1 + osc.el.e) - s_.radius_km;
  return hp < s_.h_ref_km - s_.band_km || ha > s_.h_ref_km + s_.band_km;
}

void DeadbandStrategy::report(StrategyReport& r) const {
  r.maneuvers = maneuvers_;
  r.apsis_merges = merged_;
  r.burns_spend_mass = s_.isp_s > 0;
  r.failure = failure_;
}

bool DeadbandStrategy::violates(double t, const LunarState& y, int type, const OsculatingDetail& osc) {
  const double low = s_.h_ref_km - s_.band_km, high = s_.h_ref_km + s_.band_km;
  if (s_.trigger == ApsisTrigger::kReached) {
    if (pending_ == type) {
      pending_ = 0;
      return true;
    }
    const double reached = d_->position_km(y).norm() - s_.radius_km;
    if (type < 0 ? reached < low : reached > high) pending_ = -type;
    return false;
  }
  // Predicted altitude of the next apsis of the other type.
  double predicted = type > 0 ? osc.el.a * (1 - osc.el.e) - s_.radius_km : osc.el.a * (1 + osc.el.e) - s_.radius_km;
  if (s_.prediction == ApsisPrediction::kPropagate) predicted = next_apsis_(t, y, -type);
  if (s_.prediction == ApsisPrediction::kMean) predicted = mean_apsis_(t, y, -type);
  return type > 0 ? predicted < low : predicted > high;
}

engine::EventAction DeadbandStrategy::on_apsis(double t, const LunarState& y, int type) {
  const double mu = d_->mu();
  const Vec3 r = d_->position_km(y), v = d_->velocity_kms(y);
  const OsculatingDetail osc = cartesian_to_osculating(r, v, mu);
  const double period = 2 * M_PI * std::sqrt(std::pow(std::abs(osc.el.a), 3) / mu) / d_->units().time_s;
  if (type == last_type_ || t - last_t_ < 0.25 * period) {  // a spurious apsis over a mascon
    ++merged_;
    return engine::EventAction::kContinue;
  }
  last_type_ = type;
  last_t_ = t;
  if (!violates(t, y, type, osc)) return engine::EventAction::kContinue;
  const double goal_km = s_.h_ref_km + (type > 0 ? s_.goal_offset_km : -s_.goal_offset_km);

  // Secant corrector on the full model: f(x) = h(next opposite apsis) - goal.
  const Vec3 V = v.normalized();
  const double vu = d_->units().velocity_kms();
  auto f = [&](double x_mps) {
    LunarState yb = y;
    yb.segment<3>(3) += (x_mps * 1e-3 / vu) * V;
    return next_apsis_(t, yb, -type) - goal_km;
  };
  const double rb = r.norm(), rt = s_.radius_km + goal_km;
  double x0 = (std::sqrt(2 * mu * rt / (rb * (rb + rt))) - v.norm()) * 1e3;  // vis-viva guess, m/s
  double f0 = f(x0);
  for (int back = 0; !std::isfinite(f0) && back < 20; ++back) f0 = f(x0 *= 0.5);  // a guess that impacts
  int it = 1;
  double x1 = x0 + s_.perturbation_mps, f1 = f(x1);
  ++it;
  while (std::abs(f1) * 1e3 > s_.tolerance_m && it < s_.max_iterations) {
    if (!std::isfinite(f1)) {
      // No opposite apsis from this trial (it impacts, or the apsis moved past the search
      // window): step back halfway towards the last trial that had one.
      if (!std::isfinite(f0)) break;
      x1 = 0.5 * (x0 + x1);
      f1 = f(x1);
      ++it;
      continue;
    }
    if (!std::isfinite(f0) || f1 == f0) break;
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1, f0 = f1;
    x1 = x2, f1 = f(x1);
    ++it;
  }
  if (!std::isfinite(f1) || std::abs(f1) * 1e3 > s_.tolerance_m) {
    failure_ = "deadband corrector did not converge at t = " + std::to_string(t * d_->units().time_s / 86400.0) + " d (" +
               std::to_string(it) + " iterations, miss " + std::to_string(f1 * 1e3) + " m)";
    return engine::EventAction::kStop;
  }
  post_ = y;
  double delivered = x1, achieved = f1 + goal_km;
  if (s_.magnitude_sigma > 0 || s_.pointing_sigma_rad > 0) {
    static const boost::math::normal standard(0.0, 1.0);
    const engine::RandomStream rs(s_.error_seed, engine::stream_id("control.burn_errors"));
    const auto w = rs.bits(s_.error_sample, maneuvers_.size());
    auto z = [&](int k) { return boost::math::quantile(standard, engine::RandomStream::to_unit(w[static_cast<std::size_t>(k)])); };
    const Vec3 N = r.cross(v).normalized(), C = V.cross(N);
    const Vec3 dir = (V + s_.pointing_sigma_rad * z(1) * N + s_.pointing_sigma_rad * z(2) * C).normalized();
    delivered = x1 * (1.0 + s_.magnitude_sigma * z(0));
    post_.segment<3>(3) += (delivered * 1e-3 / vu) * dir;
    // Where the delivered burn leads (NaN when it has no opposite apsis before an impact).
    achieved = next_apsis_(t, post_, -type);
  } else {
    post_.segment<3>(3) += (x1 * 1e-3 / vu) * V;
  }
  if (s_.isp_s > 0) post_[6] = y[6] * std::exp(-std::abs(delivered) / (s_.isp_s * constants::kG0));
  maneuvers_.push_back({t, type, delivered, x1, it, achieved});
  return engine::EventAction::kResetState;
}

}  // namespace perilune::models
