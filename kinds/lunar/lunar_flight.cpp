#include "kinds/common/propagation_status.hpp"
#include "kinds/lunar/lunar_flight.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "engine/stormer_cowell.hpp"
#include "kinds/lunar/lunar_columns.hpp"
#include "models/constants.hpp"
#include "models/deadband_strategy.hpp"
#include "models/liu2022_strategy.hpp"
#include "models/lunar_events.hpp"

namespace perilune::lunar {

using campaigns::Campaign;
namespace {

using models::LunarDynamics;
using State = LunarDynamics::State;
using Segment = engine::HermiteSegment<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>;

using Var = TrajectoryVar;

// Step handler: trajectory sampling and time-weighted statistics from the dense output.
class SampleRecorder final : public engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim> {
 public:
  // Midpoint-rule samples per step for the time fractions: 8 per adaptive RKF7(8) step
  // (50-70 s on the maintained orbits, one sample every 6-9 s); the fixed-step methods set
  // their own count for the same spacing (set_sub_samples).
  static constexpr int kSubSamples = 8;

  SampleRecorder(const Campaign& c, const LunarSettings& L, LunarDynamics& d, const models::MaintenanceStrategy& strategy, double t_end,
                 std::size_t n_out)
      : d_(d), strategy_(strategy), edges_(L.histogram.edges()), e_bound_(0.0) {
    for (const std::string& v : c.trajectory) vars_.push_back(trajectory_var(v));
    const double step = c.trajectory_step_min * 60.0 / d.units().time_s;
    out_step_ = step;
    n_out_ = n_out;
    t_end_ = t_end;
    traj_.assign(vars_.size(), std::vector<float>(n_out, std::numeric_limits<float>::quiet_NaN()));
    hist_.assign(edges_.size() - 1, 0.0);
  }

  void set_e_bound(double b) { e_bound_ = b; }
  void set_sub_samples(int n) { sub_samples_ = n; }

  void on_step(const Segment& seg) override {
    const models::DynamicsMode& mode = d_.mode();
    const bool maintaining = strategy_.maintains() && mode.fuel_left;
    // The Sun's position only when the engine could fire: an uncontrolled flight with the
    // fixed-step Stormer method evaluates forces once per step, so an environment lookup here
    // would double the environment's cost (measured: 9 % of a Fig. 2 sample).
    // Only a penumbra needs the Sun's position to tell (lit_fraction).
    const bool producing = d_.thrust_attached() && mode.engine_commanded && mode.fuel_left &&
                           mode.light != models::LightMode::kUmbra &&
                           (mode.light == models::LightMode::kLit || light_fraction(seg.t0, seg.y0) > 0.0);
    if (producing && !was_producing_) ++burns_;
    was_producing_ = producing;
    const double dt = seg.t1 - seg.t0;
    if (producing) thrust_time_ += dt;
    note_altitude(seg.y0);
    note_altitude(seg.y1);
    // Mass is linear within a step (constant thrust between events): exact crossing times.
    const double burnt0 = 1.0 - seg.y0[6], burnt1 = 1.0 - seg.y1[6];
    while (next_fuel_ < 10 && burnt1 >= 0.01 * (next_fuel_ + 1) - 1e-12) {
      const double target = 0.01 * (next_fuel_ + 1);
      const double w = burnt1 > burnt0 ? std::clamp((target - burnt0) / (burnt1 - burnt0), 0.0, 1.0) : 1.0;
      fuel_t_[next_fuel_++] = seg.t0 + w * dt;
    }
    const double h = dt / sub_samples_;
    for (int k = 0; k < sub_samples_; ++k) {
      const State y = seg(seg.t0 + (k + 0.5) * h);
      const double alt = note_altitude(y);
      if (maintaining) {
        maint_time_ += h;
        hist_[bin_of(alt)] += h;
        // out_of_band reads a, e, i only (MaintenanceStrategy): the shape suffices.
        const models::OsculatingDetail osc = d_.osculating_shape_equatorial(y);
        if (osc.el.e < e_bound_) e_below_ += h;
        if (strategy_.out_of_band(osc)) out_of_band_ += h;
      }
    }
    // Trajectory samples in (t0, t1], plus t = 0 on the first step.
    while (next_out_ < n_out_) {
      const double t = static_cast<double>(next_out_) * out_step_;
      if (t > seg.t1 || t > t_end_) break;
      record(next_out_, t, seg(t), mode, producing);
      ++next_out_;
    }
  }

