// wrinkle/core/threads.hpp — how many threads the library's parallel calls use. Every parallel
// call splits its work into fixed pieces whose results depend only on the piece, so outputs
// are bit-identical at any thread count.
#pragma once

namespace wrinkle {
inline namespace core {

/// The threads of a batch call (displace_batch, first_order_error_bound_batch, the spread
/// batches, eval_batch): its last argument. Options structs of other calls (RenderSettings,
/// TessellateOptions, BakeOptions, AtlasBakeOptions, EngineAssetOptions) have the same field.
/// A call's `threads` (this field, or an options struct's) is 0 or 1 … 4096: a call given any
/// other count throws ArgumentError before it does anything.
struct BatchSettings {
  int threads = 0;  ///< 0: thread_count() (set_default_threads, WRINKLE_THREADS, all cores)
};

/// The threads a call uses: `requested` if positive (an options struct's `threads` field);
/// else the `threads` of the settings of the library call this thread is in; else
/// set_default_threads()'s value; else the environment variable WRINKLE_THREADS (1 … 4096,
/// else ignored with a warning); else every hardware thread. Always 1 in a child of fork() (OpenMP's
/// thread pool does not survive a fork: a parallel region there would wait forever).
/// ArgumentError for a `requested` outside 0 … 4096.
int thread_count(int requested = 0);
/// Sets the default for the process (what a `threads` field of 0 means); 0 returns to
/// WRINKLE_THREADS or every hardware thread. ArgumentError outside 0 … 4096.
void set_default_threads(int threads);

}  // namespace core
}  // namespace wrinkle
