#pragma once
// What one sample produces: one row of /results and one row of each /trajectories variable,
// in the layout of its kind's io::ResultSchema (the row the results writer stores).
#include <cstdint>
#include <string>
#include <vector>

#include "io/result_schema.hpp"

namespace perilune::io {

// /results/status: the contract's enum (pending 0, impact 1, max_duration 2, failed 3) plus
// skipped 4. "impact" is any terminal event of the kind (stop_event says which);
// "max_duration" is a sample that reached the campaign horizon; "skipped" is a candidate of
// grid refinement ([grid] refine) whose neighbours agreed, so it was never flown (final).
enum class SampleStatus : std::int8_t { kPending = 0, kImpact = 1, kMaxDuration = 2, kFailed = 3, kSkipped = 4 };
// A sample flown to its end (impact or the horizon): the rows statistics, sensitivity,
// refinement and the summary use.
inline bool flown_to_end(SampleStatus s) { return s == SampleStatus::kImpact || s == SampleStatus::kMaxDuration; }

struct SampleRow {
  std::size_t index = 0;
  SampleStatus status = SampleStatus::kPending;
  std::string stop_event;          // which event ended the sample ("" when unknown: format 1)
  std::string message;             // why a sample failed
  double wall_seconds = 0.0;
  std::vector<double> values;      // the kind's columns in schema order (ResultSchema::offset)
  std::vector<std::vector<float>> trajectory;  // [variable][n_out], NaN after the end

  double get(const ResultSchema& s, const std::string& column) const { return values.at(s.offset(column)); }
  void set(const ResultSchema& s, const std::string& column, double v) { values.at(s.offset(column)) = v; }
};

}  // namespace perilune::io
