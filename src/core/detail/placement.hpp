// core/detail: the threads of the library's parallel loops on CPUs of their own from their first
// loop (parallel.hpp calls these around each OpenMP region).
#pragma once

#include <atomic>

namespace wrinkle::detail {

/// Where new threads start on the CPU of the thread that made them and stay there for a
/// scheduler tick or more (this VM's kernel packs them: a fresh process's first two-thread loop
/// took 7-10 ms, both threads on one CPU, 4 ms apart), the threads of a loop larger than any
/// before it spread over the CPUs as they enter it.
///
/// placement_home(threads), before the loop: the index among the caller's allowed CPUs of the
/// CPU it is on, or -1 when there is nothing to do (no loop larger than before, a loop inside
/// another, one CPU allowed, OMP_PROC_BIND set). Then each thread of the loop calls
/// place_thread(home, threads, entered): the threads that enter first go to the CPUs after the
/// caller's, the last stays on it, where the kernel queued the others. A migration, not a
/// binding: each thread's allowed CPUs are restored at once.
int placement_home(int threads);
void place_thread(int home, int threads, std::atomic<int>& entered);

}  // namespace wrinkle::detail
