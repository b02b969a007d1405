#include "parallel.hpp"

#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sched.h>
#include <string>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using formation::detail::Background;
using formation::detail::SerialScope;
using formation::detail::parallel_for;
using formation::detail::set_threads;
using formation::detail::threads;

// Restores the thread count a test changed.
struct Threads {
  int before = threads();
  explicit Threads(int n) { set_threads(n); }
  ~Threads() { set_threads(before); }
};

// Which threads ran indices [0, n) in chunks of `chunk`, and how often each index ran.
struct Coverage {
  std::vector<int> runs;
  std::vector<std::thread::id> by;
};

Coverage cover(std::size_t n, std::size_t chunk) {
  Coverage c;
  c.runs.assign(n, 0);
  c.by.resize(n);
  parallel_for(n, chunk, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      ++c.runs[i];
      c.by[i] = std::this_thread::get_id();
      // Long enough for the other thread to take chunks too.
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(2);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
  });
  return c;
}

TEST(Parallel, EveryIndexRunsOnceOnAnyThreadCount) {
  for (int t : {1, 2, 3}) {
    Threads guard(t);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256}, std::size_t{257},
                          std::size_t{10000}}) {
      const Coverage c = cover(n, 256);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(c.runs[i], 1) << "index " << i << " of " << n << ", threads " << t;
    }
  }
}

TEST(Parallel, TheWorkersTakeChunksAndOneThreadRunsAllOnTheCaller) {
  const auto me = std::this_thread::get_id();
  auto others = [&](const Coverage& c) {
    std::size_t k = 0;
    for (const auto& id : c.by) k += id != me;
    return k;
  };
  {
    Threads guard(2);
    EXPECT_GT(others(cover(20000, 64)), 0u);  // the second thread did part of the loop
  }
  {
    Threads guard(1);
    EXPECT_EQ(others(cover(20000, 64)), 0u);
  }
}

TEST(Parallel, ALoopInsideALoopRunsOnItsOwnThread) {
  Threads guard(2);
  std::vector<int> inner(64 * 64, 0);
  parallel_for(64, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto me = std::this_thread::get_id();
      parallel_for(64, 1, [&](std::size_t b, std::size_t e) {
        EXPECT_EQ(std::this_thread::get_id(), me);
        for (std::size_t j = b; j < e; ++j) ++inner[i * 64 + j];
      });
    }
  });
  for (int v : inner) ASSERT_EQ(v, 1);
}

TEST(Parallel, AnExceptionInTheLoopReachesTheCaller) {
  Threads guard(2);
  EXPECT_THROW(parallel_for(10000, 16,
                            [](std::size_t begin, std::size_t end) {
                              for (std::size_t i = begin; i < end; ++i)
                                if (i == 7777) throw std::runtime_error("at 7777");
                            }),
               std::runtime_error);
  // The pool still works afterwards.
  EXPECT_EQ(cover(1000, 16).runs, std::vector<int>(1000, 1));
}

TEST(Parallel, ABackgroundTaskRunsBesideTheCallerAndItsErrorComesAtWait) {
  Threads guard(2);
  const auto me = std::this_thread::get_id();
  std::thread::id ran_on;
  std::atomic<bool> go{false};
  Background b;
  b.start([&] {
    ran_on = std::this_thread::get_id();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!go.load() && std::chrono::steady_clock::now() < until) {
    }
  });
  go = true;  // had start() run the task here, it would have waited its 2 s for this
  b.wait();
  EXPECT_NE(ran_on, me);

  b.start([] { throw std::runtime_error("from the task"); });
  EXPECT_THROW(b.wait(), std::runtime_error);
  b.wait();  // the error is given once

  Threads one(1);
  b.start([&] { ran_on = std::this_thread::get_id(); });
  b.wait();
  EXPECT_EQ(ran_on, me);
}

// A child forked after the workers started has none of them: without making its own,
// its first loop would wait for threads that do not exist.
TEST(Parallel, AForkedChildMakesItsOwnWorkers) {
  Threads guard(2);
  cover(10000, 64);  // the parent's workers exist now
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const Coverage c = cover(10000, 64);
    ::_exit(c.runs == std::vector<int>(10000, 1) ? 0 : 1);
  }
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      FAIL() << "the child's loop never finished";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}


