// JSON specs → surfaces and displacements, with errors that name the JSON path. No renderer:
// scene specs are scene.cpp.
#include "wrinkle/scene/spec.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../core/detail/path.hpp"
#include "detail/json_reader.hpp"
#include "detail/spec_readers.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/scene/gltf.hpp"
#include "wrinkle/surface/analytic.hpp"
#include "wrinkle/surface/mesh.hpp"
#include "wrinkle/surface/subdivision.hpp"
#include "wrinkle/texture/height_map.hpp"
#include "wrinkle/texture/normal_map.hpp"
#include "wrinkle/texture/tangents.hpp"

namespace wrinkle::detail {

namespace {
const std::vector<std::string> kSurfaceTypes = {"plane",       "sphere",     "torus",  "cylinder",
                                                "cone",        "paraboloid", "bezier", "revolution",
                                                "subdivision", "mesh"};
const std::vector<std::string> kBumpTypes = {"waves",      "gaussian", "noise", "image", "solid",
                                             "normal_map", "constant", "none",  "sum",   "scale"};
}  // namespace

SolidFieldPtr solid_from(const json& j, const std::string& path) {
  Reader r(j, path);
  SolidParams p;
  p.kind = r.type(kSolidKindNames);
  const std::string t(kSolidKindNames.name(p.kind));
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

Wrap wrap_of(Reader& r) { return r.choice_or("wrap", kWrapNames, Wrap::repeat); }

namespace {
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
  } else if (t == "subdivision" || t == "mesh") {
    throw SpecError(r.at("type"), "a '" + t +
                                      "' surface has one surface per face: build it with "
                                      "make_surface_set");
  }
  r.finish();
  return s;
}

}  // namespace

SurfaceSet surface_set_from(const json& j, const std::string& path, const Context& cx) {
  if (j.is_object() && j.contains("type") && j["type"].is_string() &&
      j["type"].get<std::string>() == "subdivision") {
    Reader r(j, path);
    r.type(kSurfaceTypes);
    const std::string mesh_name = r.string("mesh");
    const std::string mesh_path = cx.resolve(mesh_name);
    SubdivisionOptions o;
    o.scheme = r.choice_or("scheme", kSubdivisionSchemeNames, SubdivisionOptions{}.scheme);
    o.level = static_cast<int>(r.integer_or("level", SubdivisionOptions{}.level, 1, 10));
    o.boundary =
        r.choice_or("boundary", kBoundaryInterpolationNames, BoundaryInterpolation::edge_only);
    const bool uv = r.choice_or("bump_coordinates", {"ptex", "uv"}) == "uv";
    r.finish();
    SurfaceSet set;
    set.subdivision = make_subdivision_surface(
        read_named_file(cx, r.at("mesh"), mesh_name,
                        [](const std::string& f) { return read_control_mesh(f); }),
        o, mesh_path);
    if (uv && !set.subdivision->has_uvs())
      throw SpecError(r.at("bump_coordinates"),
                      "'uv' needs a mesh with texture coordinates; " + mesh_path + " has none");
    set.bump_in_uv_space = uv;
    for (int f = 0; f < set.subdivision->face_count(); ++f)
      set.faces.push_back(set.subdivision->face(f));
    return set;
  }
  if (j.is_object() && j.contains("type") && j["type"].is_string() &&
      j["type"].get<std::string>() == "mesh") {
    Reader r(j, path);
    r.type(kSurfaceTypes);
    const std::string file = r.string("path");
    const std::string resolved = cx.resolve(file);
    const bool uv = r.choice_or("bump_coordinates", {"uv", "barycentric"}) == "uv";
    r.finish();
    TriangleMesh loaded = read_named_file(cx, r.at("path"), file, [](const std::string& f) {
      const std::string ext = detail::lower_extension(f);
      if (ext == "gltf" || ext == "glb") return merge_primitives(read_gltf(f));
      return read_triangle_mesh(f);
    });
    return asset_surface_set(std::move(loaded), resolved, uv);
  }
  return single_face(surface_from(j, path));
}

