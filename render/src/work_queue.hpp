#pragma once
// A bounded queue of jobs for worker threads, remembering the first failure.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace formation::render::detail {

template <class Job>
class WorkQueue {
 public:
  // `work` runs on the workers; an exception it throws becomes error() and stops the rest.
  WorkQueue(int threads, std::size_t capacity, std::function<void(Job&)> work)
      : capacity_(capacity), work_(std::move(work)) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { run(); });
  }
  ~WorkQueue() { close(); }

  // Blocks while the queue is full. Returns false (dropping the job) after a failure.
  bool push(Job job) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return jobs_.size() < capacity_ || error_; });
    if (error_) return false;
    jobs_.push_back(std::move(job));
    ready_.notify_one();
    return true;
  }
  // Finishes the queued jobs (or drops them after a failure) and joins the workers.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
    for (std::thread& t : workers_)
      if (t.joinable()) t.join();
  }
  std::optional<std::string> error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  void run() {
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return !jobs_.empty() || closed_; });
      if (jobs_.empty() || error_) return;
      Job job = std::move(jobs_.front());
      jobs_.pop_front();
      space_.notify_one();
      lock.unlock();
      try {
        work_(job);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> relock(mutex_);
        if (!error_) error_ = e.what();
        jobs_.clear();
        space_.notify_all();
        return;
      }
    }
  }

  std::size_t capacity_;
  std::function<void(Job&)> work_;
  mutable std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Job> jobs_;
  bool closed_ = false;
  std::optional<std::string> error_;
  std::vector<std::thread> workers_;
};

}  // namespace formation::render::detail
