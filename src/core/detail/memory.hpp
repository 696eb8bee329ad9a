// core/detail: large buffers on transparent huge pages. A fresh page costs a fault on first
// touch, and in a virtual machine a fault is expensive: a 4096² map and a 3 M-triangle mesh
// touch about 3 GB of fresh memory in 4 KiB pages (790,000 faults, a third of an export's
// time). Where THP is in "madvise" mode (Debian's default) the kernel gives 2 MiB pages only
// to memory advised so; elsewhere the advice is ignored.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <sys/mman.h>

#include "wrinkle/core/error.hpp"

namespace wrinkle::detail {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
/// From this size on, reserve_huge and assign_huge make a fresh buffer's pages on all threads
/// (populate) before it is filled.
inline constexpr std::size_t kPopulate = kHugePage;

/// Advises [p, p + bytes) for huge pages: its 2 MiB-aligned interior, where the buffer holds one
/// (from 2 MiB up; a render's 2.4-3.2 MB vertex arrays each hold one). Best effort: a refusal
/// changes nothing.
inline void advise_huge_pages(void* p, std::size_t bytes) {
  if (bytes < kHugePage) return;
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (a + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (a + bytes) & ~(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // NOLINT
}

/// Makes the pages of [p, p + bytes) now, on the call's threads (core::thread_count(); one inside
/// a parallel loop), a 2 MiB piece each: for buffers then written on one thread. Where the
/// host of a virtual machine backs fresh memory lazily, a first touch costs about 3 ms per
/// 2 MiB page, and two threads make pages 1.7× as fast as one. The contents are kept.
void populate(void* p, std::size_t bytes);

/// Frees what allocate_huge allocated.
struct FreeHuge {
  void operator()(void* p) const { std::free(p); }
};

/// n uninitialized T (trivial types only) in whole huge pages: 2 MiB-aligned and rounded up to
/// them, all advised. (A buffer of the default allocator starts and ends inside huge pages,
/// whose 4 KiB pages fault one by one: up to 1,024 faults for one buffer.)
template <class T>
std::unique_ptr<T[], FreeHuge> allocate_huge(std::size_t n) {
  static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>,
                "allocate_huge makes no constructor or destructor calls");
  const std::size_t bytes =
      std::max<std::size_t>(kHugePage, (n * sizeof(T) + kHugePage - 1) & ~(kHugePage - 1));
  void* p = std::aligned_alloc(kHugePage, bytes);
  if (!p)
    throw Error("out of memory: " + std::to_string(bytes >> 20) + " MiB in huge pages refused");
  madvise(p, bytes, MADV_HUGEPAGE);  // NOLINT: best effort
  return std::unique_ptr<T[], FreeHuge>(static_cast<T*>(p));
}

/// v.reserve(n) on advised storage (for vectors then filled by push_back).
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  std::vector<T> fresh;
  fresh.reserve(n);
  advise_huge_pages(fresh.data(), n * sizeof(T));
  if (n * sizeof(T) >= kPopulate) populate(fresh.data(), n * sizeof(T));
  fresh.insert(fresh.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v = std::move(fresh);
}

/// v.resize(n), with fresh storage advised for huge pages before it is first touched.
template <class T>
void resize_huge(std::vector<T>& v, std::size_t n) {
  reserve_huge(v, n);
  v.resize(n);
}

/// v.assign(n, x) on advised storage.
template <class T>
void assign_huge(std::vector<T>& v, std::size_t n, const T& x) {
  v.clear();
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
    if (n * sizeof(T) >= kPopulate) populate(v.data(), n * sizeof(T));
  }
  v.assign(n, x);
}

}  // namespace wrinkle::detail