SurfaceSet asset_surface_set(TriangleMesh&& loaded, const std::string& name, bool uv) {
  // Normal maps decode in the per-corner MikkTSpace frame (a file's own tangents stand).
  if (loaded.corner_tangents.empty() && !loaded.normals.empty() && !loaded.uvs.empty())
    loaded.corner_tangents = mikktspace_tangents(loaded);
  return mesh_surface_set(std::move(loaded), name, uv);
}

DisplacementPtr bump_from(const json& j, const std::string& path, const Context& cx) {
  Reader r(j, path);
  const std::string t = r.type(kBumpTypes);
  DisplacementPtr b;
  if (t == "waves") {
    const double a = r.number("amplitude"), fu = r.number("fu"), fv = r.number("fv");
    b = construct(r, [&] { return std::make_shared<Waves>(a, fu, fv); });
  } else if (t == "gaussian") {
    const double a = r.number("amplitude"), u0 = r.number("u0"), v0 = r.number("v0"),
                 s = r.number("sigma");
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
    Image image =
        read_named_file(cx, r.at("path"), file, [](const std::string& f) { return read_image(f); });
    b = construct(r,
                  [&] { return std::make_shared<HeightMap>(std::move(image), a, wrap, channel); });
  } else if (t == "solid") {
    const double a = r.number("amplitude");
    const SolidFieldPtr field = solid_from(r.field("field"), r.at("field"));
    // Unbound: SurfaceSet::bump_for_face binds it to each face it bumps.
    b = construct(r, [&] { return std::make_shared<SolidDisplacement>(field, a, nullptr); });
  } else if (t == "normal_map") {
    const std::string file = r.string("path");
    const NormalMapConvention convention =
        r.choice_or("convention", kNormalMapConventionNames, NormalMapConvention::opengl);
    const Wrap wrap = wrap_of(r);
    Image image =
        read_named_file(cx, r.at("path"), file, [](const std::string& f) { return read_image(f); });
    b = construct(r, [&] {
      return std::make_shared<NormalMapDisplacement>(std::move(image), convention, wrap, nullptr);
    });
  } else if (t == "constant") {
    const double c = r.number("value");
    b = construct(r, [&] { return std::make_shared<Constant>(c); });
  } else if (t == "none") {
    b = std::make_shared<Constant>(0.0);
  } else if (t == "sum") {
    const json& terms = r.field("terms");
    if (!terms.is_array() || terms.empty())
      throw SpecError(r.at("terms"),
                      "expected a non-empty array of bump specs, got " + describe(terms));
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

}  // namespace wrinkle::detail

namespace wrinkle::scene {

using detail::bump_from;
using detail::Context;
using detail::parse;
using detail::surface_set_from;

SurfacePtr make_surface(std::string_view text, std::string_view root) {
  return detail::surface_from(parse(text, root), std::string(root));
}
SurfaceSet make_surface_set(std::string_view text, std::string_view root,
                            const std::filesystem::path& folder) {
  return surface_set_from(parse(text, root), std::string(root), Context{folder});
}

SurfaceSet make_surface_set(const SpecSource& spec, std::string_view root) {
  return make_surface_set(spec.json, root, spec.folder);
}

DisplacementPtr make_displacement(std::string_view text, std::string_view root,
                                  const std::filesystem::path& folder) {
  return bump_from(parse(text, root), std::string(root), Context{folder});
}

DisplacementPtr make_displacement(const SpecSource& spec, std::string_view root) {
  return make_displacement(spec.json, root, spec.folder);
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

std::vector<std::string> surface_types() { return detail::kSurfaceTypes; }
std::vector<std::string> displacement_types() { return detail::kBumpTypes; }

}  // namespace wrinkle::scene
