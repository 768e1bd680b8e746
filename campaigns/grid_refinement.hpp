#pragma once
// Adaptive refinement of grid maps: [grid] refine = { value = "lifetime_days", levels = 2,
// threshold = 0.1, axes = ["orbit.i_deg"] }.
//
// The base grid is level 0. Level L (1..levels) halves the spacing of every refined axis
// again: its candidates are the midpoints of the level-(L-1) edges along one refined axis
// (the other axes at base-grid values). A candidate is flown when its two neighbours along
// that axis were both flown and disagree:
//   - their class differs: status (impact / max_duration), or any of the kind's proportions
//     (lunar: impacted with fuel left), or
//   - |v1 - v2| > threshold * max(|v1|, |v2|) for the column `value`.
// Otherwise it is written as status "skipped" (final, never flown), and so are its own
// descendants, since their neighbours include it. Edge bisection along one axis at a time:
// it locates a boundary crossing the refined axes to base step / 2^levels where it crosses
// an edge the base grid already sees; a band narrower than the base step that falls between
// two agreeing grid points is invisible to it, as to any refinement from corners.
//
// Candidates are samples base_sample_count() ... sample_count() - 1, level by level, then
// axis, then row-major; the runner flies level L after level L-1 is final (resume picks up
// the level it stopped in; shards fly the base grid and leave the candidates pending, and a
// --resume of the merged file flies the levels).
#include <cstddef>
#include <vector>

#include "campaigns/campaign.hpp"
#include "io/result_schema.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

class CampaignParser;

// Every candidate of every level (Campaign::refine_slots), from c.grid and c.refine.
std::vector<RefineSlot> refinement_slots(const Campaign& c);

// Sample indices of the level-L candidates, and for each whether it is to be flown, given
// the final rows so far (by sample index; nullptr where none). Rows of levels < L decide.
struct LevelPlan {
  std::vector<std::size_t> fly, skip;
};
LevelPlan plan_refinement_level(const Campaign& c, int level, const std::vector<const io::SampleRow*>& by_index,
                                const io::ResultSchema& schema);

}  // namespace perilune::campaigns
