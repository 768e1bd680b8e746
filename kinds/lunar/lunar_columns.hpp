#pragma once
// The lunar kind's table of result columns and trajectory variables: the one place each is
// declared (name, HDF5 type, units, description, and how a LunarOutcome fills it). The
// results file, the reader, merge, summary and docs/results-format.md follow from it.
#include <string>
#include <vector>

#include "io/result_schema.hpp"
#include "io/sample_row.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_inputs.hpp"

namespace perilune::lunar {

enum class TrajectoryVar { kAltitude, kA, kE, kI, kRaan, kArgp, kMass, kThrusting, kX, kY, kZ, kLit, kPeriapsisAlt, kApoapsisAlt };
struct LunarTrajectoryVariable {
  const char* name;
  const char* units;
  const char* description;
  TrajectoryVar var;
};
const std::vector<LunarTrajectoryVariable>& lunar_trajectory_table();
TrajectoryVar trajectory_var(const std::string& name);  // std::out_of_range when unknown

// max_maneuvers > 0 (law "deadband") adds the per-burn columns maneuver_* [n, max_maneuvers].
io::ResultSchema lunar_schema(const HistogramSpec& histogram, int max_maneuvers = 0);
io::SampleRow to_row(const LunarOutcome& o, const io::ResultSchema& schema);

}  // namespace perilune::lunar
