#include "detail/memory.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "detail/parallel.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::detail {

namespace {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
std::atomic<bool> g_no_populate_write{false};  // the kernel refused it (before Linux 5.14)
#endif
}  // namespace

void touch_pages(void* p, std::size_t bytes) {
  auto* const base = static_cast<unsigned char*>(p);
  // A write to every 4 KiB page, of the byte already there, without reading it first (a read
  // maps the shared zero page, and the write then faults again to copy it, interrupting the
  // other threads to flush their TLBs).
  for (std::size_t k = 0; k < bytes; k += 4096)
    std::atomic_ref<unsigned char>(base[k]).fetch_or(0, std::memory_order_relaxed);
  if (bytes > 0)
    std::atomic_ref<unsigned char>(base[bytes - 1]).fetch_or(0, std::memory_order_relaxed);
}

void populate(void* p, std::size_t bytes) {
  if (bytes == 0) return;
  auto* const base = static_cast<unsigned char*>(p);
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  // Pieces end on 2 MiB boundaries (where THP is "always", a huge page is made by one thread).
  const std::uintptr_t first = (a & ~(kPopulate - 1)) + kPopulate;
  const std::size_t head = std::min<std::size_t>(bytes, first - a);
  const std::size_t pieces = 1 + (bytes - head + kPopulate - 1) / kPopulate;
  parallel_for(static_cast<int>(pieces), omp_in_parallel() ? 1 : core::thread_count(), [&](int i) {
    const std::size_t begin = i == 0 ? 0 : head + static_cast<std::size_t>(i - 1) * kPopulate;
    const std::size_t end = i == 0 ? head : std::min(bytes, begin + kPopulate);
    if (begin >= end) return;
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    // The kernel makes the pages as a write would, without a fault each: 8-12 % less time than
    // touch_pages (32 MB, 1 and 2 threads, 2026-12-24). From the start of the first page: the
    // pages the range touches are all mapped, whatever of them lies outside it.
    if (!g_no_populate_write.load(std::memory_order_relaxed)) {
      const std::uintptr_t from = (a + begin) & ~std::uintptr_t{4095};
      if (::madvise(reinterpret_cast<void*>(from), a + end - from, MADV_POPULATE_WRITE) == 0)
        return;
      if (errno == EINVAL) g_no_populate_write.store(true, std::memory_order_relaxed);
    }
#endif
    touch_pages(base + begin, end - begin);
  });
}

}  // namespace wrinkle::detail
