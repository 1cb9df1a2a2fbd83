#include "experiments/runner/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

namespace armtwin::experiments {

size_t thread_count(int jobs) {
  return jobs > 0 ? static_cast<size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(size_t n, int jobs, const std::function<void(size_t)>& fn) {
  const size_t threads = std::max<size_t>(1, std::min(thread_count(jobs), n));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  size_t error_index = n;
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (size_t t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

BackgroundThreads::~BackgroundThreads() {
  for (auto& th : threads_)
    if (th.joinable()) th.join();
}

void BackgroundThreads::start(std::function<void()> fn) {
  // A deque's elements stay put as it grows, so the thread may keep a pointer to its slot.
  std::exception_ptr* slot = &errors_.emplace_back();
  threads_.emplace_back([slot, fn = std::move(fn)] {
    try {
      fn();
    } catch (...) {
      *slot = std::current_exception();
    }
  });
}

void BackgroundThreads::join() {
  for (auto& th : threads_)
    if (th.joinable()) th.join();
  threads_.clear();
  std::exception_ptr first;
  for (auto& e : errors_)
    if (e && !first) first = e;
  errors_.clear();
  if (first) std::rethrow_exception(first);
}

}  // namespace armtwin::experiments