  double light_fraction(double t, const State& y) const { return d_.lit_fraction(d_.position_km(y), d_.sun_km(t)); }

  void finish(LunarOutcome& r) const {
    const double T = d_.units().time_s / 86400.0;
    r.thrust_time_days = thrust_time_ * T;
    r.burn_count = static_cast<std::int32_t>(burns_);
    r.min_altitude_km = min_alt_;
    r.max_altitude_km = max_alt_;
    r.altitude_fraction.assign(hist_.size(), maint_time_ > 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN());
    if (maint_time_ > 0)
      for (std::size_t k = 0; k < hist_.size(); ++k) r.altitude_fraction[k] = hist_[k] / maint_time_;
    r.e_below_fraction = maint_time_ > 0 ? e_below_ / maint_time_ : std::numeric_limits<double>::quiet_NaN();
    r.out_of_band_fraction = maint_time_ > 0 ? out_of_band_ / maint_time_ : std::numeric_limits<double>::quiet_NaN();
    r.trajectory = traj_;
    for (std::size_t q = 0; q < next_fuel_; ++q) r.days_at_fuel_fraction[q] = fuel_t_[q] * T;
  }

 private:
  double note_altitude(const State& y) {
    const double alt = d_.position_km(y).norm() - models::constants::kRadiusMoon;
    if (std::isnan(min_alt_) || alt < min_alt_) min_alt_ = alt;
    if (std::isnan(max_alt_) || alt > max_alt_) max_alt_ = alt;
    return alt;
  }

  std::size_t bin_of(double alt) const {
    // edges_ = -inf, e1, ..., eK, +inf: bin b covers [edges_[b], edges_[b+1]).
    std::size_t b = 0;
    while (b + 2 < edges_.size() && alt >= edges_[b + 1]) ++b;
    return b;
  }

  void record(std::size_t k, double t, const State& y, const models::DynamicsMode& mode, bool producing) {
    const models::OsculatingDetail osc = d_.osculating_equatorial(y);
    const models::Vec3 r = d_.position_km(y);
    for (std::size_t v = 0; v < vars_.size(); ++v) {
      double val = 0.0;
      switch (vars_[v]) {
        case Var::kAltitude: val = r.norm() - models::constants::kRadiusMoon; break;
        case Var::kA: val = osc.el.a; break;
        case Var::kE: val = osc.el.e; break;
        case Var::kI: val = osc.el.i / models::constants::kDeg; break;
        case Var::kRaan: val = osc.el.raan / models::constants::kDeg; break;
        case Var::kArgp: val = osc.el.argp / models::constants::kDeg; break;
        case Var::kMass: val = d_.mass_kg(y); break;
        case Var::kThrusting:
          val = producing ? 1.0 : (d_.thrust_attached() && mode.engine_commanded && mode.fuel_left ? 2.0 : 0.0);
          break;
        case Var::kX: val = r.x(); break;
        case Var::kY: val = r.y(); break;
        case Var::kZ: val = r.z(); break;
        case Var::kLit: val = light_fraction(t, y); break;
        case Var::kPeriapsisAlt: val = osc.el.a * (1 - osc.el.e) - models::constants::kRadiusMoon; break;
        case Var::kApoapsisAlt: val = osc.el.a * (1 + osc.el.e) - models::constants::kRadiusMoon; break;
      }
      traj_[v][k] = static_cast<float>(val);
    }
  }

