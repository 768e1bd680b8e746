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

Cr3bpOutcome fly_capture_escape(const Cr3bpInputs& in, const FlightOptions& o, const std::atomic<bool>* cancel) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double deg = M_PI / 180.0, tu = in.tu_s(), day = 86400.0 / tu;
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
  Cr3bpDynamics dyn(in.mu);
  const double a_cap = in.capture_alpha_deg * deg, a_out = in.escape_alpha_deg * deg;
  dyn.set_thrust(in.a_lt, a_cap, 0.0);
  r.y0 = y0;
  r.c0 = 2.0 * Cr3bpDynamics::omega(in.mu, y0.head<3>()) - y0.segment<3>(3).squaredNorm();
  r.jacobi_initial = dyn.jacobi(y0);
  const auto g_cap = models::gateways(in.mu, models::in_plane_thrust(in.a_lt, a_cap));
  const auto l1c = models::gateway(g_cap, "L1"), l2c = models::gateway(g_cap, "L2");
  r.capture_trapped = l1c && l2c && r.jacobi_initial > std::max(l1c->jacobi, l2c->jacobi) ? 1.0 : 0.0;

  models::Cr3bpLog log;
  log.jacobi_reference = r.jacobi_initial;
  double dmin_moon = (y0.head<3>() - dyn.moon()).norm(), dmin_earth = (y0.head<3>() - dyn.earth()).norm();
  models::ClosestApproachDetector near_moon(dyn.moon(), dmin_moon), near_earth(dyn.earth(), dmin_earth);
  models::SurfaceDetector moon_surface(dyn.moon(), in.r_moon_km / in.du_km), earth_surface(dyn.earth(), in.r_earth_km / in.du_km);
  models::EscapeDetector escape(in.escape_radius_du);
  Cr3bpRecorder rec(dyn, log, in, o);
  engine::StepHandler<6, 3>* handlers[] = {&rec};
  engine::PropagatorSettings ps;
  ps.tolerance = in.tolerance;
  ps.event_time_tol = 1e-11;
  ps.initial_step = 1e-3;
  ps.max_steps = static_cast<long>(in.max_steps);
  ps.cancel = cancel;
  auto finish = [&](const engine::PropagationOutcome<6>& out, const char* const* names) {
    r.n_steps += out.stats.n_steps;
    r.n_evals += out.stats.n_evals;
    r.y_end = out.y;
    r.end_tu = out.t;
    r.lifetime_days = out.t / day;
    if (out.status == engine::PropagationStatus::kReachedEnd) return true;  // the arc ended: go on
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
  };
  auto distances = [&] {
    r.dmin_moon_km = std::min(dmin_moon, (r.y_end.head<3>() - dyn.moon()).norm()) * in.du_km - in.r_moon_km;
    r.dmin_earth_km = std::min(dmin_earth, (r.y_end.head<3>() - dyn.earth()).norm()) * in.du_km - in.r_earth_km;
    r.jacobi_error_max = rec.jacobi_error();
    r.trajectory = std::move(rec.trajectory());
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  const double a_phys = in.mass_accel_mps2 > 0 ? in.mass_accel_mps2 : in.a_lt * in.du_km * 1e3 / (tu * tu);

  // Phase 1: capture.
  const double t1 = in.capture_days * day;
  {
    models::Cr3bpDetector* dets[] = {&near_moon, &near_earth, &moon_surface, &earth_surface, &escape};
    const char* names[] = {"", "", "impact_moon", "impact_earth", "escape_during_capture"};
    engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps);
    const auto out = prop.run(dyn, 0.0, y0, t1, dets, handlers);
    r.capture_dmin_moon_km = std::min(dmin_moon, (out.y.head<3>() - dyn.moon()).norm()) * in.du_km - in.r_moon_km;
    if (!finish(out, names)) {
      r.burn_days = r.lifetime_days;
      r.mass_ratio_final = std::exp(-a_phys * r.end_tu * tu / (in.exhaust_kms * 1e3));
      distances();
      return r;
    }
  }
  // Phase 2: escape burn at alpha_out, exit through L2, cut-off, ballistic escape.
  const State y2 = r.y_end;
  {
    const Eigen::Vector3d before = dyn.thrust();
    dyn.set_thrust(in.a_lt, a_out, 0.0);
    log.jacobi_reference += 2.0 * (dyn.thrust() - before).dot(y2.head<3>());
  }
  r.escape_jacobi = dyn.jacobi(y2);
  const auto g_out = models::gateways(in.mu, models::in_plane_thrust(in.a_lt, a_out));
  const auto l1o = models::gateway(g_out, "L1"), l2o = models::gateway(g_out, "L2");
  r.escape_admissible = l1o && l2o && l1o->jacobi < r.escape_jacobi && r.escape_jacobi < l2o->jacobi ? 1.0 : 0.0;
  const auto l2_ballistic = models::gateway(models::gateways(in.mu, Eigen::Vector3d::Zero()), "L2");
  double t_exit = std::nan(""), t_cut = std::nan("");
  double dmin_escape = (y2.head<3>() - dyn.moon()).norm();
  models::ClosestApproachDetector near_moon_escape(dyn.moon(), dmin_escape);
  ExitThroughL2 exit(l2o ? l2o->r.x() : l2_ballistic->r.x(), t_exit);
  const double dist = in.a_lt > 0 ? (r.escape_jacobi - l2_ballistic->jacobi) / (2.0 * in.a_lt) : 0.0;
  CutOff cut(dyn, log, a_out, dist, t_exit, t_cut);
  {
    models::Cr3bpDetector* dets[] = {&near_moon, &near_earth, &near_moon_escape, &exit, &cut, &moon_surface, &earth_surface, &escape};
    const char* names[] = {"", "", "", "", "", "impact_moon", "impact_earth", "escape"};
    engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps);
    const auto out = prop.run(dyn, t1, y2, t1 + in.escape_days * day, dets, handlers);
    if (finish(out, names)) {
      r.status = io::SampleStatus::kMaxDuration;
      r.stop_event = "max_days";
    }
  }
  const double burn_end = std::isnan(t_cut) ? r.end_tu : t_cut;
  r.escape_dmin_moon_km = dmin_escape * in.du_km - in.r_moon_km;
  r.escape_exit_days = (t_exit - t1) / day;
  r.escape_cutoff_days = (t_cut - t1) / day;
  if (!std::isnan(t_cut)) r.escape_jacobi_after_cutoff = dyn.jacobi(r.y_end);
  r.burn_days = burn_end / day;
  r.mass_ratio_final = std::exp(-a_phys * burn_end * tu / (in.exhaust_kms * 1e3));
  distances();
  return r;
}

}  // namespace perilune::cr3bp
