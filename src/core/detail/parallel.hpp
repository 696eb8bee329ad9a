// core/detail: the library's parallel loop (OpenMP). Work is split into fixed items and every
// result depends only on its item, so outputs are the same at any thread count.
#pragma once

#include <exception>
#include <mutex>

namespace wrinkle::detail {

/// Runs body(i) for i in [0, n) on `threads` threads (dynamic schedule); the first exception
/// thrown by any iteration is rethrown on the caller's thread after the loop.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  std::exception_ptr error;
  std::mutex m;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace wrinkle::detail
