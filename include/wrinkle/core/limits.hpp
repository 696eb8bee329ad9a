// wrinkle/core/limits.hpp — what wrinkle accepts: the memory budget (how much one input, an
// image, a mesh, a scene's render, may make it allocate: every reader and the renderer estimate
// what an input needs *before* allocating and refuse it over the budget with an Error naming the
// figures), the JSON limits, and the range of numeric parameters.
#pragma once

#include <cstddef>
#include <string>

namespace wrinkle {
inline namespace core {

inline constexpr std::size_t kDefaultMemoryBudget = std::size_t{2} << 30;  // 2 GiB

/// The budget: set_memory_budget()'s value, else the environment variable WRINKLE_MEMORY_BUDGET
/// (bytes, or a number with K, M or G: "512M"), else 2 GiB.
std::size_t memory_budget();
/// Sets the budget for the process; 0 returns to the environment's or the default.
void set_memory_budget(std::size_t bytes);
/// Throws Error("<what> needs <n> MiB, over the memory budget of <b> MiB …") if bytes > budget.
void check_memory(std::size_t bytes, const std::string& what);

/// For a program that does one large job and exits (the `wrinkle` command line calls it first):
/// the C heap then keeps what is freed and serves blocks of up to 32 MiB itself, in one arena
/// for all threads, so memory one stage frees is reused by the next instead of being handed back
/// to the system and faulted in anew (glibc at first maps each block from 128 KiB up on its own
/// and unmaps it when freed, raising that size only as such blocks are freed). A fresh 4 KiB page costs a fault on first write, 1.2-1.7 µs
/// in this VM. Call it once, before the work and before other threads allocate. glibc on Linux
/// only (false elsewhere, or when glibc refuses a setting; settings made before the refusal stay,
/// which is harmless). Not for long-running processes: freed memory is not returned.
bool use_retaining_heap();

/// JSON input limits: at most this many bytes and this nesting depth.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;
inline constexpr int kMaxJsonDepth = 64;

/// Numeric parameters of surfaces, bumps and solid fields (radii, heights, control points,
/// mesh coordinates, amplitudes, frequencies) must be finite with |x| ≤ kMaxMagnitude, and
/// positive ones (radii, heights, sigma, frequencies, sizes) at least kMinPositive. Inside this
/// range every evaluation is finite: fourth powers of lengths (E G − F²) and products of
/// amplitude and frequency stay within the double range. Outside it constructors throw
/// SpecError (MeshError for meshes) naming the parameter.
inline constexpr double kMaxMagnitude = 1e30;
inline constexpr double kMinPositive = 1e-30;

}  // namespace core
}  // namespace wrinkle
