// Capture and escape with thrust (reference section 3), as one sample of kind cr3bp in
// [initial] mode = "capture":
//   1. arrival at a periselene (altitude, ballistic C, position angle and sense as keys);
//   2. capture: thrust at capture.alpha_deg for capture.days (the gateways closed when C is
//      above both gateway values: capture_trapped); closest approach recorded;
//   3. escape burn at escape.alpha_deg: admissible when C_L1 < C_ph3 < C_L2 (L2 open, L1
//      closed); flown with thrust until it exits through L2 (x = x_L2 outward) and then
//      crosses the cut-off line x cos a + y sin a = (C_ph3 - C_L2,ballistic) / (2 a_lt), where
//      the thrust is cut (C_ph4 = C_L2,ballistic: the gate closes behind it); ballistic
//      afterwards to the escape sphere or escape.days.
// Every switch changes C by the jump rule, which the Jacobi check follows.
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "kinds/common/propagation_status.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"
#include "kinds/cr3bp/cr3bp_recorder.hpp"
#include "models/cr3bp/equilibria.hpp"

namespace perilune::cr3bp {
namespace {

// x = x_L2 crossed outward (x' > 0): the craft leaves through the L2 neck.
class ExitThroughL2 final : public models::Cr3bpDetector {
 public:
  ExitThroughL2(double x_l2, double& t_exit) : x_(x_l2), t_(t_exit) {}
  double g(double, const State& y) override { return y[0] - x_; }
  engine::EventAction on_event(double t, const State& y) override {
    if (y[3] > 0 && std::isnan(t_)) t_ = t;
    return engine::EventAction::kContinue;
  }

 private:
  double x_;
  double& t_;
};

// The cut-off line, armed once the craft has exited through L2: thrust off there.
class CutOff final : public models::Cr3bpDetector {
 public:
  CutOff(Cr3bpDynamics& d, models::Cr3bpLog& log, double alpha, double distance, const double& t_exit, double& t_cut)
      : d_(d), log_(log), n_(std::cos(alpha), std::sin(alpha), 0.0), dist_(distance), t_exit_(t_exit), t_cut_(t_cut) {}
  double g(double, const State& y) override { return n_.dot(y.head<3>()) - dist_; }
  engine::EventAction on_event(double t, const State& y) override {
    if (std::isnan(t_exit_) || !std::isnan(t_cut_)) return engine::EventAction::kContinue;
    t_cut_ = t;
    const Eigen::Vector3d before = d_.thrust();
    d_.set_thrust(0.0, d_.alpha(), d_.beta());
    log_.jacobi_reference += 2.0 * (d_.thrust() - before).dot(y.head<3>());
    return engine::EventAction::kContinue;
  }

 private:
  Cr3bpDynamics& d_;
  models::Cr3bpLog& log_;
  Eigen::Vector3d n_;
  double dist_;
  const double& t_exit_;
  double& t_cut_;
};

}  // namespace

State capture_start(const Cr3bpInputs& in) {
  const double th = in.capture_angle_deg * M_PI / 180.0;
  const Eigen::Vector3d e(std::cos(th), std::sin(th), 0.0);
  const Eigen::Vector3d r = Eigen::Vector3d(1.0 - in.mu, 0, 0) + (in.r_moon_km + in.capture_altitude_km) / in.du_km * e;
  const double v2 = 2.0 * Cr3bpDynamics::omega(in.mu, r) - in.capture_c;
  if (!(v2 > 0))
    throw std::domain_error("no periselene with C = " + std::to_string(in.capture_c) + " at altitude " +
                            std::to_string(in.capture_altitude_km) + " km (2 Omega - C = " + std::to_string(v2) + ")");
  State y = State::Zero();
  y.head<3>() = r;
  y.segment<3>(3) = (in.capture_sense < 0 ? -1.0 : 1.0) * std::sqrt(v2) * Eigen::Vector3d(-e.y(), e.x(), 0.0);
  return y;
}

namespace {

// One capture-and-escape sample: the state both phases share (dynamics, Jacobi log, closest
// approaches, recorder) and one method per phase.
class CaptureEscapeFlight {
 public:
  CaptureEscapeFlight(const Cr3bpInputs& in, const FlightOptions& o, const std::atomic<bool>* cancel, const State& y0)
      : in_(in), tu_(in.tu_s()), day_(86400.0 / tu_), dyn_(in.mu), y0_(y0), dmin_moon_((y0.head<3>() - dyn_.moon()).norm()),
        dmin_earth_((y0.head<3>() - dyn_.earth()).norm()), near_moon_(dyn_.moon(), dmin_moon_), near_earth_(dyn_.earth(), dmin_earth_),
        moon_surface_(dyn_.moon(), in.r_moon_km / in.du_km), earth_surface_(dyn_.earth(), in.r_earth_km / in.du_km),
        escape_(in.escape_radius_du), rec_(dyn_, log_, in, o) {
    ps_.tolerance = in.tolerance;
    ps_.event_time_tol = 1e-11;
    ps_.initial_step = 1e-3;
    ps_.max_steps = static_cast<long>(in.max_steps);
    ps_.cancel = cancel;
    a_phys_ = in.mass_accel_mps2 > 0 ? in.mass_accel_mps2 : in.a_lt * in.du_km * 1e3 / (tu_ * tu_);
  }

