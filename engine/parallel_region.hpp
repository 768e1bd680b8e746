#pragma once
// The happens-before edges of a oneTBB launch, stated for ThreadSanitizer.
//
// Debian's oneTBB (libtbb12) is not built with ThreadSanitizer: the scheduler in libtbb.so hands
// tasks to worker threads through synchronization TSan cannot see, so everything the launching
// thread wrote before a parallel_for looks, to TSan, unordered with the tasks' reads of it (and
// the tasks' results with the launcher's reads after the join). A launch states exactly those two
// edges by wrapping its body in ParallelRegion::body():
//  - start: TBB hands a task a copy of the body, made by the launcher or by the worker that split
//    the range. The wrapper releases its own address when it is made or copied (a copy acquires
//    its source first) and acquires it before the body runs, so a task sees everything written
//    before its copy was made - the launcher's data and the captures of the closure itself;
//  - end: each call releases a token as it returns, which the launcher acquires in joined()
//    after parallel_for returns (or where a reduction joins two tasks' results).
// No edge runs between two tasks that do not copy one another's body, and tasks never acquire
// the end token, so a race between tasks is still reported. Without ThreadSanitizer every
// annotation is empty and the wrapper is the body.
#include <utility>

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#define PERILUNE_TSAN_ANNOTATE(call) call
#else
#define PERILUNE_TSAN_ANNOTATE(call) ((void)0)
#endif

namespace perilune::engine {

namespace parallel_region_tokens {
inline char ended = 0;
}  // namespace parallel_region_tokens

class ParallelRegion {
 public:
  ParallelRegion() = default;
  ParallelRegion(const ParallelRegion&) = delete;
  ParallelRegion& operator=(const ParallelRegion&) = delete;

  // A body for parallel_for / parallel_reduce that carries the start and end edges.
  template <class F>
  class Body {
   public:
    explicit Body(F f) : f_(std::move(f)) { PERILUNE_TSAN_ANNOTATE(__tsan_release(this)); }
    Body(const Body& o) : f_(acquired(o).f_) { PERILUNE_TSAN_ANNOTATE(__tsan_release(this)); }
    Body& operator=(const Body&) = delete;

    template <class... Args>
    decltype(auto) operator()(Args&&... args) const {
      PERILUNE_TSAN_ANNOTATE(__tsan_acquire(const_cast<Body*>(this)));
      const Ends ends;
      return f_(std::forward<Args>(args)...);
    }

   private:
    struct Ends {
      ~Ends() { PERILUNE_TSAN_ANNOTATE(__tsan_release(&parallel_region_tokens::ended)); }
    };
    static const Body& acquired(const Body& o) {
      PERILUNE_TSAN_ANNOTATE(__tsan_acquire(const_cast<Body*>(&o)));
      return o;
    }
    F f_;
  };

  template <class F>
  Body<F> body(F f) const {
    return Body<F>(std::move(f));
  }

  // After the join (parallel_for returned), or where a reduction joins two tasks' results.
  void joined() const { PERILUNE_TSAN_ANNOTATE(__tsan_acquire(&parallel_region_tokens::ended)); }
};

}  // namespace perilune::engine