  LunarDynamics& d_;
  const models::MaintenanceStrategy& strategy_;
  std::vector<Var> vars_;
  std::vector<double> edges_;
  std::vector<double> hist_;
  std::vector<std::vector<float>> traj_;
  double e_bound_;
  int sub_samples_ = kSubSamples;
  double out_step_ = 0.0, t_end_ = 0.0;
  std::size_t n_out_ = 0, next_out_ = 0;
  double min_alt_ = std::numeric_limits<double>::quiet_NaN();
  double max_alt_ = std::numeric_limits<double>::quiet_NaN();
  double thrust_time_ = 0.0, maint_time_ = 0.0, e_below_ = 0.0, out_of_band_ = 0.0;
  long burns_ = 0;
  bool was_producing_ = false;
  std::array<double, 10> fuel_t_{};
  std::size_t next_fuel_ = 0;
};

}  // namespace

namespace {

models::Liu2022Law make_law(const LunarInputs& s, const models::Vec3& r0_icrf, const models::Vec3& v0_icrf,
                            const LunarModels& m, double mu) {
  const double deg = models::constants::kDeg;
  models::Liu2022Law l;
  const models::OsculatingDetail osc0 = models::cartesian_to_osculating(
      m.equator_to_icrf().transpose() * r0_icrf, m.equator_to_icrf().transpose() * v0_icrf, mu);
  l.target = {osc0.el.a, osc0.el.e, osc0.el.i};
  l.start_tol = {s.start_a_km, s.start_e, s.start_i_deg * deg};
  l.stop_tol = {s.stop_a_km, s.stop_e, s.stop_i_deg * deg};
  l.weights = s.weight_a > 0 && s.weight_e > 0 && s.weight_i > 0
                  ? models::ElementTriple{s.weight_a, s.weight_e, s.weight_i}
                  : models::ElementTriple{1.0 / (l.start_tol.a_km * l.start_tol.a_km),
                                          1.0 / (l.start_tol.e * l.start_tol.e),
                                          1.0 / (l.start_tol.i_rad * l.start_tol.i_rad)};
  return l;
}

ScenarioSetup::InitialState initial_state_of(const Campaign& /*c*/, const LunarModels& m, const LunarInputs& s) {
  const double deg = models::constants::kDeg;
  const auto& kernel = m.kernel(static_cast<int>(s.degree), static_cast<int>(s.order));
  models::KeplerElements el{s.a_km, s.e, s.i_deg * deg, s.raan_deg * deg, s.argp_deg * deg,
                            s.mean_anomaly_deg * deg};
  ScenarioSetup::InitialState x;
  models::kepler_to_cartesian(el, kernel.mu(), x.r_km, x.v_kms);
  x.r_km = m.elements_to_icrf() * x.r_km;
  x.v_kms = m.elements_to_icrf() * x.v_kms;
  return x;
}

models::PerturbationSwitches perturbations_of(const LunarSettings& L, const LunarInputs& s) {
  models::PerturbationSwitches p{L.earth, L.earth_j2, L.sun};
  p.srp = L.srp;
  p.solid_tide = L.solid_tide;
  p.cr = s.cr;
  p.area_m2 = s.area_m2;
  p.love_k2 = s.love_k2;
  return p;
}

// Law "deadband": its corrector flies copies of the set-up's dynamics (the set-up owns the
// strategy, so it outlives the lookahead functions that refer to it).
// A lookahead flight of the deadband corrector: a copy of the set-up's dynamics (same field,
// environment and mode) and the osculating period at y (normalized), flown by fly_lookahead
// with RKF7(8) at the sample's tolerance, stopped by an impact; `handler` sees every step.
struct Lookahead {
  LunarDynamics d;
  double mu, period;
};
Lookahead lookahead_from(const ScenarioSetup& setup, const State& y) {
  Lookahead L{setup.dyn, 0.0, 0.0};
  L.d.set_surrogate_prefetch(false);  // flown by RKF7(8): its stages are not evenly spaced
  L.mu = L.d.mu();
  const models::OsculatingDetail osc = models::cartesian_to_osculating(L.d.position_km(y), L.d.velocity_kms(y), L.mu);
  L.period = 2 * M_PI * std::sqrt(std::pow(std::abs(osc.el.a), 3) / L.mu) / L.d.units().time_s;
  return L;
}
bool fly_lookahead(Lookahead& L, const engine::PropagatorSettings& ts, double t, const State& y, double t_end,
                   engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>& handler) {
  models::ImpactDetector impact(L.d, models::constants::kRadiusMoon);
  impact.set_max_check(10.0 / L.d.units().time_s);
  models::LunarDetector* dets[] = {&impact};
  engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>* handlers[] = {&handler};
  engine::Propagator<engine::Rkf78Tableau, LunarDynamics> prop(ts);
  return prop.run(L.d, t, y, t_end, dets, handlers).status == engine::PropagationStatus::kReachedEnd;
}

// The altitude of "the next apsis of the other type" is taken as the extreme radius over
// the window from a quarter to three quarters of a period after the burn (sampled 16 times
// per step on the dense output): the same apsis for a well-defined orbit, and continuous in
// the burn size when mascons add spurious r.v sign changes near a near-circular orbit's
// apsides (a first-sign-change search made the corrector jump between them).
double next_apsis_altitude(const ScenarioSetup& setup, const engine::PropagatorSettings& ts, double radius, double t, const State& y, int type) {
  Lookahead L = lookahead_from(setup, y);
  const double period = L.period;
  struct Extreme final : engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim> {
    double from, sign, best = std::nan("");
    void on_step(const Segment& seg) override {
      for (int k = 0; k <= 16; ++k) {
        const double tt = seg.t0 + (seg.t1 - seg.t0) * k / 16.0;
        if (tt < from) continue;
        const double r = seg(tt).segment<3>(0).norm();
        if (std::isnan(best) || sign * r > sign * best) best = r;
      }
    }
  } extreme;
  extreme.from = t + 0.25 * period;
  extreme.sign = type > 0 ? 1.0 : -1.0;  // apoapsis: largest radius; periapsis: smallest
  if (!fly_lookahead(L, ts, t, y, t + 0.75 * period, extreme) || std::isnan(extreme.best)) return std::nan("");
  return extreme.best * L.d.units().length_km - radius;
}

// Prediction "mean": the osculating a (1 -+ e) - R averaged over the coming period, 64
// samples evenly in time on the dense output (the same lookahead flight as next_apsis_altitude).
double mean_apsis_altitude(const ScenarioSetup& setup, const engine::PropagatorSettings& ts, double radius, double t, const State& y, int type) {
  Lookahead L = lookahead_from(setup, y);
  const double period = L.period;
  constexpr int kSamples = 64;
  struct Average final : engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim> {
    const LunarDynamics* d = nullptr;
    double t0 = 0, period = 0, mu = 0, sign = 1, sum = 0;
    int next = 0;
    void on_step(const Segment& seg) override {
      for (; next < kSamples; ++next) {
        const double tt = t0 + (next + 0.5) * period / kSamples;
        if (tt > seg.t1) return;
        const State x = seg(tt);
        const auto el = models::cartesian_to_osculating(d->position_km(x), d->velocity_kms(x), mu).el;
        sum += el.a * (1 + sign * el.e);
      }
    }
  } average;
  average.d = &L.d;
  average.t0 = t;
  average.period = period;
  average.mu = L.mu;
  average.sign = type > 0 ? 1.0 : -1.0;
  if (!fly_lookahead(L, ts, t, y, t + period, average) || average.next < kSamples) return std::nan("");
  return average.sum / kSamples - radius;
}

std::unique_ptr<models::MaintenanceStrategy> make_deadband(const Campaign& c, const LunarSettings& L, const LunarInputs& s,
                                                           const ScenarioSetup& setup, std::size_t sample_index) {
  models::DeadbandSettings ds;
  ds.h_ref_km = s.h_ref_km;
  ds.band_km = s.band_km;
  ds.radius_km = s.altitude_radius_km;
  ds.trigger = L.trigger;
  ds.prediction = L.prediction;
  ds.goal_offset_km = s.goal_offset_km;
  ds.tolerance_m = s.corrector_tolerance_m;
  ds.perturbation_mps = s.corrector_perturbation_mps;
  ds.max_iterations = static_cast<int>(s.corrector_max_iterations);
  ds.isp_s = s.burn_isp_s;
  ds.magnitude_sigma = s.burn_magnitude_sigma;
  ds.pointing_sigma_rad = s.burn_pointing_sigma_deg * M_PI / 180.0;
  ds.error_seed = c.seed;
  ds.error_sample = sample_index;
  // The targeting arc: a copy of this sample's dynamics (same field, environment and mode) flown
  // with RKF7(8) at the sample's tolerance to the next apsis of the wanted type.
  engine::PropagatorSettings ts = setup.settings;
  const double radius = ds.radius_km;
  auto next = [&setup, ts, radius](double t, const State& y, int type) { return next_apsis_altitude(setup, ts, radius, t, y, type); };
  auto mean = [&setup, ts, radius](double t, const State& y, int type) { return mean_apsis_altitude(setup, ts, radius, t, y, type); };
  return std::make_unique<models::DeadbandStrategy>(ds, next, mean);
}

}  // namespace

std::unique_ptr<models::MaintenanceStrategy> make_strategy(const Campaign& c, const LunarInputs& s, const LunarModels& m,
                                                           const ScenarioSetup& setup, const models::Vec3& r0,
                                                           const models::Vec3& v0, std::size_t sample_index) {
  const ControlLaw law = m.settings().law;
  if (law == ControlLaw::kLiu2022) {
    const double mu = m.kernel(static_cast<int>(s.degree), static_cast<int>(s.order)).mu();
    return std::make_unique<models::Liu2022Strategy>(make_law(s, r0, v0, m, mu), s.fuel_kg, s.thrust_mN);
  }
  if (law == ControlLaw::kDeadband) return make_deadband(c, m.settings(), s, setup, sample_index);
  return std::make_unique<models::NoMaintenance>();
}

namespace {
// The dispatch in propagate() below builds exactly the orders the parser accepts.
static_assert(std::size(kStormerThrustOrders) == 3 && kStormerThrustOrders[0] == 6 && kStormerThrustOrders[1] == 8 &&
                  kStormerThrustOrders[2] == 10,
              "propagate() dispatches orders 6, 8 and 10: keep it and kStormerThrustOrders together");
template <int Order>
engine::PropagationOutcome<LunarDynamics::kDim> propagate_split_stormer(
    const engine::PropagatorSettings& ps, LunarDynamics& dyn, const State& y0, double t_end,
    std::span<models::LunarDetector* const> detectors,
    std::span<engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>* const> handlers) {
  engine::Propagator<engine::Rkf78Tableau, LunarDynamics, SplitStormerStepper<Order>> prop(ps);
  return prop.run(dyn, 0.0, y0, t_end, detectors, handlers);
}
}  // namespace

engine::PropagationOutcome<LunarDynamics::kDim> propagate(
    IntegratorMethod method, int order, engine::PropagatorSettings ps, double fixed_step, LunarDynamics& dyn,
    const State& y0, double t_end, std::span<models::LunarDetector* const> detectors,
    std::span<engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>* const> handlers) {
  dyn.set_direction_estimate(method != IntegratorMethod::kRkf78);
  dyn.set_environment_interpolation(method == IntegratorMethod::kStormerThrust);
  dyn.set_surrogate_prefetch(method != IntegratorMethod::kRkf78);
  if (method == IntegratorMethod::kStormer) {
    ps.initial_step = fixed_step;
    engine::Propagator<engine::Rkf78Tableau, LunarDynamics, StormerStepper> prop(ps);
    return prop.run(dyn, 0.0, y0, t_end, detectors, handlers);
  }
  if (method == IntegratorMethod::kStormerThrust) {
    ps.initial_step = fixed_step;
    if (order == 6) return propagate_split_stormer<6>(ps, dyn, y0, t_end, detectors, handlers);
    if (order == 8) return propagate_split_stormer<8>(ps, dyn, y0, t_end, detectors, handlers);
    if (order == 10) return propagate_split_stormer<10>(ps, dyn, y0, t_end, detectors, handlers);
    throw std::invalid_argument("stormer_thrust: order " + std::to_string(order) + " is not built (6, 8 or 10)");
  }
  engine::Propagator<engine::Rkf78Tableau, LunarDynamics> prop(ps);
  return prop.run(dyn, 0.0, y0, t_end, detectors, handlers);
}

ScenarioSetup::ScenarioSetup(const Campaign& c, const LunarModels& m, const LunarInputs& s, std::size_t sample_index,
                             bool coast)
    : ScenarioSetup(c, m, s, initial_state_of(c, m, s), sample_index, coast) {}

ScenarioSetup::ScenarioSetup(const Campaign& c, const LunarModels& m, const LunarInputs& s, const InitialState& x0,
                             std::size_t sample_index, bool coast)
    : dyn(m.kernel(static_cast<int>(s.degree), static_cast<int>(s.order)), m.environment(), perturbations_of(m.settings(), s),
          m.epoch().tdb_seconds_since_j2000(),
          models::Spacecraft{s.mass_kg, s.fuel_kg, s.thrust_mN, s.isp_s}, m.settings().shadow, m.equator_to_icrf()) {
  dyn.use_surrogate(m.surrogate(static_cast<int>(s.degree), static_cast<int>(s.order)));
  y0 = dyn.initial_state(x0.r_km, x0.v_kms);
  const double T = dyn.units().time_s;
  t_end = s.max_days * 86400.0 / T;
  settings.tolerance = s.tolerance;
  settings.error_norm = m.settings().error_control;
  settings.absolute_tolerance = s.absolute_tolerance;
  settings.event_time_tol = 1e-3 / T;
  settings.initial_step = s.initial_step_s / T;
  if (s.max_step_s > 0) settings.max_step = s.max_step_s / T;
  settings.max_steps = static_cast<long>(s.max_steps);
  fixed_step = s.step_s / T;
  {
    auto impact = std::make_unique<models::ImpactDetector>(dyn, models::constants::kRadiusMoon);
    impact->set_max_check(10.0 / T);
    owned.push_back(std::move(impact));
  }
  if (coast)
    strategy = std::make_unique<models::NoMaintenance>();
  else
    strategy = make_strategy(c, s, m, *this, x0.r_km, x0.v_kms, sample_index);
  strategy->attach(dyn, y0, log, owned);
  for (auto& d : owned) detectors.push_back(d.get());
}

LunarOutcome fly_scenario(const Campaign& c, const LunarModels& m, const LunarInputs& s, std::size_t index,
                          const std::atomic<bool>* cancel, bool trajectories) {
  const auto wall0 = std::chrono::steady_clock::now();
  LunarOutcome r;
  r.index = index;
  ScenarioSetup setup(c, m, s, index);
  LunarDynamics& dyn = setup.dyn;
  const bool maintained = setup.strategy->maintains();
  const State& y0 = setup.y0;
  const double T = dyn.units().time_s;
  const double t_end = setup.t_end;
  models::EventLog& log = setup.log;
  std::vector<models::LunarDetector*>& detectors = setup.detectors;

  const LunarSettings& L = m.settings();
  SampleRecorder recorder(c, L, dyn, *setup.strategy, t_end, trajectories ? c.trajectory_length() : 0);
  recorder.set_e_bound(s.e_fraction_bound);
  // "stormer_thrust" steps are 3-6x shorter than RKF7(8)'s: fewer samples each, at most
  // 20 s apart (RKF7(8): 8 per step of 50-90 s, 6-11 s apart): one a step at 12-20 s. Against
  // two a step the Fig. 14 subset's fractions move by at most 7e-5 (out of band), 1e-5 (e below
  // the bound), 1.2e-4 (altitude bins) and its minimum altitudes by 0.4 m, the trajectories
  // unchanged, for 4 % of the time (docs/performance.md).
  if (L.method == IntegratorMethod::kStormerThrust) recorder.set_sub_samples(std::max(1, static_cast<int>(std::ceil(s.step_s / 20.0))));
  std::optional<LunarCoverageSampler> coverage;
  if (L.coverage.enabled) coverage.emplace(L.coverage, s, dyn);
  std::vector<engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>*> handler_list = {&recorder};
  if (coverage) handler_list.push_back(&*coverage);
  std::span<engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>* const> handlers(handler_list);

  engine::PropagatorSettings ps = setup.settings;
  ps.cancel = cancel;
  const auto out = propagate(L.method, L.stormer_order, ps, setup.fixed_step, dyn, y0, t_end, detectors, handlers);

  const double days = T / 86400.0;
  r.n_steps = out.stats.n_steps;
  r.n_force_evals = out.stats.n_evals;
  models::StrategyReport report;
  setup.strategy->report(report);
  if (report.control_weights) r.control_weights = *report.control_weights;
  const kinds::StopOutcome stop = kinds::stop_outcome(out, [&](int detector) -> kinds::StopOutcome {
    if (detector == 0) return {SampleStatus::kImpact, "impact", ""};
    return {SampleStatus::kFailed, "corrector_failed", report.failure};  // a strategy stopped it: its corrector failed
  });
  r.status = stop.status;
  r.stop_event = stop.stop_event;
  r.message = stop.message;
  if (r.status == SampleStatus::kPending) return r;
  r.lifetime_days = out.status == engine::PropagationStatus::kReachedEnd ? s.max_days : out.t * days;
  r.fuel_depleted_days = log.fuel_depleted_t * days;
  if (maintained) {
    r.maintenance_days = std::isnan(r.fuel_depleted_days) ? r.lifetime_days : r.fuel_depleted_days;
    r.fuel_used_kg = (1.0 - out.y[6]) * dyn.units().mass_kg;
  }
  recorder.finish(r);
  if (coverage) r.coverage = coverage->result();
  for (const models::Maneuver& mv : report.maneuvers)
    r.burns.push_back({mv.t * days, mv.dv_mps, mv.achieved_km, mv.apsis, mv.iterations, mv.planned_dv_mps});
  r.apsis_merges = report.apsis_merges;
  if (report.burns_spend_mass) r.fuel_used_kg = (1.0 - out.y[6]) * dyn.units().mass_kg;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

LunarOutcome fly_sample(const Campaign& c, const LunarModels& m, std::size_t index, const std::atomic<bool>* cancel) {
  return fly_scenario(c, m, lunar_inputs(c.sample(index)), index, cancel, true);
}

}  // namespace perilune::lunar
