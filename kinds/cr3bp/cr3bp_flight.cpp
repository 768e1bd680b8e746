#include "kinds/common/propagation_status.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "kinds/cr3bp/cr3bp_recorder.hpp"

namespace perilune::cr3bp {
namespace {

using models::Cr3bpDynamics;
using State = Cr3bpDynamics::State;

}  // namespace

const std::vector<Cr3bpTrajectoryVariable>& cr3bp_trajectory_table() {
  static const std::vector<Cr3bpTrajectoryVariable> t = {
      {"x", "DU", "synodic x (barycentric, +x Earth to Moon)"},
      {"y", "DU", "synodic y"},
      {"z", "DU", "synodic z (along the orbital angular momentum)"},
      {"vx", "DU/TU", "synodic velocity x"},
      {"vy", "DU/TU", "synodic velocity y"},
      {"vz", "DU/TU", "synodic velocity z"},
      {"jacobi", "DU^2/TU^2", "modified Jacobi value 2 Omega + 2 a.r - v^2 with the thrust then on"},
      {"dist_moon_km", "km", "distance from the Moon's centre"},
      {"dist_earth_km", "km", "distance from the Earth's centre"},
      {"alpha_deg", "degree", "in-plane thrust angle then flown (the rule flips its sign)"},
  };
  return t;
}

State poincare_start(const Cr3bpInputs& in) {
  const Eigen::Vector3d r(in.x0, 0.0, 0.0);
  const double d_e = std::abs(in.x0 + in.mu) * in.du_km, d_m = std::abs(in.x0 - 1 + in.mu) * in.du_km;
  if (d_e <= in.r_earth_km || d_m <= in.r_moon_km)
    throw std::domain_error("x0 = " + std::to_string(in.x0) + " DU lies inside the " + (d_e <= in.r_earth_km ? "Earth" : "Moon"));
  const double radicand = 2.0 * Cr3bpDynamics::omega(in.mu, r) - in.c0;
  if (!(radicand >= 0.0))
    throw std::domain_error("x0 = " + std::to_string(in.x0) + " DU lies in the forbidden region of C0 = " + std::to_string(in.c0) +
                            " (2 Omega - C0 = " + std::to_string(radicand) + ")");
  State y = State::Zero();
  y[0] = in.x0;
  y[4] = (in.ydot_sign < 0 ? -1.0 : 1.0) * std::sqrt(radicand);
  return y;
}

Cr3bpOutcome fly_cr3bp(const Cr3bpSettings& settings, const Cr3bpInputs& in, const FlightOptions& o,
                       const std::atomic<bool>* cancel) {
  const auto wall0 = std::chrono::steady_clock::now();
  Cr3bpOutcome r;
  const double deg = M_PI / 180.0;
  Cr3bpDynamics dyn(in.mu);
  dyn.set_thrust(in.a_lt, in.alpha_deg * deg, in.beta_deg * deg);
  State y0;
  if (settings.initial_mode == "state") {
    y0 << in.x, in.y, in.z, in.vx, in.vy, in.vz;
  } else {
    try {
      y0 = poincare_start(in);
    } catch (const std::domain_error& e) {
      r.status = io::SampleStatus::kImpact;  // ended at t = 0: no trajectory from here
      r.stop_event = "forbidden_start";
      r.message = e.what();
      r.end_tu = 0.0;
      r.lifetime_days = 0.0;
      return r;
    }
  }
  r.y0 = y0;
  const Eigen::Vector3d v0 = y0.segment<3>(3);
  r.c0 = 2.0 * Cr3bpDynamics::omega(in.mu, y0.head<3>()) - v0.squaredNorm();
  r.jacobi_initial = dyn.jacobi(y0);

  models::Cr3bpLog log;
  log.jacobi_reference = r.jacobi_initial;
  double dmin_moon = (y0.head<3>() - dyn.moon()).norm(), dmin_earth = (y0.head<3>() - dyn.earth()).norm();
  models::CrossingDetector crossing(dyn, log, settings.rule, static_cast<int>(in.flip_crossing), o.stop_after_crossings);
  models::ClosestApproachDetector near_moon(dyn.moon(), dmin_moon), near_earth(dyn.earth(), dmin_earth);
  models::SurfaceDetector moon_surface(dyn.moon(), in.r_moon_km / in.du_km), earth_surface(dyn.earth(), in.r_earth_km / in.du_km);
  models::EscapeDetector escape(in.escape_radius_du);
  models::Cr3bpDetector* detectors[] = {&crossing, &near_moon, &near_earth, &moon_surface, &earth_surface, &escape};
  const char* stop_names[] = {"crossings", "", "", "impact_moon", "impact_earth", "escape"};
  Cr3bpRecorder rec(dyn, log, in, o);
  engine::StepHandler<6, 3>* handlers[] = {&rec};

  const double tu = in.tu_s();
  const double t_end = std::isnan(o.t_end_tu) ? in.max_days * 86400.0 / tu : o.t_end_tu;
  engine::PropagatorSettings ps;
  ps.tolerance = in.tolerance;
  ps.event_time_tol = 1e-11;
  ps.initial_step = 1e-3;
  ps.max_steps = static_cast<long>(in.max_steps);
  ps.cancel = cancel;
  engine::Propagator<engine::Rkf78Tableau, Cr3bpDynamics> prop(ps);
  const auto out = prop.run(dyn, 0.0, y0, t_end, detectors, handlers);
  r.n_steps = out.stats.n_steps;
  r.n_evals = out.stats.n_evals;
  const kinds::StopOutcome stop = kinds::stop_outcome(out, [&](int detector) -> kinds::StopOutcome {
    return {detector == 0 ? io::SampleStatus::kMaxDuration : io::SampleStatus::kImpact, stop_names[detector], ""};
  });
  r.status = stop.status;
  r.stop_event = stop.stop_event;
  r.message = stop.message;
  if (r.status == io::SampleStatus::kPending) return r;
  r.y_end = out.y;
  r.end_tu = out.t;
  r.lifetime_days = out.t * tu / 86400.0;
  r.crossings = log.crossings;
  dmin_moon = std::min(dmin_moon, (out.y.head<3>() - dyn.moon()).norm());
  dmin_earth = std::min(dmin_earth, (out.y.head<3>() - dyn.earth()).norm());
  r.dmin_moon_km = dmin_moon * in.du_km - in.r_moon_km;
  r.dmin_earth_km = dmin_earth * in.du_km - in.r_earth_km;
  r.jacobi_error_max = rec.jacobi_error();
  const double a_phys = in.mass_accel_mps2 > 0 ? in.mass_accel_mps2 : in.a_lt * in.du_km * 1e3 / (tu * tu);
  r.mass_ratio_final = std::exp(-a_phys * out.t * tu / (in.exhaust_kms * 1e3));
  r.trajectory = std::move(rec.trajectory());
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace perilune::cr3bp
