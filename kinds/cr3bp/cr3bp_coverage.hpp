#pragma once
// The cr3bp kind's feed of [coverage] (kinds/common/coverage_section.hpp): a Poincare-map
// sample whose last recorded crossing k is perpendicular is a symmetric periodic orbit of
// period T = 2 t_k (reference coverage-visibility.md, section 1: orbit (a) with k = 5). One
// period is the forward arc to t_k, sampled at a step dividing T (coverage.step_tu or less),
// plus its mirror (x, -y, z)(T - t); longer spans repeat that period
// (coverage.periods; the orbit is unstable, so it is not propagated further). N satellites
// on that orbit are phased by T / N (satellite j at state s((t + j T / N) mod T)) and seen in
// the Moon frame of time t (kinds/cr3bp/moon_frame.hpp), positions relative to the Moon in km
// (DU = system.du_km). TU = sqrt(DU^3 / GM) (4.342480 d at the defaults, the reference's
// choice).
#include <atomic>
#include <optional>

#include "kinds/cr3bp/cr3bp_flight.hpp"
#include "models/coverage/visibility.hpp"

namespace perilune::cr3bp {

// The constellation's Moon-frame tracks of one flown map sample, or nothing when the sample did
// not reach its last crossing (an impact, an escape): coverage is then left blank.
std::optional<models::coverage::SampledConstellation> cr3bp_constellation(const Cr3bpSettings& settings,
                                                                          const Cr3bpInputs& in, const Cr3bpOutcome& map,
                                                                          const std::atomic<bool>* cancel);

}  // namespace perilune::cr3bp
