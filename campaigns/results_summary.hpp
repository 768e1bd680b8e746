#pragma once
// A results file as text (`perilune summary`, and the end of `perilune run`): the samples'
// statuses, the first rows of the columns the kind marks `summary` with the inputs that vary,
// the campaign-wide statistics with their 95 % intervals (metrics, proportions, the
// Kaplan-Meier median of the survival column), the Sobol' indices and the analysis tables.
// Read in blocks of samples, so a file of any size prints in bounded memory.
#include <cstddef>
#include <filesystem>
#include <iosfwd>

#include "campaigns/campaign.hpp"

namespace perilune::campaigns {

// `c`: the campaign the file was written from (campaign_of_file).
void print_summary(const std::filesystem::path& file, const Campaign& c, std::ostream& out, std::size_t max_rows = 40);

}  // namespace perilune::campaigns
