#include "wrinkle/core/threads.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <omp.h>
#include <pthread.h>

#include "detail/parallel.hpp"

namespace wrinkle {

namespace {
std::atomic<int> g_threads{0};
thread_local int t_scoped = 0;  // the settings of the library call this thread is in

// A child of fork() has one thread, but libgomp's pool in it still names the parent's threads:
// its next parallel region waits for them forever (a Python multiprocessing worker started by
// fork after a batch call in the parent, a test's forked writer). Children therefore run every
// parallel call on their one thread; results are the same at any thread count.
std::atomic<bool> g_forked{false};
const int g_atfork = pthread_atfork(nullptr, nullptr, [] { g_forked.store(true); });

int from_environment() {
  const char* e = std::getenv("WRINKLE_THREADS");
  if (!e || !*e) return 0;
  char* end = nullptr;
  const long n = std::strtol(e, &end, 10);
  if (end == e || *end || n < 1 || n > 4096) {
    std::fprintf(stderr, "wrinkle: ignoring WRINKLE_THREADS='%s' (expected a positive integer)\n",
                 e);
    return 0;
  }
  return static_cast<int>(n);
}
}  // namespace

namespace detail {
ThreadScope::ThreadScope(int threads) : saved_(t_scoped) {
  if (threads > 0) t_scoped = threads;
}
ThreadScope::~ThreadScope() { t_scoped = saved_; }
}  // namespace detail

namespace core {

int thread_count(int requested) {
  if (g_forked.load()) return 1;
  if (requested > 0) return requested;
  if (t_scoped > 0) return t_scoped;
  if (const int n = g_threads.load(); n > 0) return n;
  static const int env = from_environment();
  return env > 0 ? env : omp_get_max_threads();
}

void set_default_threads(int threads) { g_threads.store(threads > 0 ? threads : 0); }

}  // namespace core
}  // namespace wrinkle
