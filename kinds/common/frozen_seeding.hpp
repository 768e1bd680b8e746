#pragma once
// Frozen seeding of campaigns, shared by the kinds that fly lunar orbits from elements
// (lunar, hill): for every sample whose `frozen` key is 1, the eccentricity and argument of
// periapsis keys are replaced by a frozen orbit of the averaged zonal + Hill theory at the
// sample's a and i (models/frozen/averaged_zonal_hill.hpp); a dispersion of e or argp becomes
// an offset around the frozen value. The mean elements are used as osculating ones at the
// stated phase (the study's convention, reference section 3). Branch: "lowest_e" among the
// non-impact frozen orbits, or the lowest-e one with argp 90 ("argp_90") or 270 ("argp_270").
// No frozen orbit at (a, i) (a gap of the e-I diagram) is a CampaignError naming the key.
#include <iosfwd>
#include <optional>
#include <string>

#include "campaigns/campaign.hpp"
#include "campaigns/campaign_parser.hpp"
#include "models/frozen/averaged_zonal_hill.hpp"

namespace perilune::kinds {

struct FrozenKeys {
  std::string frozen = "orbit.frozen", a = "orbit.a_km", i = "orbit.i_deg", e = "orbit.e", argp = "orbit.argp_deg";
};

// The frozen orbit (e, argp deg) of `branch` at (a, i), or nothing in a gap.
struct FrozenMean {
  double e, argp_deg;
  bool stable;
};
std::optional<FrozenMean> frozen_mean_elements(const models::AveragedZonalHill& theory, double a_km, double i_deg,
                                               const std::string& branch);

// The `frozen` key's value: true/false, or 0/1 as a number so that [grid] can fly frozen and
// non-frozen side by side (noted for the campaign's errors like every key read).
double parse_frozen_flag(const toml::node& n, campaigns::CampaignParser& p, const std::string& key = "orbit.frozen");

// True when some sample of the campaign asks for seeding.
bool wants_frozen(const campaigns::Campaign& c, const FrozenKeys& keys = {});

void seed_frozen(campaigns::Campaign& c, const models::AveragedZonalHill& theory, const std::string& branch,
                 std::ostream& log, const FrozenKeys& keys = {});

}  // namespace perilune::kinds
