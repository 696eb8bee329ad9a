#include "wrinkle/core/threads.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <omp.h>
#include <pthread.h>
#if defined(__linux__)
#include <sched.h>
#endif

#include "detail/parallel.hpp"
#include "wrinkle/core/error.hpp"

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
  if (end == e || *end || n < 1 || n > detail::kMaxThreads) {
    std::fprintf(stderr,
                 "wrinkle: ignoring WRINKLE_THREADS='%s' (expected an integer from 1 to %d)\n", e,
                 detail::kMaxThreads);
    return 0;
  }
  return static_cast<int>(n);
}
}  // namespace

namespace detail {
namespace {
std::atomic<int> g_spread{1};  // the largest loop whose threads were spread (place_thread)

#if defined(__linux__)
// The CPUs this thread may run on, in order: their count, or 0 when it cannot be read.
int allowed_cpus(cpu_set_t& set, int* cpus) {
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  int n = 0;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus[n++] = c;
  return n;
}
#endif
}  // namespace

int placement_home(int threads) {
#if defined(__linux__)
  int spread = g_spread.load(std::memory_order_relaxed);
  if (threads <= spread || omp_in_parallel()) return -1;      // a nested loop runs on one thread
  if (omp_get_proc_bind() != omp_proc_bind_false) return -1;  // libgomp binds its threads
  while (spread < threads && !g_spread.compare_exchange_weak(spread, threads)) {
  }
  cpu_set_t set;
  int cpus[CPU_SETSIZE];
  const int n = allowed_cpus(set, cpus);
  const int cpu = sched_getcpu();
  for (int i = 0; n > 1 && i < n; ++i)
    if (cpus[i] == cpu) return i;
#else
  (void)threads;
#endif
  return -1;
}

void place_thread(int home, int threads, std::atomic<int>& entered) {
  const int k = entered.fetch_add(1, std::memory_order_relaxed);
#if defined(__linux__)
  cpu_set_t set;
  int cpus[CPU_SETSIZE];
  const int n = allowed_cpus(set, cpus);
  if (n < 2) return;
  const int target = cpus[(home + (k == threads - 1 ? 0 : k + 1)) % n];
  if (sched_getcpu() == target) return;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(target, &one);
  if (sched_setaffinity(0, sizeof one, &one) == 0) sched_setaffinity(0, sizeof set, &set);
#else
  (void)home, (void)threads, (void)k;
#endif
}

ThreadScope::ThreadScope(int threads) : saved_(t_scoped) {
  check_threads(threads, "threads");
  if (threads > 0) t_scoped = threads;
}

void check_threads(int threads, const char* field) {
  if (threads < 0 || threads > kMaxThreads)
    throw ArgumentError(std::string(field) +
                        ": must be from 0 (the default: set_default_threads, WRINKLE_THREADS, else "
                        "every core) to " +
                        std::to_string(kMaxThreads) + ", got " + std::to_string(threads));
}
ThreadScope::~ThreadScope() { t_scoped = saved_; }
}  // namespace detail

namespace core {

int thread_count(int requested) {
  detail::check_threads(requested, "threads");
  if (g_forked.load()) return 1;
  if (requested > 0) return requested;
  if (t_scoped > 0) return t_scoped;
  if (const int n = g_threads.load(); n > 0) return n;
  static const int env = from_environment();
  return env > 0 ? env : omp_get_max_threads();
}

void set_default_threads(int threads) {
  detail::check_threads(threads, "set_default_threads");
  g_threads.store(threads);
}

}  // namespace core
}  // namespace wrinkle
