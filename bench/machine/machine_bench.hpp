#pragma once
// `perilune bench`: this machine's throughput for sizing a campaign - the gravity kernel against
// GeographicLib and against the core's FMA peak, simulated days per core-second, stormer_thrust
// against RKF7(8) on a maintained cell, parallel efficiency, and the figures of the bench/
// executables beside the binary. The sections are in sections.hpp; docs/performance.md lists
// the keys of the JSON report.
#include <iosfwd>
#include <string>

#include "io/data_path.hpp"

namespace perilune::machine_bench {

// Prints the figures and, if json_path is not empty, writes them as JSON. Returns exit status.
int run_machine_bench(bool quick, const std::string& json_path, const io::DataPath& data, std::ostream& out);

}  // namespace perilune::machine_bench
