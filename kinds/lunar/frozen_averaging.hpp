#pragma once
// The optional mean-to-osculating correction of frozen seeding ([orbit] frozen_correction =
// "averaged"; reference frozen-orbits.md section 3, "optionally iterate the initial osculating
// elements until elements averaged over a propagated month match the target").
//
// Frozen seeding (kinds/common/frozen_seeding.hpp) gives mean elements (a, e, I, w) of the
// averaged theory and, by default, flies them as osculating elements. Here, per grid point:
// fly the campaign's own force model without maintenance for `window_days` from the
// osculating guess x, average the osculating a, e cos w, e sin w and I (lunar equator of
// epoch) over the window on a uniform 60 s grid, and update x <- x - (average - target), a
// fixed-point iteration: the window is short against the libration period of the e-vector
// (months to years), so the average is the mean state plus the short- and mid-period terms,
// which the update cancels. Stops when the averaged e-vector is within `e_tolerance` of the
// target (and a within 1 m, I within 1e-4 deg) or after max_iterations (then logged, not
// fatal: the best guess is flown). The converged offset osculating - mean is added to every
// sample of the grid point, so dispersions stay offsets around the corrected state.
// Accuracy: the residual printed in the log (typically 1e-6 in e after 3-4 flights).
#include <atomic>
#include <iosfwd>
#include <string>

#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "models/frozen/averaged_zonal_hill.hpp"

namespace perilune::lunar {

struct FrozenCorrectionSpec {
  double window_days = 30.0;
  int max_iterations = 6;
  double e_tolerance = 1e-6;
};

// Averaged osculating elements (a km, e cos w, e sin w, I deg) of an uncontrolled flight of
// `s` over window_days (NaN if it impacts first).
struct AveragedElements {
  double a_km, ex, ey, i_deg;
};
AveragedElements averaged_elements(const campaigns::Campaign& c, const LunarModels& m, const LunarInputs& s,
                                   double window_days);

// Applies the correction to every frozen-seeded sample of c (after kinds::seed_frozen with the
// same theory and branch).
void correct_frozen_by_averaging(campaigns::Campaign& c, const LunarModels& m, const models::AveragedZonalHill& theory,
                                 const std::string& branch, const FrozenCorrectionSpec& spec, std::ostream& log,
                                 const std::atomic<bool>* cancel);

}  // namespace perilune::lunar
