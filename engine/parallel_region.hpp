#pragma once
// The happens-before edges of one oneTBB launch, stated for ThreadSanitizer.
//
// Debian's oneTBB (libtbb12) is not built with ThreadSanitizer: the scheduler in libtbb.so hands
// tasks to worker threads through synchronization TSan cannot see, so everything the launching
// thread wrote before a parallel_for looks, to TSan, unordered with the tasks' reads of it (and
// the tasks' results with the launcher's reads after the join). A ParallelRegion states exactly
// those two edges and no other: the launcher releases `start_` when the region is made, each task
// acquires it as it begins and releases `end_` as it ends, the launcher acquires `end_` after the
// join. Tasks never acquire `end_`, so no edge runs between two tasks and a race between tasks is
// still reported. Without ThreadSanitizer every call is empty.
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#define PERILUNE_TSAN_ANNOTATE(call) call
#else
#define PERILUNE_TSAN_ANNOTATE(call) ((void)0)
#endif

namespace perilune::engine {

class ParallelRegion {
 public:
  ParallelRegion() { PERILUNE_TSAN_ANNOTATE(__tsan_release(&start_)); }
  ParallelRegion(const ParallelRegion&) = delete;
  ParallelRegion& operator=(const ParallelRegion&) = delete;
  // At the start and the end of every task's body.
  void task_begins() const { PERILUNE_TSAN_ANNOTATE(__tsan_acquire(const_cast<char*>(&start_))); }
  void task_ends() const { PERILUNE_TSAN_ANNOTATE(__tsan_release(const_cast<char*>(&end_))); }
  // After the join (parallel_for returned), or where a reduction joins two tasks' results.
  void joined() const { PERILUNE_TSAN_ANNOTATE(__tsan_acquire(const_cast<char*>(&end_))); }

  // task_begins() now and task_ends() when it goes out of scope (a body with early returns).
  class Task {
   public:
    explicit Task(const ParallelRegion& r) : r_(r) { r_.task_begins(); }
    Task(const Task&) = delete;
    Task& operator=(const Task&) = delete;
    ~Task() { r_.task_ends(); }

   private:
    const ParallelRegion& r_;
  };
  Task task() const { return Task(*this); }

 private:
  char start_ = 0, end_ = 0;
};

}  // namespace perilune::engine
