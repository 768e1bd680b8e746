#include "kinds/lunar/frozen_averaging.hpp"

#include <cmath>
#include <limits>
#include <ostream>

#include "kinds/common/frozen_seeding.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "models/constants.hpp"

namespace perilune::lunar {
namespace {

using models::LunarDynamics;

// Sums the osculating elements at t = k dt on the dense output of every step.
class ElementAverager final : public engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim> {
 public:
  ElementAverager(const LunarDynamics& d, double dt) : d_(d), dt_(dt) {}
  void on_step(const engine::HermiteSegment<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>& seg) override {
    for (; next_ * dt_ <= seg.t1; ++next_) {
      const double t = next_ * dt_;
      if (t < seg.t0) continue;
      const models::OsculatingDetail o = d_.osculating_equatorial(seg(t));
      sum_a_ += o.el.a;
      sum_x_ += o.el.e * std::cos(o.el.argp);
      sum_y_ += o.el.e * std::sin(o.el.argp);
      sum_i_ += o.el.i;
      ++n_;
    }
  }
  AveragedElements mean() const {
    const double n = static_cast<double>(n_);
    return {sum_a_ / n, sum_x_ / n, sum_y_ / n, sum_i_ / n / models::constants::kDeg};
  }

 private:
  const LunarDynamics& d_;
  double dt_;
  long next_ = 0, n_ = 0;
  double sum_a_ = 0, sum_x_ = 0, sum_y_ = 0, sum_i_ = 0;
};

}  // namespace

AveragedElements averaged_elements(const campaigns::Campaign& c, const LunarModels& m, const LunarInputs& s,
                                   double window_days) {
  LunarInputs in = s;
  in.max_days = window_days;
  ScenarioSetup setup(c, m, in, 0, true);
  const double T = setup.dyn.units().time_s;
  ElementAverager avg(setup.dyn, 60.0 / T);
  engine::StepHandler<LunarDynamics::kDim, LunarDynamics::kSecondOrderDim>* handlers[] = {&avg};
  const auto out = propagate(m.settings().method, m.settings().stormer_order, setup.settings, setup.fixed_step, setup.dyn, setup.y0, setup.t_end,
                             setup.detectors, handlers);
  if (out.status != engine::PropagationStatus::kReachedEnd) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  return avg.mean();
}

void correct_frozen_by_averaging(campaigns::Campaign& c, const LunarModels& m, const models::AveragedZonalHill& theory,
                                 const std::string& branch, const FrozenCorrectionSpec& spec, std::ostream& log,
                                 const std::atomic<bool>* cancel) {
  const std::size_t kf = lunar_key_index("orbit.frozen"), ka = lunar_key_index("orbit.a_km"), ki = lunar_key_index("orbit.i_deg");
  const std::size_t ke = lunar_key_index("orbit.e"), kw = lunar_key_index("orbit.argp_deg");
  const std::size_t N = c.dispersion.samples_per_point;
  const double deg = models::constants::kDeg;
  for (std::size_t g = 0; g < c.grid_point_count(); ++g) {
    if (cancel && cancel->load()) return;
    // The target: the frozen orbit at the grid point's nominal a and i.
    const campaigns::Scenario nominal = c.grid_point(g);
    if (nominal[kf] != 1.0) continue;
    const std::optional<kinds::FrozenMean> fm = kinds::frozen_mean_elements(theory, nominal[ka], nominal[ki], branch);
    if (!fm) continue;  // seed_frozen has already refused a gap
    const double e_mean = fm->e, w_mean = fm->argp_deg;
    const double a_t = nominal[ka], i_t = nominal[ki];
    const double ex_t = e_mean * std::cos(w_mean * deg), ey_t = e_mean * std::sin(w_mean * deg);
    LunarInputs x = lunar_inputs(nominal);
    x.frozen = 0.0;
    double a = a_t, ex = ex_t, ey = ey_t, inc = i_t;
    const double window = std::min(spec.window_days, x.max_days);
    bool converged = false;
    for (int it = 1; it <= spec.max_iterations && !converged; ++it) {
      x.a_km = a;
      x.i_deg = inc;
      x.e = std::hypot(ex, ey);
      x.argp_deg = std::atan2(ey, ex) / deg;
      if (x.argp_deg < 0) x.argp_deg += 360.0;
      const AveragedElements av = averaged_elements(c, m, x, window);
      if (!std::isfinite(av.a_km)) {
        log << "frozen correction, grid point " << g << ": the averaging flight impacted within " << window
            << " days; flying the mean elements as osculating\n";
        a = a_t, ex = ex_t, ey = ey_t, inc = i_t;
        break;
      }
      const double ra = av.a_km - a_t, rx = av.ex - ex_t, ry = av.ey - ey_t, ri = av.i_deg - i_t;
      log << "frozen correction, grid point " << g << ", flight " << it << " (" << window << " d): averaged - target: a "
          << ra * 1e3 << " m, e-vector (" << rx << ", " << ry << "), i " << ri << " deg\n";
      converged = std::hypot(rx, ry) < spec.e_tolerance && std::abs(ra) < 1e-3 && std::abs(ri) < 1e-4;
      if (converged) break;
      a -= ra, ex -= rx, ey -= ry, inc -= ri;
    }
    if (!converged) log << "frozen correction, grid point " << g << ": not converged in " << spec.max_iterations << " flights; flying the last guess\n";
    // Offset osculating - mean, applied to every sample of the grid point.
    const double da = a - a_t, dx = ex - ex_t, dy = ey - ey_t, di = inc - i_t;
    log << "frozen correction, grid point " << g << ": osculating = mean + (a " << da * 1e3 << " m, e-vector (" << dx << ", "
        << dy << "), i " << di << " deg)\n";
    for (std::size_t j = 0; j < N; ++j) {
      const std::size_t k = g * N + j;
      const campaigns::Scenario s = c.sample(k);
      if (s[kf] != 1.0) continue;
      const double sx = s[ke] * std::cos(s[kw] * deg) + dx, sy = s[ke] * std::sin(s[kw] * deg) + dy;
      double w = std::atan2(sy, sx) / deg;
      if (w < 0) w += 360.0;
      c.overrides[k].push_back({ka, s[ka] + da});
      c.overrides[k].push_back({ki, s[ki] + di});
      c.overrides[k].push_back({ke, std::hypot(sx, sy)});
      c.overrides[k].push_back({kw, w});
    }
  }
}

}  // namespace perilune::lunar
