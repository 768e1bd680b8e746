#pragma once
// The lunar kind's table of result columns and trajectory variables: the one place each is
// declared (name, HDF5 type, units, description, and how a LunarOutcome fills it). The
// results file, the reader, merge, summary and docs/reference/results-file.md follow from it.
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

// The columns that apply to a law: every law has the lifetime, the altitudes and the step
// counts; a maintenance law ("liu2022", "deadband") adds the maintenance and fuel columns and
// the altitude histogram; "liu2022" its thrust-arc columns (thrust time, burn count, out of
// band, weights); "deadband" its maneuver summary. max_maneuvers > 0 (law "deadband") adds the
// per-burn columns maneuver_* [n, max_maneuvers]. The default keeps every non-burn column.
bool column_applies(const std::string& column, ControlLaw law);
io::ResultSchema lunar_schema(const HistogramSpec& histogram, int max_maneuvers = 0, ControlLaw law = ControlLaw::kLiu2022);
// Every column of every law, each description saying which laws write it (`perilune columns
// --kind lunar`, the docs' list).
io::ResultSchema lunar_schema_of_every_law(const HistogramSpec& histogram, int max_maneuvers);
io::SampleRow to_row(const LunarOutcome& o, const io::ResultSchema& schema);

}  // namespace perilune::lunar
