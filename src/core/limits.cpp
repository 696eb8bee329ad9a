#include "wrinkle/core/limits.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#endif

#include "wrinkle/core/error.hpp"

namespace wrinkle::core {

namespace {
std::atomic<std::size_t> g_budget{0};

std::size_t from_environment() {
  const char* e = std::getenv("WRINKLE_MEMORY_BUDGET");
  if (!e || !*e) return kDefaultMemoryBudget;
  char* end = nullptr;
  const double x = std::strtod(e, &end);
  double scale = 1;
  if (end && (*end == 'K' || *end == 'k'))
    scale = 1024.0, ++end;
  else if (end && (*end == 'M' || *end == 'm'))
    scale = 1024.0 * 1024, ++end;
  else if (end && (*end == 'G' || *end == 'g'))
    scale = 1024.0 * 1024 * 1024, ++end;
  if (end == e || *end || !(x > 0) || !std::isfinite(x * scale)) {
    std::fprintf(stderr,
                 "wrinkle: ignoring WRINKLE_MEMORY_BUDGET='%s' (expected bytes, or a number with "
                 "K, M or G)\n",
                 e);
    return kDefaultMemoryBudget;
  }
  return static_cast<std::size_t>(x * scale);
}
}  // namespace

std::size_t memory_budget() {
  const std::size_t b = g_budget.load();
  if (b) return b;
  static const std::size_t env = from_environment();
  return env;
}

void set_memory_budget(std::size_t bytes) { g_budget.store(bytes); }

void check_memory(std::size_t bytes, const std::string& what) {
  const std::size_t b = memory_budget();
  if (bytes <= b) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                " needs %.0f MiB, over the memory budget of %.0f MiB (WRINKLE_MEMORY_BUDGET)",
                static_cast<double>(bytes) / (1 << 20), static_cast<double>(b) / (1 << 20));
  throw Error(what + buf);
}

bool use_retaining_heap() {
#if defined(__linux__) && defined(__GLIBC__)
  // Blocks up to glibc's largest mmap threshold from the heap (larger ones are mapped on their
  // own), one arena for all threads, nothing trimmed, and the heap grown 64 MiB at a time.
  return mallopt(M_MMAP_THRESHOLD, 32 << 20) && mallopt(M_ARENA_MAX, 1) &&
         mallopt(M_TRIM_THRESHOLD, 1 << 30) && mallopt(M_TOP_PAD, 64 << 20);
#else
  return false;
#endif
}

}  // namespace wrinkle::core
