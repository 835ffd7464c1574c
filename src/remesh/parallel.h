// The remeshing's threads: f run by `threads` threads (exceptions passed on),
// a parallel loop handing out blocks, and tasks side by side.
#pragma once
#include <algorithm>
#include <array>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace tetratree::detail {

template <class F>
inline void run_threads(int threads, F&& f) {
  if (threads <= 1) {
    f();
    return;
  }
  std::exception_ptr error;
  std::mutex m;
  auto guarded = [&]() {
    try {
      f();
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
    }
  };
  // The calling thread is one of the threads: threads − 1 are started (each
  // start costs tens of microseconds, which small runs felt at every loop).
  // Every caller's f takes its work from a shared counter, so a thread that
  // could not be started only leaves more to the others.
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int i = 1; i < threads; ++i) pool.emplace_back(guarded);
  } catch (const std::system_error&) {
  }
  guarded();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// f(i) for i in [0, n), in blocks handed out to the threads.
template <class F>
inline void parallel_for(int threads, std::size_t n, F&& f) {
  const std::size_t block = std::max<std::size_t>(1, std::min<std::size_t>(1024, n / (16 * static_cast<std::size_t>(threads)) + 1));
  std::atomic<std::size_t> next{0};
  run_threads(threads, [&]() {
    for (std::size_t lo; (lo = next.fetch_add(block)) < n;)
      for (std::size_t i = lo, hi = std::min(n, lo + block); i < hi; ++i) f(i);
  });
}

// Runs the tasks side by side: resizes of separate std::vectors, each of
// which zero-fills (and page-faults) its array in one thread.
template <class... F>
inline void side_by_side(int threads, F&&... f) {
  const std::array<std::function<void()>, sizeof...(F)> tasks{std::forward<F>(f)...};
  parallel_for(threads, tasks.size(), [&](std::size_t i) { tasks[i](); });
}

}  // namespace tetratree::detail
