#pragma once
// Progress of long steps, in one style on one channel (stderr): a bar redrawn in place on a
// terminal, a log line every 30 s otherwise, nothing with --progress none. The samples of a
// run (campaigns/campaign_runner.cpp) and the steps before and after them - the gravity
// surrogate build, weight tuning, merge - all report through it:
//   "<label>: <done>/<total> <unit>, <rate>/min, elapsed <t>, ETA <t>[, <extra>]"
#include <atomic>
#include <chrono>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>

namespace perilune::campaigns {

enum class ProgressMode { kAuto, kBar, kLog, kNone };

// 42s, 3m05s, 1h07m.
std::string format_duration(double seconds);
// kAuto resolved: a bar when stderr is a terminal, log lines otherwise.
ProgressMode resolve_progress(ProgressMode m);

class ProgressLine {
 public:
  ProgressLine(std::ostream& log, ProgressMode mode, std::string label, double total, std::string unit);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  // Thread-safe; redraws at most 5 times a second (bar) or every 30 s (log).
  void update(double done, const std::string& extra = "");
  // The last line, always written (unless mode none), with the last update's extra unless
  // given one; called by the destructor if not before.
  void finish(const std::string& extra = "");

 private:
  void write(double done, const std::string& extra, bool last);
  std::ostream& log_;
  ProgressMode mode_;
  std::string label_, unit_;
  double total_;
  std::chrono::steady_clock::time_point t0_, last_;
  std::mutex mu_;
  double done_ = 0.0;
  std::string extra_;  // the last update's, shown by finish() when it is given none
  bool finished_ = false;
};

// The channel the set-up steps report on and the flag that interrupts them (perilune run sets
// both from --progress and its SIGINT/SIGTERM handler; unset: silent and uninterruptible).
void set_setup_channel(std::ostream* log, ProgressMode mode, const std::atomic<bool>* cancel);
// A progress line on that channel, or nullptr when there is none (or mode none).
std::unique_ptr<ProgressLine> setup_progress(const std::string& label, double total, const std::string& unit);
const std::atomic<bool>* setup_cancel();

}  // namespace perilune::campaigns