  // Phase 1: thrust at capture.alpha_deg for capture.days. False when the sample ended there.
  bool capture(Cr3bpOutcome& r) {
    const double a_cap = in_.capture_alpha_deg * kDeg;
    dyn_.set_thrust(in_.a_lt, a_cap, 0.0);
    r.y0 = y0_;
    r.c0 = 2.0 * Cr3bpDynamics::omega(in_.mu, y0_.head<3>()) - y0_.segment<3>(3).squaredNorm();
    r.jacobi_initial = dyn_.jacobi(y0_);
    const auto g_cap = models::gateways(in_.mu, models::in_plane_thrust(in_.a_lt, a_cap));
    const auto l1c = models::gateway(g_cap, "L1"), l2c = models::gateway(g_cap, "L2");
    r.capture_trapped = l1c && l2c && r.jacobi_initial > std::max(l1c->jacobi, l2c->jacobi) ? 1.0 : 0.0;
    log_.jacobi_reference = r.jacobi_initial;
    t1_ = in_.capture_days * day_;
    models::Cr3bpDetector* dets[] = {&near_moon_, &near_earth_, &moon_surface_, &earth_surface_, &escape_};
    const char* names[] = {"", "", "impact_moon", "impact_earth", "escape_during_capture"};
    engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps_);
    const auto out = prop.run(dyn_, 0.0, y0_, t1_, dets, handlers_);
    r.capture_dmin_moon_km = std::min(dmin_moon_, (out.y.head<3>() - dyn_.moon()).norm()) * in_.du_km - in_.r_moon_km;
    if (finish(out, names, r)) return true;
    r.burn_days = r.lifetime_days;
    r.mass_ratio_final = std::exp(-a_phys_ * r.end_tu * tu_ / (in_.exhaust_kms * 1e3));
    return false;
  }

  // Phase 2: escape burn at escape.alpha_deg, exit through L2, cut-off, ballistic escape.
  void escape(Cr3bpOutcome& r) {
    const double a_out = in_.escape_alpha_deg * kDeg;
    const State y2 = r.y_end;
    const Eigen::Vector3d before = dyn_.thrust();
    dyn_.set_thrust(in_.a_lt, a_out, 0.0);
    log_.jacobi_reference += 2.0 * (dyn_.thrust() - before).dot(y2.head<3>());
    r.escape_jacobi = dyn_.jacobi(y2);
    const auto g_out = models::gateways(in_.mu, models::in_plane_thrust(in_.a_lt, a_out));
    const auto l1o = models::gateway(g_out, "L1"), l2o = models::gateway(g_out, "L2");
    r.escape_admissible = l1o && l2o && l1o->jacobi < r.escape_jacobi && r.escape_jacobi < l2o->jacobi ? 1.0 : 0.0;
    const auto l2_ballistic = models::gateway(models::gateways(in_.mu, Eigen::Vector3d::Zero()), "L2");
    double t_exit = std::nan(""), t_cut = std::nan("");
    double dmin_escape = (y2.head<3>() - dyn_.moon()).norm();
    models::ClosestApproachDetector near_moon_escape(dyn_.moon(), dmin_escape);
    ExitThroughL2 exit(l2o ? l2o->r.x() : l2_ballistic->r.x(), t_exit);
    const double dist = in_.a_lt > 0 ? (r.escape_jacobi - l2_ballistic->jacobi) / (2.0 * in_.a_lt) : 0.0;
    CutOff cut(dyn_, log_, a_out, dist, t_exit, t_cut);
    models::Cr3bpDetector* dets[] = {&near_moon_, &near_earth_, &near_moon_escape, &exit, &cut, &moon_surface_, &earth_surface_, &escape_};
    const char* names[] = {"", "", "", "", "", "impact_moon", "impact_earth", "escape"};
    engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps_);
    const auto out = prop.run(dyn_, t1_, y2, t1_ + in_.escape_days * day_, dets, handlers_);
    if (finish(out, names, r)) {
      r.status = io::SampleStatus::kMaxDuration;
      r.stop_event = "max_days";
    }
    const double burn_end = std::isnan(t_cut) ? r.end_tu : t_cut;
    r.escape_dmin_moon_km = dmin_escape * in_.du_km - in_.r_moon_km;
    r.escape_exit_days = (t_exit - t1_) / day_;
    r.escape_cutoff_days = (t_cut - t1_) / day_;
    if (!std::isnan(t_cut)) r.escape_jacobi_after_cutoff = dyn_.jacobi(r.y_end);
    r.burn_days = burn_end / day_;
    r.mass_ratio_final = std::exp(-a_phys_ * burn_end * tu_ / (in_.exhaust_kms * 1e3));
  }

