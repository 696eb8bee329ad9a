// core/detail: large fresh buffers, their pages made on all threads before one thread fills
// them. A fresh page costs a fault on its first write (in this VM 1.2-1.7 µs a 4 KiB page,
// page zeroing included), and the buffers a render or an export fills on one thread (the
// framebuffer, tessellations, vertex arrays, tangent tables) are tens of MB to GB.
//
// In 4 KiB pages, deliberately: this VM's host takes back memory its guest frees (virtio-balloon
// free page reporting, in 2 MiB blocks, seconds after they are freed), and a fresh 2 MiB
// transparent huge page, which the kernel takes from such a block, then costs 3.5-4.4 ms against
// 0.09 ms when it was freed a moment ago. 512 pages of 4 KiB cost 0.65-0.70 ms either way
// (presumably the kernel serves them from small free blocks first, which are never reported).
// Huge pages made a one-off render after a few seconds idle 1.4× slower, and gained nothing in
// steady frames.
#pragma once

#include <cstddef>
#include <iterator>
#include <vector>

namespace wrinkle::detail {

/// From this size on, reserve_populated and assign_populated make a fresh buffer's pages on all
/// threads (populate) before it is filled; populate hands them out in pieces of this size.
inline constexpr std::size_t kPopulate = std::size_t{2} << 20;

/// Makes the pages of [p, p + bytes) now, on the call's threads (core::thread_count(); one inside
/// a parallel loop), a 2 MiB piece each: for buffers then written on one thread. Two threads
/// make 4 KiB pages 1.6-2.0× as fast as one (64 MB, three runs). The contents are kept.
/// Through madvise(MADV_POPULATE_WRITE) where the kernel has it (Linux 5.14), else touch_pages.
void populate(void* p, std::size_t bytes);

/// Writes a byte of every 4 KiB page of [p, p + bytes), on this thread: one fault a fresh page.
void touch_pages(void* p, std::size_t bytes);

/// v.reserve(n), fresh storage populated (for vectors then filled by push_back).
template <class T>
void reserve_populated(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  std::vector<T> fresh;
  fresh.reserve(n);
  if (n * sizeof(T) >= kPopulate) populate(fresh.data(), n * sizeof(T));
  fresh.insert(fresh.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v = std::move(fresh);
}

/// v.resize(n), fresh storage populated before it is first touched.
template <class T>
void resize_populated(std::vector<T>& v, std::size_t n) {
  reserve_populated(v, n);
  v.resize(n);
}

/// v.assign(n, x), fresh storage populated.
template <class T>
void assign_populated(std::vector<T>& v, std::size_t n, const T& x) {
  v.clear();
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n);
    if (n * sizeof(T) >= kPopulate) populate(v.data(), n * sizeof(T));
  }
  v.assign(n, x);
}

}  // namespace wrinkle::detail
