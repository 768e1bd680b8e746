#pragma once
// What `perilune validate` says about a campaign's dispersions before the run: for each
// dispersed key with a valid range (campaigns/valid_range.hpp), the probability that a draw
// falls outside it, from the distribution's CDF at every grid point's nominal value (the
// largest is reported). Such draws fail without flying (campaigns::invalid_sample).
#include <string>
#include <vector>

#include "campaigns/campaign.hpp"

namespace perilune::campaigns {

struct DispersionRisk {
  std::string key;
  std::string distribution;  // at the grid point where the risk is largest
  double p_below = 0.0, p_above = 0.0;  // P(draw below / above the range) there
  double expected_failures = 0.0;       // summed over every grid point's samples
  std::string message;                  // the warning line, without "warning: "
};

// Risks whose expected number of failing samples is at least 0.01.
std::vector<DispersionRisk> dispersion_risks(const Campaign& c);

}  // namespace perilune::campaigns
