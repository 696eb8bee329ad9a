#include "wrinkle/core/limits.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "wrinkle/core/error.hpp"

namespace wrinkle::core {

namespace {
std::atomic<std::size_t> g_budget{0};
void* volatile g_below_huge_pages = nullptr;  // use_huge_page_heap's filler (volatile: kept)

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

bool use_huge_page_heap(std::size_t bytes) {
#if defined(__linux__) && defined(__GLIBC__)
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  if (bytes < huge) return false;
  const int region = static_cast<int>(std::min<std::size_t>(bytes, std::size_t{1} << 30));
  // Blocks up to glibc's largest mmap threshold from the heap (larger ones are mmap'd, and the
  // library advises its own large buffers), one arena for all threads, nothing trimmed.
  if (!mallopt(M_MMAP_THRESHOLD, 32 << 20) || !mallopt(M_ARENA_MAX, 1) ||
      !mallopt(M_TRIM_THRESHOLD, region))
    return false;
  // Grow the heap by `bytes` now (virtual: pages are only made when touched), then advise it.
  if (!mallopt(M_TOP_PAD, region)) return false;
  void* probe = std::malloc(1 << 20);
  if (!probe) return false;
  const auto at = reinterpret_cast<std::uintptr_t>(probe);
  // Growing the heap wrote the new top's header 1 MiB past the probe: a 2 MiB page already
  // touched in 4 KiB pages stays so. The advised region starts at the boundary after it.
  const auto first = ((at + (1 << 20)) & ~(huge - 1)) + huge;
  std::free(probe);
  // What lies below can never be huge pages: one block that is never freed takes it (untouched,
  // so it costs no memory), and the blocks after it start in the advised region. (Without it, a
  // render's tessellation landed there and faulted 460 times.)
  g_below_huge_pages = std::malloc(first - at - 64);
  mallopt(M_TOP_PAD, 0);  // later growth, past the region, in glibc's default steps
  const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
  if (top <= first) return false;
  return madvise(reinterpret_cast<void*>(first), top - first, MADV_HUGEPAGE) == 0;
#else
  (void)bytes;
  return false;
#endif
}

}  // namespace wrinkle::core
