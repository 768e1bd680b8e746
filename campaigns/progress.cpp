#include "campaigns/progress.hpp"

#include <unistd.h>

#include <iomanip>
#include <ostream>
#include <sstream>

namespace perilune::campaigns {
namespace {

struct SetupChannel {
  std::ostream* log = nullptr;
  ProgressMode mode = ProgressMode::kNone;
  const std::atomic<bool>* cancel = nullptr;
};
SetupChannel& channel() {
  static SetupChannel c;
  return c;
}

}  // namespace

std::string format_duration(double s) {
  std::ostringstream o;
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60) o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else o << t << "s";
  return o.str();
}

ProgressMode resolve_progress(ProgressMode m) {
  if (m != ProgressMode::kAuto) return m;
  return isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLog;
}

ProgressLine::ProgressLine(std::ostream& log, ProgressMode mode, std::string label, double total, std::string unit)
    : log_(log), mode_(resolve_progress(mode)), label_(std::move(label)), unit_(std::move(unit)), total_(total),
      t0_(std::chrono::steady_clock::now()), last_(t0_) {}

ProgressLine::~ProgressLine() {
  try {
    finish();
  } catch (...) {
  }
}

void ProgressLine::update(double done, const std::string& extra) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_ || mode_ == ProgressMode::kNone) return;
  done_ = done;
  extra_ = extra;
  const auto now = std::chrono::steady_clock::now();
  const auto gap = mode_ == ProgressMode::kBar ? std::chrono::milliseconds(200) : std::chrono::milliseconds(30000);
  if (now - last_ < gap) return;
  last_ = now;
  write(done, extra, false);
}

void ProgressLine::finish(const std::string& extra) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (mode_ == ProgressMode::kNone) return;
  write(done_ > 0 ? done_ : total_, extra.empty() ? extra_ : extra, true);
}

void ProgressLine::write(double done, const std::string& extra, bool last) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double per_min = elapsed > 0 ? 60.0 * done / elapsed : 0.0;
  const double eta = per_min > 0 ? 60.0 * (total_ - done) / per_min : 0.0;
  std::ostringstream line;
  line << label_ << ": " << std::fixed << std::setprecision(0) << done << "/" << total_ << " " << unit_ << ", "
       << std::setprecision(1) << per_min << "/min, elapsed " << format_duration(elapsed);
  if (!last) line << ", ETA " << format_duration(eta);
  if (!extra.empty()) line << ", " << extra;
  if (mode_ == ProgressMode::kBar) {
    log_ << "\r" << line.str() << "   " << std::flush;
    if (last) log_ << "\n" << std::flush;
  } else {
    log_ << line.str() << "\n" << std::flush;
  }
}

void set_setup_channel(std::ostream* log, ProgressMode mode, const std::atomic<bool>* cancel) {
  channel() = {log, mode, cancel};
}

std::unique_ptr<ProgressLine> setup_progress(const std::string& label, double total, const std::string& unit) {
  const SetupChannel& c = channel();
  if (!c.log || resolve_progress(c.mode) == ProgressMode::kNone) return nullptr;
  return std::make_unique<ProgressLine>(*c.log, c.mode, label, total, unit);
}

const std::atomic<bool>* setup_cancel() { return channel().cancel; }

}  // namespace perilune::campaigns
