#pragma once
// The bounded queue between the threads that fly samples and the thread that writes their rows:
// push blocks while the queue is full (so rows in memory stay bounded), pop blocks while it is
// empty, abort() wakes both and makes pop return false (a failure of the fliers). A mutex and two
// condition variables: a row costs microseconds to write, so the queue is never the bottleneck,
// and ThreadSanitizer sees its synchronization (oneTBB's concurrent_bounded_queue, from Debian's
// uninstrumented libtbb, it cannot).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>

namespace perilune::campaigns {

template <class T>
class RowQueue {
 public:
  explicit RowQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  void push(T&& value) {
    std::unique_lock<std::mutex> lock(mu_);
    not_full_.wait(lock, [&] { return items_.size() < capacity_ || aborted_; });
    if (aborted_) return;  // nobody reads any more
    items_.push_back(std::move(value));
    not_empty_.notify_one();
  }

  // The next value; false once aborted.
  bool pop(T& out) {
    std::unique_lock<std::mutex> lock(mu_);
    not_empty_.wait(lock, [&] { return !items_.empty() || aborted_; });
    if (aborted_) return false;
    out = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return true;
  }

  void abort() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      aborted_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::mutex mu_;
  std::condition_variable not_full_, not_empty_;
  std::deque<T> items_;
  bool aborted_ = false;
};

}  // namespace perilune::campaigns
