// The one thread pool of experiments/: an index range spread over threads, and threads that run
// beside the caller. Tasks write their results into slots of their own index, so what a caller
// builds from them does not depend on the thread count or the order the tasks finished in.
#pragma once

#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace armtwin::experiments {

// Threads for `jobs`: jobs > 0 as given; 0 (or less): every core, at least 1.
size_t thread_count(int jobs);

// Runs fn(i) exactly once for each i in [0, n) on min(thread_count(jobs), n) threads (on the
// caller's thread when that is one) and returns when all have finished. Indices are handed out
// in increasing order. When a task throws, no further index starts, the running ones finish, and
// the exception of the lowest index that threw is rethrown: the one a serial loop would throw.
void parallel_for(size_t n, int jobs, const std::function<void(size_t)>& fn);

// out[i] = fn(i) for i in [0, n), computed as parallel_for does; T default-constructible.
template <typename T, typename F>
std::vector<T> parallel_map(size_t n, int jobs, F&& fn) {
  std::vector<T> out(n);
  parallel_for(n, jobs, [&](size_t i) { out[i] = fn(i); });
  return out;
}

// Threads that run while the caller does something else (a progress line, a second pipeline):
// start() runs fn on a new thread at once; join() waits for all of them and rethrows the
// exception of the earliest started one that threw. The destructor joins (dropping exceptions).
class BackgroundThreads {
 public:
  BackgroundThreads() = default;
  BackgroundThreads(const BackgroundThreads&) = delete;
  BackgroundThreads& operator=(const BackgroundThreads&) = delete;
  ~BackgroundThreads();

  void start(std::function<void()> fn);
  void join();

 private:
  std::vector<std::thread> threads_;
  std::deque<std::exception_ptr> errors_;  // one slot per started thread (never moved)
};

}  // namespace armtwin::experiments