TEST(Parallel, ASerialScopeKeepsLoopsAndTasksOnTheCaller) {
  Threads guard(2);
  const auto me = std::this_thread::get_id();
  auto others = [&](const Coverage& c) {
    std::size_t k = 0;
    for (const auto& id : c.by) k += id != me;
    return k;
  };
  auto background_thread = [] {
    Background b;
    std::thread::id ran;
    b.start([&] { ran = std::this_thread::get_id(); });
    b.wait();
    return ran;
  };
  EXPECT_GT(others(cover(20000, 64)), 0u);  // the control: two threads share the loop
  EXPECT_NE(background_thread(), me);        // and the task runs on the worker
  {
    const SerialScope serial;
    EXPECT_EQ(others(cover(20000, 64)), 0u);
    EXPECT_EQ(background_thread(), me);
    {
      const SerialScope not_again(false);  // nested: the outer scope still holds
      EXPECT_EQ(others(cover(20000, 64)), 0u);
    }
    EXPECT_TRUE(formation::detail::serial_here());
  }
  EXPECT_FALSE(formation::detail::serial_here());
  EXPECT_GT(others(cover(20000, 64)), 0u);  // the scope's end gives the threads back
  {
    const SerialScope off(false);
    EXPECT_GT(others(cover(20000, 64)), 0u);
  }
}

TEST(Parallel, CpusFollowTheAffinityMask) {
  if (formation::detail::cpus() < 2) GTEST_SKIP() << "one CPU: nothing to narrow";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu(), &one);
    if (::sched_setaffinity(0, sizeof one, &one) != 0) ::_exit(3);
    ::_exit(formation::detail::cpus() == 1 ? 0 : 1);  // hardware_concurrency() says 2 here
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "cpus() ignored a one-CPU affinity mask";
}

// This process's threads, from /proc; -1 if unreadable.
int thread_count() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

// The threads a forked child has after running `w` with two threads allowed, beyond those
// it had before the run (a sanitizer's runtime may hold some of its own): 0 or 1.
int threads_after_run(const formation::World& w) {
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    const int before = thread_count();
    formation::run_world(w);
    const int after = thread_count();
    ::_exit(before < 0 || after < before ? 100 : after - before);
  }
  int status = 0;
  if (::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(Parallel, ASmallWorldRunsOnOneThreadAndALargeOneOnTwo) {
  Threads guard(2);
  const std::string worlds = FORMATION_WORLDS_DIR;
  const formation::World small = formation::load_world_file(
      worlds + "/paper.yaml", {}, {formation::parse_override("time.duration=1")});
  const formation::World large = formation::load_world_file(
      worlds + "/crowd.yaml", {}, {formation::parse_override("time.duration=0.05")});
  ASSERT_LT(small.robots.size(), formation::detail::kThreadedRobots);
  ASSERT_GE(large.robots.size(), formation::detail::kThreadedRobots);
  EXPECT_EQ(threads_after_run(small), 0) << "a 4-robot run started the worker thread";
  EXPECT_EQ(threads_after_run(large), 1) << "the control: a 1,001-robot run uses the worker";
}


// What claim_cpus(folder) gives in a new process (a forked child) while this one holds
// the locks it holds.
int claimed_in_a_child(const std::string& folder) {
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    std::vector<int> held;
    ::_exit(formation::detail::claim_cpus(folder, held));
  }
  int status = 0;
  if (::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(Parallel, ProcessesShareTheCpusInsteadOfEachTakingThemAll) {
  const int n = formation::detail::cpus();
  if (n < 2) GTEST_SKIP() << "one CPU: nothing to share";
  char name[] = "/tmp/formation-cpu-locks-XXXXXX";
  ASSERT_NE(::mkdtemp(name), nullptr);
  const std::string folder = name;
  EXPECT_EQ(claimed_in_a_child(folder), n) << "the control: alone, a process claims every CPU";
  // This process claims them all, as a formation run beside it would.
  std::vector<int> held;
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &set)) {
      const int fd = ::open((folder + "/formation-cpu-" + std::to_string(cpu)).c_str(), O_RDONLY | O_CREAT, 0644);
      ASSERT_GE(fd, 0);
      ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
      held.push_back(fd);
    }
  EXPECT_EQ(claimed_in_a_child(folder), 1) << "a second process took CPUs another holds";
  ::close(held.back());  // one CPU let go
  held.pop_back();
  EXPECT_EQ(claimed_in_a_child(folder), 1) << "it takes the one free CPU";
  for (int fd : held) ::close(fd);
  EXPECT_EQ(claimed_in_a_child(folder), n) << "all let go: every CPU again";
  std::filesystem::remove_all(folder);
}

}  // namespace
