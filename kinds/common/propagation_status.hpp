#pragma once
// How a sample's propagation ended, as the results file records it: the one mapping of
// engine::PropagationStatus to a row's status, stop event and message that every kind shares.
//   reached the end       -> max_duration, "max_days"
//   failed                -> failed, "failed", the propagator's message
//   cancelled (SIGINT)    -> pending (not a result)
//   stopped by detector k -> what the kind says detector k means (`by_detector`)
#include <functional>
#include <string>

#include "engine/propagator.hpp"
#include "io/sample_row.hpp"

namespace perilune::kinds {

struct StopOutcome {
  io::SampleStatus status = io::SampleStatus::kPending;
  std::string stop_event, message;
};

template <int N>
StopOutcome stop_outcome(const engine::PropagationOutcome<N>& out, const std::function<StopOutcome(int detector)>& by_detector) {
  switch (out.status) {
    case engine::PropagationStatus::kStoppedByEvent: return by_detector(out.stopped_by);
    case engine::PropagationStatus::kReachedEnd: return {io::SampleStatus::kMaxDuration, "max_days", ""};
    case engine::PropagationStatus::kFailed: return {io::SampleStatus::kFailed, "failed", out.message};
    case engine::PropagationStatus::kCancelled: break;
  }
  return {io::SampleStatus::kPending, "", ""};
}

}  // namespace perilune::kinds
