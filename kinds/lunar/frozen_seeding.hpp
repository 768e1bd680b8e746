#pragma once
// Frozen seeding of lunar campaigns ([orbit] frozen = true): for every sample with
// orbit.frozen = 1, e and argp are replaced by a frozen orbit of the averaged zonal + Hill
// theory at the sample's a and i (models/frozen/averaged_zonal_hill.hpp); a dispersion of e
// or argp becomes an offset around the frozen value. The mean elements are used as
// osculating ones at the stated phase (the study's convention, reference section 3).
// Branch ([orbit] frozen_branch): "lowest_e" (default) among the non-impact frozen orbits,
// or the lowest-e one with argp 90 or 270. No frozen orbit at (a, i) (the gaps of the e-I
// diagram) is a CampaignError naming the key, a and i.
#include <iosfwd>

#include "campaigns/campaign.hpp"
#include "kinds/lunar/lunar_models.hpp"

namespace perilune::lunar {

void seed_frozen(campaigns::Campaign& c, const LunarModels& m, std::ostream& log);

}  // namespace perilune::lunar
