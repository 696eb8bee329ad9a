#include "detail/memory.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "detail/parallel.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::detail {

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
    // A write to every 4 KiB page, of the byte already there, without reading it first (a read
    // maps the shared zero page, and the write then faults again to copy it, interrupting the
    // other threads to flush their TLBs). MADV_POPULATE_WRITE would save a tenth of this.
    for (std::size_t k = begin; k < end; k += 4096)
      std::atomic_ref<unsigned char>(base[k]).fetch_or(0, std::memory_order_relaxed);
  });
}

}  // namespace wrinkle::detail
