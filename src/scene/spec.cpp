// JSON specs → surfaces and displacements, with errors that name the JSON path.
#include "wrinkle/scene/spec.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/scene/surface_set.hpp"
#include "wrinkle/surface/analytic.hpp"
#include "wrinkle/surface/subdivision.hpp"
#include "wrinkle/texture/height_map.hpp"
#include "wrinkle/texture/normal_map.hpp"
#include "wrinkle/texture/solid.hpp"

namespace wrinkle {

namespace {

using nlohmann::json;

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
    if (std::find(known.begin(), known.end(), t) == known.end())
      throw SpecError(at("type"), "unknown type '" + t + "' (one of " + join(known) + ")");
    type_ = t;
    return t;
  }

  const json& field(const std::string& key) {
    seen_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) throw SpecError(at(key), "missing (required for type '" + type_ + "')");
    return *it;
  }
  bool has(const std::string& key) const { return j_.contains(key); }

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
    const json& v = field(key);
    if (!v.is_number_integer() && !v.is_number_unsigned())
      throw SpecError(at(key), "expected a whole number, got " + describe(v));
    const long long x = v.get<long long>();
    if (x < lo || x > hi)
      throw SpecError(at(key), "must be from " + std::to_string(lo) + " to " + std::to_string(hi) +
                                   ", got " + std::to_string(x));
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
        throw SpecError(at(key), "unknown field for type '" + type_ + "' (fields: " + join(allowed) + ")");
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

json parse(std::string_view text, std::string_view root) {
  try {
    return json::parse(text.begin(), text.end());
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

SurfaceSet surface_set_from(const json& j, const std::string& path) {
  if (j.is_object() && j.value("type", "") == "subdivision") {
    Reader r(j, path);
    r.type(kSurfaceTypes);
    const std::string mesh_path = r.string("mesh");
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
    set.subdivision = make_subdivision_surface(read_control_mesh(mesh_path), o, mesh_path);
    if (uv && !set.subdivision->has_uvs())
      throw SpecError(r.at("bump_coordinates"), "'uv' needs a mesh with texture coordinates; " + mesh_path + " has none");
    set.bump_in_uv_space = uv;
    for (int f = 0; f < set.subdivision->face_count(); ++f) set.faces.push_back(set.subdivision->face(f));
    return set;
  }
  return single_face(surface_from(j, path));
}

DisplacementPtr bump_from(const json& j, const std::string& path) {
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
    const std::string w = r.choice_or("wrap", {"repeat", "clamp-to-edge", "mirrored-repeat"});
    const Wrap wrap = w == "repeat" ? Wrap::repeat : w == "clamp-to-edge" ? Wrap::clamp_to_edge : Wrap::mirrored_repeat;
    const int channel = static_cast<int>(r.integer_or("channel", 0, 0, 3));
    Image image = read_image(file);  // ImageError names the file
    b = construct(r, [&] { return std::make_shared<HeightMap>(std::move(image), a, wrap, channel); });
  } else if (t == "solid") {
    const double a = r.number("amplitude");
    const SolidFieldPtr field = solid_from(r.field("field"), r.at("field"));
    // Unbound: SurfaceSet::bump_for_face binds it to each face it bumps.
    b = construct(r, [&] { return std::make_shared<SolidDisplacement>(field, a, nullptr); });
  } else if (t == "normal_map") {
    const std::string file = r.string("path");
    const bool dx = r.choice_or("convention", {"opengl", "directx"}) == "directx";
    const std::string w = r.choice_or("wrap", {"repeat", "clamp-to-edge", "mirrored-repeat"});
    const Wrap wrap = w == "repeat" ? Wrap::repeat : w == "clamp-to-edge" ? Wrap::clamp_to_edge : Wrap::mirrored_repeat;
    Image image = read_image(file);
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
      parts.push_back(bump_from(terms[k], r.at("terms") + "[" + std::to_string(k) + "]"));
    b = std::make_shared<Sum>(std::move(parts));
  } else if (t == "scale") {
    const double f = r.number("factor");
    DisplacementPtr inner = bump_from(r.field("bump"), r.at("bump"));
    b = construct(r, [&] { return std::make_shared<Scaled>(f, inner); });
  }
  r.finish();
  return b;
}

}  // namespace

SurfacePtr make_surface(std::string_view text, std::string_view root) {
  return surface_from(parse(text, root), std::string(root));
}

SurfaceSet make_surface_set(std::string_view text, std::string_view root) {
  return surface_set_from(parse(text, root), std::string(root));
}

DisplacementPtr make_displacement(std::string_view text, std::string_view root) {
  return bump_from(parse(text, root), std::string(root));
}

std::string read_spec_argument(std::string_view argument) {
  if (argument.empty() || argument.front() != '@') return std::string(argument);
  const std::string file(argument.substr(1));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read spec file '" + file + "'");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error("error reading spec file '" + file + "'");
  return s.str();
}

std::vector<std::string> surface_types() { return kSurfaceTypes; }
std::vector<std::string> displacement_types() { return kBumpTypes; }

}  // namespace wrinkle