  // The closest approaches over both phases, the Jacobi check, the trajectory.
  void distances(Cr3bpOutcome& r) {
    r.dmin_moon_km = std::min(dmin_moon_, (r.y_end.head<3>() - dyn_.moon()).norm()) * in_.du_km - in_.r_moon_km;
    r.dmin_earth_km = std::min(dmin_earth_, (r.y_end.head<3>() - dyn_.earth()).norm()) * in_.du_km - in_.r_earth_km;
    r.jacobi_error_max = rec_.jacobi_error();
    r.trajectory = std::move(rec_.trajectory());
  }

 private:
  static constexpr double kDeg = M_PI / 180.0;

  // An arc's end into r; true when the arc reached its end time (the flight goes on).
  bool finish(const engine::PropagationOutcome<6>& out, const char* const* names, Cr3bpOutcome& r) const {
    r.n_steps += out.stats.n_steps;
    r.n_evals += out.stats.n_evals;
    r.y_end = out.y;
    r.end_tu = out.t;
    r.lifetime_days = out.t / day_;
    if (out.status == engine::PropagationStatus::kReachedEnd) return true;
    const kinds::StopOutcome stop = kinds::stop_outcome(out, [&](int detector) -> kinds::StopOutcome {
      const std::string name = names[detector];
      return {name == "escape" ? io::SampleStatus::kMaxDuration : io::SampleStatus::kImpact, name, ""};
    });
    r.status = stop.status;
    if (r.status != io::SampleStatus::kPending) {
      r.stop_event = stop.stop_event;
      r.message = stop.message;
    }
    return false;
  }

  const Cr3bpInputs& in_;
  const double tu_, day_;
  Cr3bpDynamics dyn_;
  const State y0_;
  models::Cr3bpLog log_;
  double dmin_moon_, dmin_earth_;
  models::ClosestApproachDetector near_moon_, near_earth_;
  models::SurfaceDetector moon_surface_, earth_surface_;
  models::EscapeDetector escape_;
  Cr3bpRecorder rec_;
  engine::StepHandler<6, 3>* handlers_[1] = {&rec_};
  engine::PropagatorSettings ps_;
  double a_phys_ = 0.0, t1_ = 0.0;
};

}  // namespace

Cr3bpOutcome fly_capture_escape(const Cr3bpInputs& in, const FlightOptions& o, const std::atomic<bool>* cancel) {
  const auto wall0 = std::chrono::steady_clock::now();
  Cr3bpOutcome r;
  State y0;
  try {
    y0 = capture_start(in);
  } catch (const std::domain_error& e) {
    r.status = io::SampleStatus::kImpact;
    r.stop_event = "forbidden_start";
    r.message = e.what();
    r.end_tu = r.lifetime_days = 0.0;
    return r;
  }
  CaptureEscapeFlight flight(in, o, cancel, y0);
  if (flight.capture(r)) flight.escape(r);
  flight.distances(r);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace perilune::cr3bp
