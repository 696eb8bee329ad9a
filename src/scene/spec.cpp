// JSON specs → surfaces and displacements, with errors that name the JSON path.
#include "wrinkle/scene/spec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/surface/analytic.hpp"
#include "wrinkle/surface/subdivision.hpp"
#include "wrinkle/texture/height_map.hpp"
#include "wrinkle/texture/normal_map.hpp"
#include "wrinkle/texture/solid.hpp"

namespace wrinkle {

namespace {

using nlohmann::json;

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions): how far a
// misspelt key is from an accepted one ("minor_raduis" is 1 from "minor_radius").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The candidate nearest to `word`, if one is near enough to be a typo of it (at most 2 edits,
// and fewer than half its letters), else "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::min<std::size_t>(3, (word.size() + 1) / 2);
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && c != word) best = c, best_d = d;
  }
  return best;
}

// A number as the shortest text that reads back as it ("0.05", "-1", "1e+30"), for messages.
std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string describe(const json& j) {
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
      throw SpecError(at("type"), "unknown type '" + t + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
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
                                   (near.empty() ? "" : "; the spec has an unknown field '" + near + "': did you mean '" + key + "'?"));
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
      return SpecError(path, "must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + got);
    };
    if (v.is_number_unsigned()) {
      const auto x = v.get<json::number_unsigned_t>();
      if (hi < 0 || x > static_cast<json::number_unsigned_t>(hi) || static_cast<long long>(x) < lo) throw out_of_range(v.dump());
      return static_cast<long long>(x);
    }
    if (!v.is_number_integer()) throw SpecError(path, "expected a whole number, got " + describe(v));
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
      throw SpecError(p, "expected an array of " + std::to_string(count) + " points, got " + describe(a));
    std::vector<Eigen::Matrix<double, D, 1>> out;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string pk = p + "[" + std::to_string(k) + "]";
      if (!a[k].is_array() || a[k].size() != D)
        throw SpecError(pk, "expected an array of " + std::to_string(D) + " numbers, got " + describe(a[k]));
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
        throw SpecError(at(key), "unknown field in '" + type_ + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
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
auto read_named_file(const Context& cx, const std::string& path, const std::string& file, Read read) {
  const std::string resolved = cx.resolve(file);
  const auto where = [&] {
    if (std::filesystem::path(file).is_absolute()) return std::string();
    std::error_code ec;
    const std::filesystem::path base = cx.folder.empty() ? std::filesystem::current_path(ec) : cx.folder;
    return " ('" + file + "' relative to " + (cx.folder.empty() ? "the working directory " : "the spec file's folder ") +
           base.string() + ")";
  };
  try {
    return read(resolved);
  } catch (const MeshError& e) {
    throw MeshError(path + ": " + e.what() + where());
  } catch (const ImageError& e) {
    throw ImageError(path + ": " + e.what() + where());
  }
}

json parse(std::string_view text, std::string_view root) {
  // Oversized or deeply nested JSON is refused before it is built (the readers recurse per level).
  if (text.size() > kMaxJsonBytes)
    throw SpecError(std::string(root), "JSON of " + std::to_string(text.size()) + " bytes is over the limit of " +
                                           std::to_string(kMaxJsonBytes) + " bytes");
  const json::parser_callback_t depth_limit = [root](int depth, json::parse_event_t, json&) {
    if (depth > kMaxJsonDepth)
      throw SpecError(std::string(root), "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), depth_limit);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw SpecError(std::string(root), std::string("invalid JSON: ") + e.what());
  }
}

const std::vector<std::string> kSurfaceTypes = {"plane", "sphere",     "torus",  "cylinder",  "cone",
                                                "paraboloid", "bezier", "revolution", "subdivision"};
const std::vector<std::string> kBumpTypes = {"waves", "gaussian", "noise", "image", "solid", "normal_map",
                                             "constant", "none", "sum", "scale"};
const std::vector<std::string> kSolidTypes = {"noise", "fbm", "turbulence", "marble", "wood", "checker"};

SolidFieldPtr solid_from(const json& j, const std::string& path) {
  Reader r(j, path);
  const std::string t = r.type(kSolidTypes);
  SolidParams p;
  p.kind = static_cast<SolidKind>(std::find(kSolidTypes.begin(), kSolidTypes.end(), t) - kSolidTypes.begin());
  if (t != "checker") {
    p.noise.frequency = r.number_or("frequency", 1.0);
    p.noise.octaves = static_cast<int>(r.integer_or("octaves", t == "noise" ? 1 : 4, 1, 16));
    p.noise.seed = static_cast<std::uint32_t>(r.integer_or("seed", 0, 0, 4294967295LL));
    p.noise.lacunarity = r.number_or("lacunarity", 2.0);
    p.noise.gain = r.number_or("gain", 0.5);
  }
  if (t == "marble") p.stripes = r.number_or("stripes", 4.0);
  if (t == "marble" || t == "wood") p.turbulence = r.number_or("turbulence", 1.0);
  if (t == "wood") p.rings = r.number_or("rings", 8.0);
  if (t == "checker") p.size = r.number_or("size", 0.25);
  SolidFieldPtr f = construct(r, [&] { return make_solid_field(p); });
  r.finish();
  return f;
}

// The optional "wrap" field of texture-backed bumps (GL's names, lower case with hyphens).
Wrap wrap_of(Reader& r) {
  const std::string w = r.choice_or("wrap", {"repeat", "clamp-to-edge", "mirrored-repeat"});
  return w == "repeat" ? Wrap::repeat : w == "clamp-to-edge" ? Wrap::clamp_to_edge : Wrap::mirrored_repeat;
}

SurfacePtr surface_from(const json& j, const std::string& path) {
  Reader r(j, path);
  const std::string t = r.type(kSurfaceTypes);
  SurfacePtr s;
  if (t == "plane") {
    s = std::make_shared<Plane>();
  } else if (t == "sphere") {
    const double R = r.number("radius");
    s = construct(r, [&] { return std::make_shared<Sphere>(R); });
  } else if (t == "torus") {
    const double R = r.number("major_radius"), rr = r.number("minor_radius");
    s = construct(r, [&] { return std::make_shared<Torus>(R, rr); });
  } else if (t == "cylinder" || t == "cone") {
    const double R = r.number("radius"), H = r.number("height");
    if (t == "cylinder")
      s = construct(r, [&] { return SurfacePtr(std::make_shared<Cylinder>(R, H)); });
    else
      s = construct(r, [&] { return SurfacePtr(std::make_shared<Cone>(R, H)); });
  } else if (t == "paraboloid") {
    const double c = r.number("curvature");
    s = construct(r, [&] { return std::make_shared<Paraboloid>(c); });
  } else if (t == "bezier") {
    const auto pts = r.points<3>("control_points", 16);
    std::array<Vec3, 16> cp;
    std::copy(pts.begin(), pts.end(), cp.begin());
    s = construct(r, [&] { return std::make_shared<BezierPatch>(cp); });
  } else if (t == "revolution") {
    const auto pts = r.points<2>("profile", 4);
    std::array<Vec2, 4> pr;
    std::copy(pts.begin(), pts.end(), pr.begin());
    s = construct(r, [&] { return std::make_shared<Revolution>(pr); });
  } else if (t == "subdivision") {
    throw SpecError(r.at("type"), "a 'subdivision' surface has one surface per face: build it with make_surface_set");
  }
  r.finish();
  return s;
}

SurfaceSet surface_set_from(const json& j, const std::string& path, const Context& cx) {
  if (j.is_object() && j.contains("type") && j["type"].is_string() && j["type"].get<std::string>() == "subdivision") {
    Reader r(j, path);
    r.type(kSurfaceTypes);
    const std::string mesh_name = r.string("mesh");
    const std::string mesh_path = cx.resolve(mesh_name);
    SubdivisionOptions o;
    o.scheme = r.choice_or("scheme", {"catmull-clark", "loop"}) == "loop" ? SubdivisionScheme::loop
                                                                           : SubdivisionScheme::catmull_clark;
    o.level = static_cast<int>(r.integer_or("level", SubdivisionOptions{}.level, 1, 10));
    o.boundary = r.choice_or("boundary", {"edge-only", "edge-and-corner"}) == "edge-only"
                     ? BoundaryInterpolation::edge_only
                     : BoundaryInterpolation::edge_and_corner;
    const bool uv = r.choice_or("bump_coordinates", {"ptex", "uv"}) == "uv";
    r.finish();
    SurfaceSet set;
    set.subdivision = make_subdivision_surface(
        read_named_file(cx, r.at("mesh"), mesh_name, [](const std::string& f) { return read_control_mesh(f); }), o, mesh_path);
    if (uv && !set.subdivision->has_uvs())
      throw SpecError(r.at("bump_coordinates"), "'uv' needs a mesh with texture coordinates; " + mesh_path + " has none");
    set.bump_in_uv_space = uv;
    for (int f = 0; f < set.subdivision->face_count(); ++f) set.faces.push_back(set.subdivision->face(f));
    return set;
  }
  return single_face(surface_from(j, path));
}

DisplacementPtr bump_from(const json& j, const std::string& path, const Context& cx) {
  Reader r(j, path);
  const std::string t = r.type(kBumpTypes);
  DisplacementPtr b;
  if (t == "waves") {
    const double a = r.number("amplitude"), fu = r.number("fu"), fv = r.number("fv");
    b = construct(r, [&] { return std::make_shared<Waves>(a, fu, fv); });
  } else if (t == "gaussian") {
    const double a = r.number("amplitude"), u0 = r.number("u0"), v0 = r.number("v0"), s = r.number("sigma");
    b = construct(r, [&] { return std::make_shared<Gaussian>(a, u0, v0, s); });
  } else if (t == "noise") {
    NoiseParams p;
    p.amplitude = r.number("amplitude");
    p.frequency = r.number("frequency");
    p.octaves = static_cast<int>(r.integer_or("octaves", 1, 1, 16));
    p.seed = static_cast<std::uint32_t>(r.integer_or("seed", 0, 0, 4294967295LL));
    p.lacunarity = r.number_or("lacunarity", 2.0);
    p.gain = r.number_or("gain", 0.5);
    b = construct(r, [&] { return std::make_shared<Noise>(p); });
  } else if (t == "image") {
    const std::string file = r.string("path");
    const double a = r.number("amplitude");
    const Wrap wrap = wrap_of(r);
    const int channel = static_cast<int>(r.integer_or("channel", 0, 0, 3));
    Image image = read_named_file(cx, r.at("path"), file, [](const std::string& f) { return read_image(f); });
    b = construct(r, [&] { return std::make_shared<HeightMap>(std::move(image), a, wrap, channel); });
  } else if (t == "solid") {
    const double a = r.number("amplitude");
    const SolidFieldPtr field = solid_from(r.field("field"), r.at("field"));
    // Unbound: SurfaceSet::bump_for_face binds it to each face it bumps.
    b = construct(r, [&] { return std::make_shared<SolidDisplacement>(field, a, nullptr); });
  } else if (t == "normal_map") {
    const std::string file = r.string("path");
    const bool dx = r.choice_or("convention", {"opengl", "directx"}) == "directx";
    const Wrap wrap = wrap_of(r);
    Image image = read_named_file(cx, r.at("path"), file, [](const std::string& f) { return read_image(f); });
    b = construct(r, [&] {
      return std::make_shared<NormalMapDisplacement>(std::move(image),
                                                     dx ? NormalMapConvention::directx : NormalMapConvention::opengl,
                                                     wrap, nullptr);
    });
  } else if (t == "constant") {
    const double c = r.number("value");
    b = construct(r, [&] { return std::make_shared<Constant>(c); });
  } else if (t == "none") {
    b = std::make_shared<Constant>(0.0);
  } else if (t == "sum") {
    const json& terms = r.field("terms");
    if (!terms.is_array() || terms.empty())
      throw SpecError(r.at("terms"), "expected a non-empty array of bump specs, got " + describe(terms));
    std::vector<DisplacementPtr> parts;
    for (std::size_t k = 0; k < terms.size(); ++k)
      parts.push_back(bump_from(terms[k], r.at("terms") + "[" + std::to_string(k) + "]", cx));
    b = std::make_shared<Sum>(std::move(parts));
  } else if (t == "scale") {
    const double f = r.number("factor");
    DisplacementPtr inner = bump_from(r.field("bump"), r.at("bump"), cx);
    b = construct(r, [&] { return std::make_shared<Scaled>(f, inner); });
  }
  r.finish();
  return b;
}

}  // namespace

SurfacePtr make_surface(std::string_view text, std::string_view root) {
  return surface_from(parse(text, root), std::string(root));
}

SurfaceSet make_surface_set(std::string_view text, std::string_view root, const std::filesystem::path& folder) {
  return surface_set_from(parse(text, root), std::string(root), Context{folder});
}

SurfaceSet make_surface_set(const SpecSource& spec, std::string_view root) {
  return make_surface_set(spec.json, root, spec.folder);
}

DisplacementPtr make_displacement(std::string_view text, std::string_view root, const std::filesystem::path& folder) {
  return bump_from(parse(text, root), std::string(root), Context{folder});
}

DisplacementPtr make_displacement(const SpecSource& spec, std::string_view root) {
  return make_displacement(spec.json, root, spec.folder);
}

namespace {

Vec3 vec3_of(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw SpecError(path, "expected an array of 3 numbers, got " + describe(j));
  return Vec3(Reader::as_number(j[0], path + "[0]"), Reader::as_number(j[1], path + "[1]"),
              Reader::as_number(j[2], path + "[2]"));
}

Mat4 transform_of(const json& j, const std::string& path) {
  if (!j.is_array()) throw SpecError(path, "expected an array of transforms, got " + describe(j));
  Mat4 m = Mat4::Identity();
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    const json& t = j[k];
    if (!t.is_object() || t.size() != 1) throw SpecError(p, "expected one of {\"translate\": …}, {\"rotate_x\": …}, "
                                                            "{\"rotate_y\": …}, {\"rotate_z\": …}, {\"scale\": …}");
    const std::string op = t.begin().key();
    const json& a = t.begin().value();
    if (op == "translate") {
      m = m * translate(vec3_of(a, p + ".translate"));
    } else if (op == "rotate_x" || op == "rotate_y" || op == "rotate_z") {
      m = m * rotate(op.back() - 'x', Reader::as_number(a, p + "." + op));
    } else if (op == "scale") {
      const Vec3 s = a.is_array() ? vec3_of(a, p + ".scale") : Vec3::Constant(Reader::as_number(a, p + ".scale"));
      if (!(s.array() != 0).all()) throw SpecError(p + ".scale", "must not be zero");
      Mat4 sm = Mat4::Identity();
      sm.diagonal().head<3>() = s;
      m = m * sm;
    } else {
      throw SpecError(p + "." + op, "unknown transform (translate, rotate_x, rotate_y, rotate_z or scale)");
    }
  }
  return m;
}

Vec4 vec4_of(const json& j, const std::string& path) {
  if (!j.is_array() || (j.size() != 3 && j.size() != 4))
    throw SpecError(path, "expected [r, g, b] or [r, g, b, a], got " + describe(j));
  Vec4 c(0, 0, 0, 1);
  for (std::size_t k = 0; k < j.size(); ++k)
    c[static_cast<Eigen::Index>(k)] = Reader::as_number(j[k], path + "[" + std::to_string(k) + "]");
  return c;
}

double in_range(Reader& r, const std::string& key, double fallback, double lo, double hi) {
  const double x = r.number_or(key, fallback);
  if (!(x >= lo && x <= hi))
    throw SpecError(r.at(key), "must be from " + num(lo) + " to " + num(hi) + ", got " + num(x));
  return x;
}

// {"min": [x, y, z], "max": [x, y, z]}
std::pair<Vec3, Vec3> box_of(const json& j, const std::string& path) {
  Reader b(j, path);
  b.type_optional();
  const Vec3 lo = vec3_of(b.field("min"), b.at("min")), hi = vec3_of(b.field("max"), b.at("max"));
  if (!(lo.array() < hi.array()).all()) throw SpecError(path, "needs min < max in every coordinate");
  b.finish();
  return {lo, hi};
}

//   {"type": "lat-long" | "sphere-map", "path": "env.exr"}
//   {"type": "cube-map", "faces": [6 paths, +X −X +Y −Y +Z −Z], "box": {"min", "max"}, "centre": [x,y,z]}
EnvironmentPtr environment_from(const json& j, const std::string& path, const Context& cx) {
  Reader r(j, path);
  const std::string t = r.type({"lat-long", "sphere-map", "cube-map"});
  EnvironmentPtr env;
  if (t == "cube-map") {
    const json& f = r.field("faces");
    if (!f.is_array() || f.size() != 6)
      throw SpecError(r.at("faces"), "expected an array of 6 image paths (+X, -X, +Y, -Y, +Z, -Z), got " + describe(f));
    std::array<Image, 6> faces;
    for (std::size_t k = 0; k < 6; ++k) {
      if (!f[k].is_string()) throw SpecError(r.at("faces") + "[" + std::to_string(k) + "]", "expected a path, got " + describe(f[k]));
      faces[k] = read_named_file(cx, r.at("faces") + "[" + std::to_string(k) + "]", f[k].get<std::string>(),
                                 [](const std::string& file) { return read_image(file); });
    }
    std::optional<BoxProjection> box;
    if (r.has("box")) {
      const auto [lo, hi] = box_of(r.field("box"), r.at("box"));
      box = BoxProjection{lo, hi, vec3_of(r.field("centre"), r.at("centre"))};
    }
    try {
      env = std::make_shared<CubeMap>(std::move(faces), box);
    } catch (const std::invalid_argument& e) {
      throw SpecError(r.at("box"), e.what());
    } catch (const ImageError& e) {
      throw SpecError(r.at("faces"), e.what());
    }
  } else {
    Image image = read_named_file(cx, r.at("path"), r.string("path"), [](const std::string& f) { return read_image(f); });
    if (t == "lat-long") env = std::make_shared<LatLongMap>(std::move(image));
    else env = std::make_shared<SphereMap>(std::move(image));
  }
  r.finish();
  return env;
}

BlendState blend_of(const json& j, const std::string& path) {
  Reader b(j, path);
  b.type_optional();
  BlendState st;
  st.src_rgb = st.src_alpha = BlendFactor::src_alpha;
  st.dst_rgb = st.dst_alpha = BlendFactor::one_minus_src_alpha;
  try {
    if (b.has("func")) parse_blend_func(b.string("func"), st);
  } catch (const std::invalid_argument& e) {
    throw SpecError(b.at("func"), e.what());
  }
  try {
    if (b.has("equation")) parse_blend_equations(b.string("equation"), st);
  } catch (const std::invalid_argument& e) {
    throw SpecError(b.at("equation"), e.what());
  }
  if (b.has("constant")) st.constant = vec4_of(b.field("constant"), b.at("constant"));
  b.finish();
  return st;
}

Material material_from(const json& j, const std::string& path, const Context& cx) {
  Reader m(j, path);
  m.type_optional();
  Material mat;
  const std::string sh = m.choice_or("shading", {"blinn-phong", "phong", "lambert"});
  mat.shading = sh == "phong" ? ShadingModel::phong : sh == "lambert" ? ShadingModel::lambert : ShadingModel::blinn_phong;
  if (m.has("albedo")) mat.albedo = vec3_of(m.field("albedo"), m.at("albedo"));
  mat.specular = in_range(m, "specular", 0.0, 0.0, 1e6);
  mat.shininess = in_range(m, "shininess", 32.0, 0.0, 1e6);
  const std::string b = m.choice_or("bump", {"exact", "first-order", "surface-gradient", "none"});
  mat.bump_method = parse_normal_method(b);
  if (m.has("texture")) {  // {"path": "albedo.png", "wrap": "repeat", "filter": "trilinear", "srgb": false}
    Reader t(m.field("texture"), m.at("texture"));
    t.type_optional();
    const std::string file = t.string("path");
    const Wrap w = wrap_of(t);
    const std::string f = t.choice_or("filter", {"trilinear", "bilinear", "nearest"});
    const bool srgb = t.bool_or("srgb", false);  // the pipeline has no gamma: values as stored by default
    t.finish();
    mat.texture = std::make_shared<Texture>(
        read_named_file(cx, t.at("path"), file, [](const std::string& name) { return read_image(name); }), srgb);
    mat.sampler = {w, w, f == "trilinear" ? Filter::trilinear : f == "bilinear" ? Filter::bilinear : Filter::nearest};
  }
  if (m.has("solid")) {  // {"field": SOLID, "colours": [[r,g,b], [r,g,b]]}
    Reader t(m.field("solid"), m.at("solid"));
    t.type_optional();
    mat.solid = solid_from(t.field("field"), t.at("field"));
    if (t.has("colours")) {
      const auto c = t.points<3>("colours", 2);
      mat.solid_colours[0] = c[0], mat.solid_colours[1] = c[1];
    }
    t.finish();
  }
  if (m.has("reflection")) {
    // {"type": "environment" | "capture" | "planar-mirror", "amount": 1, "gloss": 0,
    //  "environment": ENV (type environment), "size": 128, "box": {"min", "max"} (type capture)}
    Reader t(m.field("reflection"), m.at("reflection"));
    const std::string rt = t.type({"environment", "capture", "planar-mirror"});
    mat.reflection = rt == "environment" ? Reflection::environment : rt == "capture" ? Reflection::capture : Reflection::planar_mirror;
    mat.reflectivity = in_range(t, "amount", 1.0, 0.0, 1.0);
    mat.gloss = in_range(t, "gloss", 0.0, 0.0, 1e6);
    if (rt == "environment" && t.has("environment")) mat.environment = environment_from(t.field("environment"), t.at("environment"), cx);
    if (rt == "capture") {
      mat.capture_size = static_cast<int>(t.integer_or("size", 128, 1, 4096));
      // Clip planes of the six views; by default from the scene's bounds.
      mat.capture_near = in_range(t, "near", 0, 0, 1e30);  // 0: derived
      mat.capture_far = in_range(t, "far", 0, 0, 1e30);
      if (mat.capture_near > 0 && mat.capture_far > 0 && !(mat.capture_far > mat.capture_near))
        throw SpecError(t.at("far"), "must be greater than near (" + num(mat.capture_near) + ")");
      if (t.has("box")) {
        const auto [lo, hi] = box_of(t.field("box"), t.at("box"));
        mat.capture_box = BoxProjection{lo, hi, Vec3::Zero()};
      }
    }
    t.finish();
  }
  mat.opacity = in_range(m, "opacity", 1.0, 0.0, 1.0);
  if (m.has("blend")) mat.blend = blend_of(m.field("blend"), m.at("blend"));
  mat.depth_write = m.bool_or("depth_write", false);
  m.finish();
  return mat;
}

Scene scene_from(const json& j, const Context& cx) {
  Reader r(j, "scene");
  Scene sc;
  r.type_optional();
  if (r.has("settings")) {
    Reader s(r.field("settings"), r.at("settings"));
    s.type_optional();
    sc.settings.width = static_cast<int>(s.integer_or("width", 256, 1, 16384));
    sc.settings.height = static_cast<int>(s.integer_or("height", 256, 1, 16384));
    if (s.has("clear")) sc.settings.clear = vec4_of(s.field("clear"), s.at("clear"));
    sc.settings.ambient = s.number_or("ambient", 0.1);
    sc.settings.cull_back = s.bool_or("cull_back", true);
    sc.settings.sort_translucent = s.bool_or("sort_translucent", true);
    sc.settings.background_environment = s.choice_or("background", {"clear", "environment"}) == "environment";
    sc.settings.target = s.choice_or("target", {"rgba8", "float"}) == "float" ? RenderTarget::float32 : RenderTarget::rgba8;
    sc.settings.threads = static_cast<int>(s.integer_or("threads", 0, 0, 1024));
    s.finish();
  }
  {
    Reader c(r.field("camera"), r.at("camera"));
    c.type_optional();
    if (c.has("look_at")) {
      Reader l(c.field("look_at"), c.at("look_at"));
      l.type_optional();
      const Vec3 eye = vec3_of(l.field("eye"), l.at("eye")), center = vec3_of(l.field("center"), l.at("center"));
      const Vec3 up = l.has("up") ? vec3_of(l.field("up"), l.at("up")) : Vec3(0, 0, 1);
      l.finish();
      sc.view = construct(l, [&] { return look_at(eye, center, up); });  // a degenerate camera names its field
    } else {
      sc.view = transform_of(c.field("view"), c.at("view"));
    }
    sc.fovy = c.number_or("fovy", 40);
    sc.near = c.number_or("near", 0.5);
    sc.far = c.number_or("far", 100);
    if (!(sc.fovy > 0 && sc.fovy < 180)) throw SpecError(c.at("fovy"), "must be between 0 and 180 degrees, got " + num(sc.fovy));
    if (!(sc.near > 0)) throw SpecError(c.at("near"), "must be positive, got " + num(sc.near));
    if (!(sc.far > sc.near))
      throw SpecError(c.at("far"), "must be greater than near (" + num(sc.near) + "), got " + num(sc.far));
    c.finish();
  }
  if (r.has("lights")) {
    const json& ls = r.field("lights");
    if (!ls.is_array()) throw SpecError(r.at("lights"), "expected an array, got " + describe(ls));
    for (std::size_t k = 0; k < ls.size(); ++k) {
      Reader l(ls[k], r.at("lights") + "[" + std::to_string(k) + "]");
      l.type_optional();
      Light light;
      light.position = vec3_of(l.field("position"), l.at("position"));
      if (l.has("colour")) light.colour = vec3_of(l.field("colour"), l.at("colour"));
      light.directional = l.bool_or("directional", false);
      l.finish();
      sc.lights.push_back(light);
    }
  }
  if (r.has("environment")) sc.environment = environment_from(r.field("environment"), r.at("environment"), cx);
  const json& obs = r.field("objects");
  if (!obs.is_array()) throw SpecError(r.at("objects"), "expected an array, got " + describe(obs));
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const std::string path = r.at("objects") + "[" + std::to_string(k) + "]";
    Reader o(obs[k], path);
    o.type_optional();
    RenderObject ob;
    ob.surface = surface_set_from(o.field("surface"), o.at("surface"), cx);
    if (o.has("bump")) ob.bump = bump_from(o.field("bump"), o.at("bump"), cx);
    if (o.has("model")) ob.model = transform_of(o.field("model"), o.at("model"));
    if (o.has("resolution") && o.field("resolution").is_array()) {
      const json& rr = o.field("resolution");
      if (rr.size() != 2)
        throw SpecError(o.at("resolution"), "expected N or [N_u, N_v], whole numbers from 1 to 4096, got " + describe(rr));
      ob.resolution = static_cast<int>(Reader::as_integer(rr[0], o.at("resolution") + "[0]", 1, 4096));
      ob.resolution_v = static_cast<int>(Reader::as_integer(rr[1], o.at("resolution") + "[1]", 1, 4096));
    } else {
      ob.resolution = static_cast<int>(o.integer_or("resolution", 32, 1, 4096));
    }
    if (o.has("material")) ob.material = material_from(o.field("material"), o.at("material"), cx);
    ob.displace = o.bool_or("displace", false);
    if (ob.displace && !ob.bump) throw SpecError(o.at("displace"), "true displacement needs a bump");
    if (ob.material.reflection == Reflection::planar_mirror && ob.surface.face_count() != 1)
      throw SpecError(o.at("material.reflection"), "a planar mirror must be a one-face (flat) surface");
    o.finish();
    sc.objects.push_back(std::move(ob));
  }
  r.finish();
  return sc;
}

}  // namespace

Mat4 Scene::projection() const {
  return perspective(fovy, static_cast<double>(settings.width) / settings.height, near, far);
}

Scene make_scene(std::string_view text, const std::filesystem::path& folder) {
  return scene_from(parse(text, "scene"), Context{folder});
}

Scene make_scene(const SpecSource& spec) { return make_scene(spec.json, spec.folder); }

Image render(const Scene& s, RenderStats* stats) {
  return render(World{s.objects, s.lights, s.environment}, s.view, s.projection(), s.settings, stats);
}

SpecSource read_spec_argument(std::string_view argument) {
  if (argument.empty() || argument.front() != '@') return {std::string(argument), {}};
  return read_spec_file(std::string(argument.substr(1)));
}

SpecSource read_spec_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read spec file '" + file.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error("error reading spec file '" + file.string() + "'");
  std::error_code ec;
  std::filesystem::path folder = std::filesystem::absolute(file, ec).parent_path();
  if (ec || folder.empty()) folder = file.parent_path();
  if (folder.empty()) folder = ".";
  return {s.str(), folder};
}

std::vector<std::string> surface_types() { return kSurfaceTypes; }
std::vector<std::string> displacement_types() { return kBumpTypes; }

}  // namespace wrinkle
