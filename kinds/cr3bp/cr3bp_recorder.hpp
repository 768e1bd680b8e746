#pragma once
// The cr3bp step handler: the modified Jacobi value's departure from its reference (C0 plus
// the jumps at thrust changes, Cr3bpLog) at every step end, and trajectory samples.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "engine/propagator.hpp"
#include "kinds/cr3bp/cr3bp_flight.hpp"

namespace perilune::cr3bp {

using Segment = engine::HermiteSegment<models::Cr3bpDynamics::kDim, models::Cr3bpDynamics::kSecondOrderDim>;
using State = models::Cr3bpDynamics::State;
using models::Cr3bpDynamics;

enum class Cr3bpVar { kX, kY, kZ, kVx, kVy, kVz, kJacobi, kDistMoon, kDistEarth, kAlpha };
inline const std::vector<std::pair<std::string, Cr3bpVar>> kCr3bpVars = {
    {"x", Cr3bpVar::kX}, {"y", Cr3bpVar::kY}, {"z", Cr3bpVar::kZ}, {"vx", Cr3bpVar::kVx}, {"vy", Cr3bpVar::kVy}, {"vz", Cr3bpVar::kVz},
    {"jacobi", Cr3bpVar::kJacobi}, {"dist_moon_km", Cr3bpVar::kDistMoon}, {"dist_earth_km", Cr3bpVar::kDistEarth}, {"alpha_deg", Cr3bpVar::kAlpha}};

// Jacobi error at every step end against the jump-rule reference; trajectory samples.
class Cr3bpRecorder final : public engine::StepHandler<Cr3bpDynamics::kDim, Cr3bpDynamics::kSecondOrderDim> {
 public:
  Cr3bpRecorder(const Cr3bpDynamics& d, const models::Cr3bpLog& log, const Cr3bpInputs& in, const FlightOptions& o)
      : d_(d), log_(log), in_(in), o_(o) {
    for (const std::string& v : o.trajectory)
      for (const auto& [name, var] : kCr3bpVars)
        if (name == v) vars_.push_back(var);
    traj_.assign(vars_.size(), std::vector<float>(o.n_out, std::numeric_limits<float>::quiet_NaN()));
  }
  void on_step(const Segment& seg) override {
    err_ = std::max(err_, std::abs(d_.jacobi(seg.y1) - log_.jacobi_reference));
    while (next_ < o_.n_out) {
      const double t = static_cast<double>(next_) * o_.out_step_tu;
      if (t > seg.t1) break;
      record(next_++, seg(t));
    }
  }
  double jacobi_error() const { return err_; }
  std::vector<std::vector<float>>& trajectory() { return traj_; }

 private:
  void record(std::size_t k, const State& y) {
    if (o_.states) o_.states->push_back(y);
    for (std::size_t v = 0; v < vars_.size(); ++v) {
      double val = 0;
      switch (vars_[v]) {
        case Cr3bpVar::kX: val = y[0]; break;
        case Cr3bpVar::kY: val = y[1]; break;
        case Cr3bpVar::kZ: val = y[2]; break;
        case Cr3bpVar::kVx: val = y[3]; break;
        case Cr3bpVar::kVy: val = y[4]; break;
        case Cr3bpVar::kVz: val = y[5]; break;
        case Cr3bpVar::kJacobi: val = d_.jacobi(y); break;
        case Cr3bpVar::kDistMoon: val = (y.head<3>() - d_.moon()).norm() * in_.du_km; break;
        case Cr3bpVar::kDistEarth: val = (y.head<3>() - d_.earth()).norm() * in_.du_km; break;
        case Cr3bpVar::kAlpha: val = d_.alpha() * 180.0 / M_PI; break;
      }
      traj_[v][k] = static_cast<float>(val);
    }
  }
  const Cr3bpDynamics& d_;
  const models::Cr3bpLog& log_;
  const Cr3bpInputs& in_;
  const FlightOptions& o_;
  std::vector<Cr3bpVar> vars_;
  std::vector<std::vector<float>> traj_;
  std::size_t next_ = 0;
  double err_ = 0.0;
};

}  // namespace perilune::cr3bp
