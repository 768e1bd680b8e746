#include "kinds/cr3bp/cr3bp_coverage.hpp"

#include <cmath>

#include "kinds/cr3bp/moon_frame.hpp"

namespace perilune::cr3bp {

std::optional<models::coverage::SampledConstellation> cr3bp_constellation(const Cr3bpSettings& settings,
                                                                          const Cr3bpInputs& in, const Cr3bpOutcome& map,
                                                                          const std::atomic<bool>* cancel) {
  if (map.stop_event != "crossings" || map.crossings.size() < static_cast<std::size_t>(settings.crossings)) return std::nullopt;
  const double half = map.crossings.back().t;
  const std::size_t sats = static_cast<std::size_t>(settings.coverage.satellites);
  // n samples per period, a multiple of 2 N: the mirror and every phase land on samples.
  const std::size_t unit = 2 * sats;
  const std::size_t n = unit * static_cast<std::size_t>(std::ceil(2.0 * half / in.coverage_step_tu / static_cast<double>(unit)));
  const double dt = 2.0 * half / static_cast<double>(n);
  std::vector<models::Cr3bpState> states;
  FlightOptions o;
  o.stop_after_crossings = settings.crossings;
  o.n_out = n / 2 + 1;
  o.out_step_tu = dt;
  o.states = &states;
  const Cr3bpOutcome again = fly_cr3bp(settings, in, o, cancel);
  if (again.status == io::SampleStatus::kPending) return std::nullopt;  // cancelled
  // The last sample falls at t_k itself: the crossing ends the flight there, so take the
  // crossing state when the dense samples stop short of it.
  if (states.size() + 1 == o.n_out) states.push_back(again.y_end);
  if (states.size() < o.n_out) return std::nullopt;
  std::vector<Eigen::Vector3d> synodic(n);  // offsets from the Moon, km, over one period
  for (std::size_t k = 0; k < n; ++k) {
    const bool forward = k <= n / 2;
    const models::Cr3bpState& y = states[forward ? k : n - k];
    synodic[k] = Eigen::Vector3d(y[0] - (1.0 - in.mu), forward ? y[1] : -y[1], y[2]) * in.du_km;
  }
  MoonFrameGeometry g;
  const double deg = M_PI / 180.0;
  g.inclination_rad = in.coverage_moon_orbit_inclination_deg * deg;
  g.obliquity_rad = in.coverage_obliquity_deg * deg;
  g.phase_rad = in.coverage_phase_deg * deg;
  const std::size_t total = static_cast<std::size_t>(std::llround(in.coverage_periods)) * n;
  models::coverage::SampledConstellation c;
  c.t0_days = 0.0;
  c.dt_days = dt * in.tu_s() / 86400.0;
  c.r_km.assign(sats, std::vector<Eigen::Vector3d>(total));
  for (std::size_t j = 0; j < sats; ++j)
    for (std::size_t k = 0; k < total; ++k)
      c.r_km[j][k] = moon_frame_position(synodic[(k + j * n / sats) % n], static_cast<double>(k) * dt, g);
  return c;
}

}  // namespace perilune::cr3bp
