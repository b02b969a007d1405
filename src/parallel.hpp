#pragma once
// The library's own threads: a loop split over the cores, and one task run beside the
// caller. Workers block when idle instead of spinning, so a thread that steps Box2D
// beside them keeps its core.

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace formation::detail {

// The CPUs this process may run on: its affinity mask (sched_getaffinity), which taskset,
// cgroups and a Slurm task narrow, else the cores the system has; at least 1.
int cpus();

// Whether the thread count was given (FORMATION_THREADS, OMP_NUM_THREADS, set_threads()):
// then it is used as given, whatever other processes do.
bool threads_explicit();

// The CPUs of the affinity mask that no other formation process has claimed, claimed now
// through one lock file a CPU in `folder` (formation-cpu-ID, flock) whose descriptors go
// into `held`: closing them lets the CPUs go. At least 1 (the calling thread runs in any
// case); cpus(), holding nothing, where `folder` cannot be used.
int claim_cpus(const std::string& folder, std::vector<int>& held);

// The CPUs a run or a sweep may use by default, claimed for as long as it lives, so that
// runs and sweeps started together share the CPUs instead of each taking them all. With
// threads_explicit(), threads() and no claim. The folder is FORMATION_CPU_LOCKS, default
// /dev/shm.
class CpuClaim {
 public:
  CpuClaim();
  ~CpuClaim();
  CpuClaim(const CpuClaim&) = delete;
  CpuClaim& operator=(const CpuClaim&) = delete;
  int count() const { return count_; }

 private:
  std::vector<int> fds_;
  int count_ = 1;
};

// Threads a parallel loop uses, the caller included: FORMATION_THREADS, else the first
// number of OMP_NUM_THREADS, else cpus(); at least 1.
int threads();
// Sets threads() for what follows (tests); not while a loop or a task runs.
void set_threads(int n);

// The smallest world, in robots, whose run uses threads: below it a second thread costs
// more than it saves (waking it, copying the observed state, the cache lines it shares),
// so the run keeps to the calling thread. Measured break-even, docs/performance.md.
constexpr std::size_t kThreadedRobots = 64;

// While one lives, parallel_for and Background on this thread run everything on it, as
// with one thread: a small world's run, or each run of a sweep that runs several at once
// (the sweep's jobs already use the cores). Scopes nest; the outer setting comes back.
class SerialScope {
 public:
  explicit SerialScope(bool serial = true);
  ~SerialScope();
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

 private:
  bool before_;
};
// Whether this thread is inside a SerialScope that holds it to itself.
bool serial_here();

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
