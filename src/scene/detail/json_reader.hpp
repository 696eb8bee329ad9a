// scene/detail: the JSON reader every spec unit shares — an object being read with its JSON
// path for messages and the fields its type allows (unknown and misspelt fields are errors with
// the nearest accepted name), numbers and whole numbers checked before conversion, where a
// spec's files resolve (Context), and parsing with the size and depth limits.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../core/detail/validate.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/names.hpp"
#include "wrinkle/scene/gltf.hpp"
#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/texture/image.hpp"

namespace wrinkle::detail {

using nlohmann::json;

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions): how far a
// misspelt key is from an accepted one ("minor_raduis" is 1 from "minor_radius").
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] =
          std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The candidate nearest to `word`, if one is near enough to be a typo of it (at most 2 edits,
// and fewer than half its letters), else "".
inline std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::min<std::size_t>(3, (word.size() + 1) / 2);
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && c != word) best = c, best_d = d;
  }
  return best;
}

inline std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return std::string(j.type_name()) + " " + s;
}

// A JSON object being read, with its path for messages and the fields the type allows.
class Reader {
 public:
  Reader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) throw SpecError(path_, "expected a JSON object, got " + describe(j_));
  }
  const std::string& path() const { return path_; }
  std::string at(const std::string& key) const { return path_ + "." + key; }

  std::string type(const std::vector<std::string>& known) {
    seen_.insert("type");
    const auto it = j_.find("type");
    if (it == j_.end()) throw SpecError(at("type"), "missing (one of " + join(known) + ")");
    if (!it->is_string()) throw SpecError(at("type"), "expected a string, got " + describe(*it));
    const std::string t = it->get<std::string>();
    if (std::find(known.begin(), known.end(), t) == known.end()) {
      const std::string near = nearest(t, known);
      throw SpecError(at("type"), "unknown type '" + t + "'" +
                                      (near.empty() ? "" : "; did you mean '" + near + "'?") +
                                      " (one of " + join(known) + ")");
    }
    type_ = t;
    return t;
  }

  /// For objects without a `type` (scenes, materials): unknown-field messages say so.
  void type_optional() { type_ = path_.substr(path_.find_last_of('.') + 1); }
  bool bool_or(const std::string& key, bool fallback) {
    if (!has(key)) return seen_.insert(key), fallback;
    const json& v = field(key);
    if (!v.is_boolean()) throw SpecError(at(key), "expected true or false, got " + describe(v));
    return v.get<bool>();
  }

  const json& field(const std::string& key) {
    seen_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) {
      // A required field is missing: a misspelling of it is the likeliest reason, so name the
      // nearest field the spec has that nothing has read yet.
      std::vector<std::string> unread;
      for (const auto& [k, value] : j_.items())
        if (!seen_.count(k)) unread.push_back(k);
      const std::string near = nearest(key, unread);
      throw SpecError(at(key), "missing (required for type '" + type_ + "')" +
                                   (near.empty() ? ""
                                                 : "; the spec has an unknown field '" + near +
                                                       "': did you mean '" + key + "'?"));
    }
    return *it;
  }
  /// Whether an optional field is there; asking makes it a known field of this object (for
  /// the unknown-field check and its suggestions), as reading it does.
  bool has(const std::string& key) {
    seen_.insert(key);
    return j_.contains(key);
  }

  double number(const std::string& key) { return as_number(field(key), at(key)); }
  std::string string(const std::string& key) {
    const json& v = field(key);
    if (!v.is_string()) throw SpecError(at(key), "expected a string, got " + describe(v));
    return v.get<std::string>();
  }
  std::string choice_or(const std::string& key, const std::vector<std::string>& allowed) {
    if (!has(key)) return seen_.insert(key), allowed.front();
    const std::string x = string(key);
    if (std::find(allowed.begin(), allowed.end(), x) == allowed.end())
      throw SpecError(at(key), "unknown value '" + x + "' (one of " + join(allowed) + ")");
    return x;
  }
  /// The enum value named by `key`'s string (the table's names), or `fallback` without it.
  template <class E, std::size_t N>
  E choice_or(const std::string& key, const NameTable<E, N>& table, E fallback) {
    if (!has(key)) return seen_.insert(key), fallback;
    const std::string x = string(key);
    if (const std::optional<E> e = table.find(x)) return *e;
    throw SpecError(at(key), "unknown value '" + x + "' (one of " + join(table.names()) + ")");
  }
  /// The enum value named by "type" (required).
  template <class E, std::size_t N>
  E type(const NameTable<E, N>& table) {
    return *table.find(type(table.names()));
  }
  double number_or(const std::string& key, double fallback) {
    return has(key) ? number(key) : (seen_.insert(key), fallback);
  }
  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi) {
    if (!has(key)) return seen_.insert(key), fallback;
    return as_integer(field(key), at(key), lo, hi);
  }

  /// A whole number in [lo, hi], range-checked in the JSON value's own type before any
  /// conversion (an unsigned 4294967297 must not become 1 as an int, nor 2^64 − 1 become −1).
  static long long as_integer(const json& v, const std::string& path, long long lo, long long hi) {
    const auto out_of_range = [&](const std::string& got) {
      return SpecError(path, "must be from " + std::to_string(lo) + " to " + std::to_string(hi) +
                                 ", got " + got);
    };
    if (v.is_number_unsigned()) {
      const auto x = v.get<json::number_unsigned_t>();
      if (hi < 0 || x > static_cast<json::number_unsigned_t>(hi) || static_cast<long long>(x) < lo)
        throw out_of_range(v.dump());
      return static_cast<long long>(x);
    }
    if (!v.is_number_integer())
      throw SpecError(path, "expected a whole number, got " + describe(v));
    const auto x = v.get<json::number_integer_t>();
    if (x < lo || x > hi) throw out_of_range(v.dump());
    return x;
  }

  static double as_number(const json& v, const std::string& path) {
    if (!v.is_number()) throw SpecError(path, "expected a number, got " + describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw SpecError(path, "must be a finite number, got " + v.dump());
    return x;
  }

  template <std::size_t D>
  std::vector<Eigen::Matrix<double, D, 1>> points(const std::string& key, std::size_t count) {
    const json& a = field(key);
    const std::string p = at(key);
    if (!a.is_array() || a.size() != count)
      throw SpecError(
          p, "expected an array of " + std::to_string(count) + " points, got " + describe(a));
    std::vector<Eigen::Matrix<double, D, 1>> out;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string pk = p + "[" + std::to_string(k) + "]";
      if (!a[k].is_array() || a[k].size() != D)
        throw SpecError(
            pk, "expected an array of " + std::to_string(D) + " numbers, got " + describe(a[k]));
      Eigen::Matrix<double, D, 1> x;
      for (std::size_t c = 0; c < D; ++c)
        x[static_cast<Eigen::Index>(c)] = as_number(a[k][c], pk + "[" + std::to_string(c) + "]");
      out.push_back(x);
    }
    return out;
  }

  // Unknown fields are errors: a misspelt parameter must not fall back silently.
  void finish() const {
    for (const auto& [key, value] : j_.items())
      if (!seen_.count(key)) {
        std::vector<std::string> allowed(seen_.begin(), seen_.end());
        const std::string near = nearest(key, allowed);
        throw SpecError(at(key), "unknown field in '" + type_ + "'" +
                                     (near.empty() ? "" : "; did you mean '" + near + "'?") +
                                     " (fields: " + join(allowed) + ")");
      }
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

 private:
  const json& j_;
  std::string path_, type_;
  std::set<std::string> seen_;
};

