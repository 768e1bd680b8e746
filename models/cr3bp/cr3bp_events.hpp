#pragma once
// Event detectors of a low-thrust CR3BP propagation (reference sections 4-5), each located
// on the dense output and re-stepped exactly by the propagator:
//   x-axis crossing (y = 0, either direction; every one counted, recorded, and the thrust
//     rule applied: alpha -> -alpha at every crossing, once at a given crossing, or never),
//   closest approach to a primary (extremum of |r - r_b|: (r - r_b).v = 0, the minimum kept),
//   impact with a primary's surface, escape through a sphere about the barycentre.
#include <cmath>
#include <limits>
#include <vector>

#include "engine/propagator.hpp"
#include "models/cr3bp/cr3bp_dynamics.hpp"

namespace perilune::models {

using Cr3bpState = Cr3bpDynamics::State;
using Cr3bpDetector = engine::EventDetector<Cr3bpDynamics::kDim>;

enum class ThrustRule { kFlipEveryCrossing, kFlipOnce, kFixed };

struct Crossing {
  double t, x, xdot, ydot;
};

// What the detectors record; the Jacobi reference follows the jump rule at thrust changes.
struct Cr3bpLog {
  std::vector<Crossing> crossings;
  double jacobi_reference = 0.0;  // C expected now: C0 + the jumps 2 (a_new - a_old).r
};

class CrossingDetector final : public Cr3bpDetector {
 public:
  CrossingDetector(Cr3bpDynamics& d, Cr3bpLog& log, ThrustRule rule, int flip_at, int stop_after)
      : d_(d), log_(log), rule_(rule), flip_at_(flip_at), stop_after_(stop_after) {}
  double g(double, const Cr3bpState& y) override { return y[1]; }
  engine::EventAction on_event(double t, const Cr3bpState& y) override {
    log_.crossings.push_back({t, y[0], y[3], y[4]});
    const int k = static_cast<int>(log_.crossings.size());
    const bool flip = rule_ == ThrustRule::kFlipEveryCrossing || (rule_ == ThrustRule::kFlipOnce && k == flip_at_);
    if (flip && d_.a_lt() != 0.0) {
      const Eigen::Vector3d before = d_.thrust();
      d_.set_thrust(d_.a_lt(), -d_.alpha(), d_.beta());
      log_.jacobi_reference += 2.0 * (d_.thrust() - before).dot(y.head<3>());
    }
    return k >= stop_after_ ? engine::EventAction::kStop : engine::EventAction::kContinue;
  }

 private:
  Cr3bpDynamics& d_;
  Cr3bpLog& log_;
  ThrustRule rule_;
  int flip_at_, stop_after_;
};

class ClosestApproachDetector final : public Cr3bpDetector {
 public:
  ClosestApproachDetector(const Eigen::Vector3d& body, double& min_distance) : body_(body), min_(min_distance) {}
  double g(double, const Cr3bpState& y) override { return (y.head<3>() - body_).dot(y.segment<3>(3)); }
  // Every extremum is a candidate: a maximum is never below the minimum that preceded it.
  engine::EventAction on_event(double, const Cr3bpState& y) override {
    min_ = std::min(min_, (y.head<3>() - body_).norm());
    return engine::EventAction::kContinue;
  }

 private:
  Eigen::Vector3d body_;
  double& min_;
};

class SurfaceDetector final : public Cr3bpDetector {
 public:
  SurfaceDetector(const Eigen::Vector3d& body, double radius_du) : body_(body), radius_(radius_du) {}
  double g(double, const Cr3bpState& y) override { return (y.head<3>() - body_).norm() - radius_; }
  engine::EventAction on_event(double, const Cr3bpState&) override { return engine::EventAction::kStop; }
  // A grazing pass below the surface and back within one step must not be missed.
  double max_check() const override { return 1e-3; }

 private:
  Eigen::Vector3d body_;
  double radius_;
};

class EscapeDetector final : public Cr3bpDetector {
 public:
  explicit EscapeDetector(double radius_du) : radius_(radius_du) {}
  double g(double, const Cr3bpState& y) override { return radius_ - y.head<3>().norm(); }
  engine::EventAction on_event(double, const Cr3bpState&) override { return engine::EventAction::kStop; }

 private:
  double radius_;
};

}  // namespace perilune::models
