// core/detail: the library's parallel loops (OpenMP). Work is split into fixed items and every
// result depends only on its item, so outputs are the same at any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>

#include <omp.h>

#include "placement.hpp"

namespace wrinkle::detail {

/// Sets the thread count of the library call this thread is in, for its extent: an entry point
/// taking BatchSettings or an options struct with `threads` opens one, and every thread_count()
/// below it on this thread returns that count (0 leaves the enclosing choice). Threads of the
/// call's own parallel loops run their items serially, so they need not see it.
class ThreadScope {
 public:
  /// ArgumentError for a count check_threads refuses (every call's `threads` passes here).
  explicit ThreadScope(int threads);
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int saved_;
};

/// The largest thread count a call takes (as WRINKLE_THREADS).
inline constexpr int kMaxThreads = 4096;

/// ArgumentError "<field>: must be from 0 … to 4096, got …" unless 0 <= threads <= kMaxThreads.
void check_threads(int threads, const char* field);

/// Runs body(i) for i in [0, n) on `threads` threads, at most n (dynamic schedule); the first exception
/// thrown by any iteration is rethrown on the caller's thread after the loop. One thread or one
/// item runs in order on this thread, without an OpenMP region.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  if (threads <= 1 || n <= 1) {  // no OpenMP region: the only safe way in a fork()ed child
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  threads = std::min(threads, n);  // a thread with no item would only wait
  std::exception_ptr error;
  std::mutex m;
  const int home = placement_home(threads);
  std::atomic<int> entered{0};
#pragma omp parallel num_threads(threads)
  {
    if (home >= 0) place_thread(home, threads, entered);
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

/// Runs body(begin, end) over [0, n) in pieces of `piece` items on `threads` threads; in one
/// call on this thread when there is one piece, one thread, or the caller is itself inside a
/// parallel loop (a renderer's tile). Pieces are fixed by n and `piece` alone.
template <class Body>
void parallel_pieces(std::size_t n, std::size_t piece, int threads, Body&& body) {
  const std::size_t pieces = (n + piece - 1) / piece;
  if (pieces <= 1 || threads <= 1 || omp_in_parallel()) {
    if (n > 0) body(std::size_t{0}, n);
    return;
  }
  parallel_for(static_cast<int>(pieces), std::min(threads, static_cast<int>(pieces)), [&](int i) {
    const std::size_t begin = static_cast<std::size_t>(i) * piece;
    body(begin, std::min(n, begin + piece));
  });
}

/// out[i] for every point of (u, v) on `threads` threads: a Chunk is filled by
/// eval(u + start, v + start, n, chunk) for runs of up to `chunk_size` points, in pieces of 64
/// runs, and its get(i) stored (Surface::eval_batch, Displacement::eval_batch).
template <class Chunk, class Out, class Eval>
void chunked_samples(const double* u, const double* v, Out* out, std::size_t count,
                     std::size_t chunk_size, int threads, Eval eval) {
  parallel_pieces(count, 64 * chunk_size, threads, [&](std::size_t first, std::size_t last) {
    Chunk chunk;
    for (std::size_t start = first; start < last; start += chunk_size) {
      const int n = static_cast<int>(std::min(chunk_size, last - start));
      eval(u + start, v + start, n, chunk);
      for (int i = 0; i < n; ++i) out[start + static_cast<std::size_t>(i)] = chunk.get(i);
    }
  });
}

}  // namespace wrinkle::detail
