#pragma once
/// \file parallel.hpp
/// identify/'s one work queue: run work(i) for i in [0, count) on up to `threads` threads (<= 0: all
/// cores), each taking the next index. An exception in a worker stops the others at their next index
/// and is rethrown after the join (an exception escaping a std::thread would terminate the process).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitid::identify::detail {

/// The threads a `threads` option stands for: itself, or all cores where it is <= 0.
inline int thread_count(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

inline void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
  const int n = std::min<int>(thread_count(threads), static_cast<int>(count));
  std::atomic<std::size_t> next{0};
  std::mutex err_mutex;
  std::exception_ptr err;
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t)
    pool.emplace_back([&] {
      try {
        for (std::size_t i = next++; i < count; i = next++) work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(err_mutex);
        if (!err) err = std::current_exception();
        next = count;
      }
    });
  for (auto& th : pool) th.join();
  if (err) std::rethrow_exception(err);
}

}  // namespace gaitid::identify::detail
