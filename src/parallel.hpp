#pragma once
// The library's own threads: a loop split over the cores, and one task run beside the
// caller. Workers block when idle instead of spinning, so a thread that steps Box2D
// beside them keeps its core.

#include <cstddef>
#include <exception>
#include <functional>

namespace formation::detail {

// Threads a parallel loop uses, the caller included: FORMATION_THREADS, else the first
// number of OMP_NUM_THREADS, else the number of cores; at least 1.
int threads();
// Sets threads() for what follows (tests); not while a loop or a task runs.
void set_threads(int n);

// Calls body(begin, end) over [0, n) in chunks of `chunk`, on the caller and the
// workers. Chunks go to whichever thread is free, so body must make each index's result
// independent of the others. On a worker, or while another thread holds the workers,
// the whole range runs on the caller. An exception from body is rethrown here.
void parallel_for(std::size_t n, std::size_t chunk, const std::function<void(std::size_t, std::size_t)>& body);

// One task run on a worker while the caller goes on; wait() joins it and rethrows what
// it threw. With no worker free (one thread, or another caller holds them) start() runs
// the task at once on the caller.
class Background {
 public:
  Background() = default;
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background();
  void start(std::function<void()> task);
  void wait();

 private:
  void* pool_ = nullptr;  // the pool running the task, while it runs
  std::exception_ptr error_;
};

}  // namespace formation::detail
