#pragma once
// `perilune columns`: a kind's result columns, trajectory variables and stop events as
// Markdown, printed from the kind's own table (docs/reference/results-file.md embeds this output,
// and a test keeps the two equal).
#include <iosfwd>

#include "campaigns/campaign.hpp"

namespace perilune::apps {

// every_column: every column the kind can write (--kind), not only the campaign's.
void print_columns(const campaigns::Campaign& c, std::ostream& out, bool every_column = false);

}  // namespace perilune::apps
