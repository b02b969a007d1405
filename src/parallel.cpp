#include "parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include <pthread.h>
#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace formation::detail {
namespace {

thread_local bool in_worker = false;
thread_local bool serial = false;  // inside a SerialScope that holds this thread to itself

// How long an idle thread polls before it blocks: long enough to catch the next loop of
// the same controller step, short enough to leave the core to Box2D's step.
constexpr std::chrono::microseconds kSpin{100};

inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

template <class Ready>
bool spin_until(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (unsigned k = 1;; ++k) {
    if (ready()) return true;
    pause();
    if (k % 64 == 0 && std::chrono::steady_clock::now() > until) return false;
  }
}

class Pool {
 public:
  explicit Pool(int workers) {
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this, i] { loop(i); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  int workers() const { return static_cast<int>(threads_.size()); }
  bool try_acquire() { return !busy_.exchange(true, std::memory_order_acquire); }
  void release() { busy_.store(false, std::memory_order_release); }

  // Runs job on the first `count` workers; the caller holds the pool.
  void post(int count, std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = std::move(job);
      assigned_ = count;
      pending_.store(count, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
  }

  // Until every worker of the last post() has finished.
  void wait() {
    auto done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
    if (spin_until(done)) return;
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, done);
  }

 private:
  void loop(int index) {
    in_worker = true;
    std::uint64_t seen = 0;
    auto posted = [&] { return generation_.load(std::memory_order_acquire) != seen; };
    for (;;) {
      spin_until(posted);
      const std::function<void()>* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return stop_ || posted(); });
        if (stop_) return;
        seen = generation_.load(std::memory_order_relaxed);
        if (index < assigned_) job = &job_;
      }
      if (!job) continue;
      (*job)();
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(m_);
        done_.notify_all();
      }
    }
  }

  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::atomic<std::uint64_t> generation_{0};
  std::function<void()> job_;
  int assigned_ = 0;
  std::atomic<int> pending_{0};
  bool stop_ = false;
  std::atomic<bool> busy_{false};
};

std::mutex pool_mutex;
int thread_setting = 0;  // 0: not read yet
Pool* the_pool = nullptr;
// Pools a fork left behind: their threads are gone in the child, so it makes a new one.
std::vector<Pool*>* abandoned = nullptr;

void forget_pool_in_child() {
  new (&pool_mutex) std::mutex;
  if (the_pool) {
    if (!abandoned) abandoned = new std::vector<Pool*>;
    abandoned->push_back(the_pool);
    the_pool = nullptr;
  }
}

// An explicit thread count (FORMATION_THREADS, else OMP_NUM_THREADS), or 0.
int explicit_setting() {
  for (const char* name : {"FORMATION_THREADS", "OMP_NUM_THREADS"}) {
    const char* v = std::getenv(name);
    if (!v) continue;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (end != v && n >= 1) return static_cast<int>(std::min(n, 256L));
  }
  return 0;
}

int read_setting() {
  const int n = explicit_setting();
  return n > 0 ? n : cpus();
}
bool setting_explicit = false;  // FORMATION_THREADS, OMP_NUM_THREADS or set_threads()

int threads_locked() {
  if (thread_setting == 0) thread_setting = read_setting();
  return thread_setting;
}

// The pool, made on first use; null on one thread.
Pool* pool() {
  std::lock_guard<std::mutex> lock(pool_mutex);
  if (!the_pool && threads_locked() > 1) {
    static const bool registered = ::pthread_atfork(nullptr, nullptr, forget_pool_in_child) == 0;
    (void)registered;
    the_pool = new Pool(threads_locked() - 1);
  }
  return the_pool;
}

}  // namespace

CpuClaim::CpuClaim() {
  if (threads_explicit()) {
    count_ = threads();
    return;
  }
  const char* folder = std::getenv("FORMATION_CPU_LOCKS");
  count_ = claim_cpus(folder && *folder ? folder : "/dev/shm", fds_);
}

CpuClaim::~CpuClaim() {
  for (int fd : fds_) ::close(fd);  // closing lets the lock go
}

int claim_cpus(const std::string& folder, std::vector<int>& held) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return cpus();
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &set)) continue;
    const std::string path = folder + "/formation-cpu-" + std::to_string(cpu);
    // Read-only, so another user's process can lock the same file.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) {  // no shared folder to agree through: every CPU, as before
      for (int h : held) ::close(h);
      held.clear();
      return cpus();
    }
    ::fchmod(fd, 0644);  // other users' processes must open it too; it holds nothing (fails unless ours)
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) held.push_back(fd);
    else ::close(fd);
  }
  return std::max<int>(1, static_cast<int>(held.size()));
}

int cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n >= 1) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

SerialScope::SerialScope(bool on) : before_(serial) { serial = serial || on; }
SerialScope::~SerialScope() { serial = before_; }
bool serial_here() { return serial; }

int threads() {
  std::lock_guard<std::mutex> lock(pool_mutex);
  return threads_locked();
}

bool threads_explicit() {
  std::lock_guard<std::mutex> lock(pool_mutex);
  return setting_explicit || explicit_setting() > 0;
}

void set_threads(int n) {
  std::lock_guard<std::mutex> lock(pool_mutex);
  delete the_pool;
  the_pool = nullptr;
  thread_setting = std::max(1, n);
  setting_explicit = true;
}

void parallel_for(std::size_t n, std::size_t chunk, const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  Pool* p = n > chunk && !in_worker && !serial ? pool() : nullptr;
  if (!p || !p->try_acquire()) {
    body(0, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto run = [&] {
    try {
      for (;;) {
        const std::size_t begin = next.fetch_add(chunk, std::memory_order_relaxed);
        if (begin >= n) break;
        body(begin, std::min(n, begin + chunk));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n, std::memory_order_relaxed);
    }
  };
  const int helpers = static_cast<int>(std::min<std::size_t>(p->workers(), (n - 1) / chunk));
  p->post(helpers, run);
  run();
  p->wait();
  p->release();
  if (error) std::rethrow_exception(error);
}

Background::~Background() {
  try {
    wait();
  } catch (...) {
    // The run is already ending with another error; this one goes with it.
  }
}

void Background::start(std::function<void()> task) {
  wait();
  Pool* p = in_worker || serial ? nullptr : pool();
  if (!p || !p->try_acquire()) {
    try {
      task();
    } catch (...) {
      error_ = std::current_exception();
    }
    return;
  }
  pool_ = p;
  static_cast<Pool*>(pool_)->post(1, [this, t = std::move(task)] {
    try {
      t();
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

void Background::wait() {
  if (pool_) {
    Pool* p = static_cast<Pool*>(pool_);
    p->wait();
    p->release();
    pool_ = nullptr;
  }
  if (error_) {
    std::exception_ptr e = std::move(error_);
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

}  // namespace formation::detail
