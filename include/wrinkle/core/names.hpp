// wrinkle/core/names.hpp — enum ↔ name tables: the one way specs, the CLI, Python and
// to_string name enum values. Each enum's table sits beside it in its layer's header
// (kNormalMethodNames in bump/normals.hpp, kBlendFactorNames in raster/blend.hpp, …), so a
// value's name is written once.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wrinkle/core/error.hpp"

namespace wrinkle {
inline namespace core {

template <class E>
struct NamedValue {
  E value;
  std::string_view name;
};

/// The names of an enum's values. `what` names the kind in messages ("normal method");
/// `entries` are listed in messages in their order.
template <class E, std::size_t N>
struct NameTable {
  std::string_view what;
  std::array<NamedValue<E>, N> entries;

  /// The value's name; empty for a value the table leaves out.
  constexpr std::string_view name(E e) const {
    for (const NamedValue<E>& x : entries)
      if (x.value == e) return x.name;
    return {};
  }
  /// The value called `name` (exactly), if any.
  constexpr std::optional<E> find(std::string_view name) const {
    for (const NamedValue<E>& x : entries)
      if (x.name == name) return x.value;
    return std::nullopt;
  }
  /// Every name, in order (for CLI11's IsMember, the spec reader, suggestions).
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const NamedValue<E>& x : entries) out.emplace_back(x.name);
    return out;
  }
  /// "a, b or c".
  std::string list() const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i)
      out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(entries[i].name);
    return out;
  }
  /// The value called `name`; ArgumentError "unknown normal method 'x' (expected a, b or c)".
  E parse(std::string_view name) const {
    if (const std::optional<E> e = find(name)) return *e;
    throw ArgumentError("unknown " + std::string(what) + " '" + std::string(name) + "' (expected " +
                        list() + ")");
  }
};

}  // namespace core
}  // namespace wrinkle
