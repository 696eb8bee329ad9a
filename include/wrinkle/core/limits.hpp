// wrinkle/core/limits.hpp — the memory budget: how much one input (an image, a mesh, a scene's
// render) may make wrinkle allocate. Every reader and the renderer estimate what an input needs
// *before* allocating and refuse it over the budget with an Error naming the figures.
#pragma once

#include <cstddef>
#include <string>

namespace wrinkle {

inline constexpr std::size_t kDefaultMemoryBudget = std::size_t{2} << 30;  // 2 GiB

/// The budget: set_memory_budget()'s value, else the environment variable WRINKLE_MEMORY_BUDGET
/// (bytes, or a number with K, M or G: "512M"), else 2 GiB.
std::size_t memory_budget();
/// Sets the budget for the process; 0 returns to the environment's or the default.
void set_memory_budget(std::size_t bytes);
/// Throws Error("<what> needs <n> MiB, over the memory budget of <b> MiB …") if bytes > budget.
void check_memory(std::size_t bytes, const std::string& what);

/// JSON input limits: at most this many bytes and this nesting depth.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;
inline constexpr int kMaxJsonDepth = 64;

}  // namespace wrinkle
