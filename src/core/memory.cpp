#include "detail/memory.hpp"

#include <sys/mman.h>

#include "detail/parallel.hpp"
#include "wrinkle/core/threads.hpp"

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14
#endif

namespace wrinkle::detail {

void populate(void* p, std::size_t bytes) {
  if (bytes == 0) return;
  auto* const base = static_cast<unsigned char*>(p);
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  // Pieces end on 2 MiB boundaries: a huge page is made by one thread.
  const std::uintptr_t first = (a & ~(kHugePage - 1)) + kHugePage;
  const std::size_t head = std::min<std::size_t>(bytes, first - a);
  const std::size_t pieces = 1 + (bytes - head + kHugePage - 1) / kHugePage;
  parallel_for(static_cast<int>(pieces), omp_in_parallel() ? 1 : core::thread_count(), [&](int i) {
    const std::size_t begin = i == 0 ? 0 : head + static_cast<std::size_t>(i - 1) * kHugePage;
    const std::size_t end = i == 0 ? head : std::min(bytes, begin + kHugePage);
    if (begin >= end) return;
    // Older kernels: a write to every 4 KiB page, of the byte already there.
    for (std::size_t k = begin; k < end; k += 4096) {
      volatile unsigned char* c = base + k;
      *c = *c;
    }
  });
}

}  // namespace wrinkle::detail
