#pragma once
// `perilune bench`: throughput of this machine for sizing a campaign.
#include <iosfwd>
#include <string>

#include "io/data_path.hpp"

namespace perilune::apps {

// Prints the figures and, if json_path is not empty, writes them as JSON. Returns exit status.
int run_bench(bool quick, const std::string& json_path, const io::DataPath& data, std::ostream& out);

}  // namespace perilune::apps