// Runs a constructor, prefixing the path to the SpecErrors it throws.
template <class Make>
auto construct(const Reader& r, Make make) {
  try {
    return make();
  } catch (const SpecError& e) {
    throw SpecError(r.path() + "." + e.field(), e.detail());
  }
}

// Where a spec came from: relative file paths in it resolve against `folder` (a spec or scene
// file's folder, as pbrt, Mitsuba and glTF resolve them); empty for JSON given inline, whose
// paths stay relative to the working directory.
struct Context {
  std::filesystem::path folder;

  std::string resolve(const std::string& file) const {
    if (folder.empty() || file.empty() || std::filesystem::path(file).is_absolute()) return file;
    return (folder / file).lexically_normal().string();
  }
};

// read(resolved file) for the file named `file` at JSON path `path`. A file error keeps its
// type and gets the JSON path in front, and for a relative name the folder it was resolved
// against: "scene.objects[0].bump.path: /data/h.png: cannot open ('h.png' relative to /data)".
template <class Read>
auto read_named_file(const Context& cx, const std::string& path, const std::string& file,
                     Read read) {
  const std::string resolved = cx.resolve(file);
  const auto where = [&] {
    if (std::filesystem::path(file).is_absolute()) return std::string();
    std::error_code ec;
    const std::filesystem::path base =
        cx.folder.empty() ? std::filesystem::current_path(ec) : cx.folder;
    return " ('" + file + "' relative to " +
           (cx.folder.empty() ? "the working directory " : "the spec file's folder ") +
           base.string() + ")";
  };
  try {
    return read(resolved);
  } catch (const MeshError& e) {
    throw MeshError(path + ": " + e.what() + where());
  } catch (const ImageError& e) {
    throw ImageError(path + ": " + e.what() + where());
  } catch (const GltfError& e) {
    throw GltfError(path + ": " + e.what() + where());
  }
}

inline json parse(std::string_view text, std::string_view root) {
  // Oversized or deeply nested JSON is refused before it is built (the readers recurse per level).
  if (text.size() > kMaxJsonBytes)
    throw SpecError(std::string(root), "JSON of " + std::to_string(text.size()) +
                                           " bytes is over the limit of " +
                                           std::to_string(kMaxJsonBytes) + " bytes");
  const json::parser_callback_t depth_limit = [root](int depth, json::parse_event_t, json&) {
    if (depth > kMaxJsonDepth)
      throw SpecError(std::string(root),
                      "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), depth_limit);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw SpecError(std::string(root), std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace wrinkle::detail
