#pragma once
// `perilune columns`: a kind's result columns, trajectory variables and stop events as
// Markdown, printed from the kind's own table (docs/results-format.md embeds this output,
// and a test keeps the two equal).
#include <iosfwd>

#include "campaigns/campaign.hpp"

namespace perilune::apps {

void print_columns(const campaigns::Campaign& c, std::ostream& out);

}  // namespace perilune::apps
