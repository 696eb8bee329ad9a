// JSON scenes → Scene (camera, lights, environment, objects with materials), above the renderer.
#include "wrinkle/scene/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "detail/json_reader.hpp"
#include "detail/spec_readers.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/scene/gltf.hpp"
#include "wrinkle/scene/mtl.hpp"
#include "wrinkle/texture/height_map.hpp"
#include "wrinkle/texture/normal_map.hpp"
#include "wrinkle/texture/tangents.hpp"

namespace wrinkle::scene {

namespace {

// The normal methods a material's "bump" may name (the others are not for shading).
constexpr NameTable<NormalMethod, 4> kMaterialBumpMethods{
    "bump method",
    {{{NormalMethod::exact, kNormalMethodNames.name(NormalMethod::exact)},
      {NormalMethod::first_order, kNormalMethodNames.name(NormalMethod::first_order)},
      {NormalMethod::surface_gradient, kNormalMethodNames.name(NormalMethod::surface_gradient)},
      {NormalMethod::none, kNormalMethodNames.name(NormalMethod::none)}}}};

using detail::bump_from;
using detail::construct;
using detail::Context;
using detail::describe;
using detail::json;
using detail::num;
using detail::parse;
using detail::read_named_file;
using detail::Reader;
using detail::solid_from;
using detail::surface_set_from;
using detail::wrap_of;

Vec3 vec3_of(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    throw SpecError(path, "expected an array of 3 numbers, got " + describe(j));
  return Vec3(Reader::as_number(j[0], path + "[0]"), Reader::as_number(j[1], path + "[1]"),
              Reader::as_number(j[2], path + "[2]"));
}

Mat4 transform_of(const json& j, const std::string& path) {
  if (!j.is_array()) throw SpecError(path, "expected an array of transforms, got " + describe(j));
  Mat4 m = Mat4::Identity();
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    const json& t = j[k];
    if (!t.is_object() || t.size() != 1)
      throw SpecError(p,
                      "expected one of {\"translate\": …}, {\"rotate_x\": …}, "
                      "{\"rotate_y\": …}, {\"rotate_z\": …}, {\"scale\": …}");
    const std::string op = t.begin().key();
    const json& a = t.begin().value();
    if (op == "translate") {
      m = m * translate(vec3_of(a, p + ".translate"));
    } else if (op == "rotate_x" || op == "rotate_y" || op == "rotate_z") {
      m = m * rotate(op.back() - 'x', Reader::as_number(a, p + "." + op));
    } else if (op == "scale") {
      const Vec3 s = a.is_array() ? vec3_of(a, p + ".scale")
                                  : Vec3::Constant(Reader::as_number(a, p + ".scale"));
      if (!(s.array() != 0).all()) throw SpecError(p + ".scale", "must not be zero");
      Mat4 sm = Mat4::Identity();
      sm.diagonal().head<3>() = s;
      m = m * sm;
    } else {
      throw SpecError(p + "." + op,
                      "unknown transform (translate, rotate_x, rotate_y, rotate_z or scale)");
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
  if (!(lo.array() < hi.array()).all())
    throw SpecError(path, "needs min < max in every coordinate");
  b.finish();
  return {lo, hi};
}

//   {"type": "lat-long" | "sphere-map", "path": "env.exr"}
//   {"type": "cube-map", "faces": [6 paths, +X −X +Y −Y +Z −Z], "box": {"min", "max"}, "center": [x,y,z]}
EnvironmentPtr environment_from(const json& j, const std::string& path, const Context& cx) {
  Reader r(j, path);
  const std::string t = r.type({"lat-long", "sphere-map", "cube-map"});
  EnvironmentPtr env;
  if (t == "cube-map") {
    const json& f = r.field("faces");
    if (!f.is_array() || f.size() != 6)
      throw SpecError(
          r.at("faces"),
          "expected an array of 6 image paths (+X, -X, +Y, -Y, +Z, -Z), got " + describe(f));
    std::array<Image, 6> faces;
    for (std::size_t k = 0; k < 6; ++k) {
      if (!f[k].is_string())
        throw SpecError(r.at("faces") + "[" + std::to_string(k) + "]",
                        "expected a path, got " + describe(f[k]));
      faces[k] = read_named_file(cx, r.at("faces") + "[" + std::to_string(k) + "]",
                                 f[k].get<std::string>(),
                                 [](const std::string& file) { return read_image(file); });
    }
    std::optional<BoxProjection> box;
    if (r.has("box")) {
      const auto [lo, hi] = box_of(r.field("box"), r.at("box"));
      box = BoxProjection{lo, hi, vec3_of(r.field("center"), r.at("center"))};
    }
    try {
      env = std::make_shared<CubeMap>(std::move(faces), box);
    } catch (const ArgumentError& e) {
      throw SpecError(r.at("box"), e.what());
    } catch (const ImageError& e) {
      throw SpecError(r.at("faces"), e.what());
    }
  } else {
    Image image = read_named_file(cx, r.at("path"), r.string("path"),
                                  [](const std::string& f) { return read_image(f); });
    if (t == "lat-long")
      env = std::make_shared<LatLongMap>(std::move(image));
    else
      env = std::make_shared<SphereMap>(std::move(image));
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
  } catch (const ArgumentError& e) {
    throw SpecError(b.at("func"), e.what());
  }
  try {
    if (b.has("equation")) parse_blend_equations(b.string("equation"), st);
  } catch (const ArgumentError& e) {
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
  mat.shading = m.choice_or("shading", kShadingModelNames, ShadingModel::blinn_phong);
  if (m.has("albedo")) mat.albedo = vec3_of(m.field("albedo"), m.at("albedo"));
  mat.specular = in_range(m, "specular", 0.0, 0.0, 1e6);
  mat.shininess = in_range(m, "shininess", 32.0, 0.0, 1e6);
  mat.bump_method = m.choice_or("bump", kMaterialBumpMethods, NormalMethod::exact);
  if (m.has(
          "texture")) {  // {"path": "albedo.png", "wrap": "repeat", "filter": "trilinear", "srgb": false}
    Reader t(m.field("texture"), m.at("texture"));
    t.type_optional();
    const std::string file = t.string("path");
    const Wrap w = wrap_of(t);
    const Filter f = t.choice_or("filter", kFilterNames, Filter::trilinear);
    const bool srgb =
        t.bool_or("srgb", false);  // the pipeline has no gamma: values as stored by default
    t.finish();
    mat.texture = std::make_shared<Texture>(
        read_named_file(cx, t.at("path"), file,
                        [](const std::string& name) { return read_image(name); }),
        srgb);
    mat.sampler = {w, w, f};
  }
  if (m.has("solid")) {  // {"field": SOLID, "colors": [[r,g,b], [r,g,b]]}
    Reader t(m.field("solid"), m.at("solid"));
    t.type_optional();
    mat.solid = solid_from(t.field("field"), t.at("field"));
    if (t.has("colors")) {
      const auto c = t.points<3>("colors", 2);
      mat.solid_colors[0] = c[0], mat.solid_colors[1] = c[1];
    }
    t.finish();
  }
  if (m.has("reflection")) {
    // {"type": "environment" | "capture" | "planar-mirror", "reflectivity": 1, "gloss": 0,
    //  "environment": ENV (type environment), "size": 128, "box": {"min", "max"} (type capture)}
    Reader t(m.field("reflection"), m.at("reflection"));
    mat.reflection = t.type(kReflectionNames);
    const std::string rt(kReflectionNames.name(mat.reflection));
    if (t.has("amount"))  // the key before issue 16 (keys are the C++ field names)
      throw SpecError(t.at("amount"), "is now called 'reflectivity' (Material::reflectivity)");
    mat.reflectivity = in_range(t, "reflectivity", 1.0, 0.0, 1.0);
    mat.gloss = in_range(t, "gloss", 0.0, 0.0, 1e6);
    if (rt == "environment" && t.has("environment"))
      mat.environment = environment_from(t.field("environment"), t.at("environment"), cx);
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
  mat.bump_terminator = m.bool_or("bump_terminator", false);
  if (m.has("specular_aa"))
    mat.specular_aa = m.choice_or("specular_aa", kSpecularAANames, SpecularAA::none);
  mat.specular_aa_variance = in_range(m, "specular_aa_variance", 1.0, 0.0, 1e3);
  m.finish();
  return mat;
}

// --- glTF ------------------------------------------------------------------------------------

// A glTF material in the renderer's lobes (README, "glTF materials"): Blinn-Phong with
// Kd = baseColor (1 − metallic), Ks = F0 (s + 8)/8 (the normalized lobe), F0 = 0.04 for
// dielectrics and the mean base color for metals, mixed by metallic; s = 2/α² − 2 with
// α = roughness², from 1 to 10⁴.
Material material_of(const GltfMaterial& g, const GltfAsset& a,
                     std::map<std::pair<int, bool>, std::shared_ptr<const Texture>>& textures) {
  Material m;
  m.shading = ShadingModel::blinn_phong;
  const Vec3 base = g.base_color.head<3>();
  m.albedo = base * (1 - g.metallic);
  const double f0 = 0.04 * (1 - g.metallic) + g.metallic * base.mean();
  const double alpha = std::max(g.roughness * g.roughness, 1e-6);
  m.shininess = std::clamp(2 / (alpha * alpha) - 2, 1.0, 1e4);
  m.specular = f0 * (m.shininess + 8) / 8;
  if (g.base_color_texture) {
    auto& t = textures[{g.base_color_texture->image, true}];
    if (!t)
      t = std::make_shared<Texture>(a.images[static_cast<std::size_t>(g.base_color_texture->image)],
                                    true);
    m.texture = t;
    m.sampler = g.base_color_texture->sampler;
    m.texture_transform = g.base_color_texture->transform;
  }
  if (g.blend) m.opacity = g.base_color.w();
  return m;
}

struct GltfObjects {
  std::vector<RenderObject> objects;
  GltfAsset asset;  // cameras and lights (world space), materials
};

// The objects of a glTF file: one per primitive, placed by `model`, with its material (and its
// normal map as the bump).
GltfObjects gltf_objects(const std::string& file, const Mat4& model, int resolution,
                         std::vector<std::string>& notes) {
  GltfReadOptions options;
  options.images = true;
  GltfObjects out;
  out.asset = read_gltf(file, options);
  GltfAsset& a = out.asset;
  std::map<std::pair<int, bool>, std::shared_ptr<const Texture>> textures;
  std::vector<char> noted(a.materials.size());
  for (GltfPrimitive& p : a.primitives) {
    RenderObject ob;
    ob.model = model;
    ob.resolution = resolution;
    const GltfMaterial* g =
        p.material >= 0 ? &a.materials[static_cast<std::size_t>(p.material)] : nullptr;
    const bool mapped = g && g->normal_texture;
    if (mapped && (p.mesh.normals.empty() || p.mesh.uvs.empty()))
      throw GltfError(file + ": " + p.where + ": its material " + g->where +
                      " has a normalTexture, which needs NORMAL and TEXCOORD_0");
    if (g && g->base_color_texture && p.mesh.uvs.empty())
      throw GltfError(file + ": " + p.where + ": its material " + g->where +
                      " has a baseColorTexture, which needs TEXCOORD_0");
    const std::string name = file + " " + p.where;
    ob.surface = detail::asset_surface_set(primitive_mesh(std::move(p)), name, true);
    if (g) {
      ob.material = material_of(*g, a, textures);
      if (mapped) {
        auto& t = textures[{g->normal_texture->image, false}];
        if (!t)
          t = std::make_shared<Texture>(
              a.images[static_cast<std::size_t>(g->normal_texture->image)]);
        NormalMapLookup lookup;
        lookup.sampler = g->normal_texture->sampler;
        lookup.transform = g->normal_texture->transform;
        lookup.scale = g->normal_scale;
        ob.bump = std::make_shared<NormalMapDisplacement>(t, NormalMapConvention::opengl, lookup,
                                                          nullptr);
        // A normal map has no height: its normal is the first-order one (Mikkelsen's recipe,
        // what engines draw). The exact normal of p + 0·n is the facet's (docs/MATH.md §1.3).
        ob.material.bump_method = NormalMethod::first_order;
      }
      auto& n = noted[static_cast<std::size_t>(p.material)];
      if (!n)
        for (const std::string& u : g->unsupported)
          notes.push_back(file + ": " + g->where + (g->name.empty() ? "" : " ('" + g->name + "')") +
                          ": " + u + " is not drawn");
      n = 1;
    } else {
      // No material: white and fully rough, but dielectric. The spec's default material has
      // metallic 1, which this renderer (no environment by default) would draw black.
      GltfMaterial plain;
      plain.metallic = 0;
      ob.material = material_of(plain, a, textures);
    }
    out.objects.push_back(std::move(ob));
  }
  a.primitives.clear();
  return out;
}

// The world-space bounding box of the objects (meshes by their vertices, other surfaces by a
// 9 × 9 grid of points on each face).
std::pair<Vec3, Vec3> world_bounds(const std::vector<RenderObject>& objects) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const auto add = [&](const Mat4& M, const Vec3& p) {
    const Vec3 w = (M * p.homogeneous()).head<3>();
    lo = lo.cwiseMin(w), hi = hi.cwiseMax(w);
  };
  for (const RenderObject& ob : objects) {
    if (ob.surface.mesh) {
      for (const Vec3& p : ob.surface.mesh->positions) add(ob.model, p);
      continue;
    }
    for (int f = 0; f < ob.surface.face_count(); ++f) {
      const Surface& s = ob.surface.face(f);
      const Domain d = s.domain();
      for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 8; ++j)
          add(ob.model, s.eval(d.u0 + d.u_extent() * i / 8, d.v0 + d.v_extent() * j / 8).p);
    }
  }
  return {lo, hi};
}

// A camera that frames the box: 40° tall, looking at its center along −Z from a little above
// (glTF's front view, +Y up), far enough that the bounding sphere fits.
void frame_bounds(Scene& sc, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = (lo + hi) / 2;
  const double r = std::max((hi - lo).norm() / 2, 1e-9 * (1 + c.norm()));
  sc.fovy = 40;
  const double aspect = static_cast<double>(sc.settings.width) / sc.settings.height;
  const double half =
      std::min(sc.fovy / 2, std::atan(aspect * std::tan(sc.fovy / 2 * kPi / 180)) * 180 / kPi);
  const double dist = r / std::sin(half * kPi / 180) * 1.05;
  const Vec3 eye = c + dist * Vec3(0, 0.35, 1).normalized();
  sc.view = look_at(eye, c, Vec3(0, 1, 0));
  sc.near = std::max(dist - 1.5 * r, dist * 1e-3);
  sc.far = dist + 1.5 * r;
}

// The glTF's camera as the scene's: view = its inverse placement; an infinite far plane
// becomes one just beyond the farthest corner of the bounds.
void use_camera(Scene& sc, const GltfCamera& cam, const Vec3& lo, const Vec3& hi,
                bool width_given) {
  sc.view = cam.camera_to_world.inverse();
  sc.fovy = cam.yfov_degrees;
  sc.near = cam.znear;
  double far = cam.zfar;
  if (far == 0) {
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
      far = std::max(far, -(sc.view * corner.homogeneous()).z() * 1.01);
    }
    far = std::max(far, 2 * sc.near);
  }
  sc.far = far;
  if (cam.aspect > 0 && !width_given)
    sc.settings.width =
        std::clamp(static_cast<int>(std::lround(sc.settings.height * cam.aspect)), 1, 16384);
}

// KHR_lights_punctual lights in the renderer's eye space. Photometric intensities become the
// renderer's unit-free colors at 683 lm/W, the exporters' factor (Blender writes its 1 W/m² sun
// as 683 lux, which is then the renderer's white light): a directional light's lux / 683, a
// point light's candela / 683 over the squared distance to the center of the bounds (the
// renderer has no falloff). Spot lights shine as point lights (their cones are noted).
constexpr double kLumensPerWatt = 683;
void add_lights(Scene& sc, const std::vector<GltfLight>& lights, const Vec3& center,
                std::vector<std::string>& notes) {
  for (const GltfLight& g : lights) {
    Light l;
    if (g.type == GltfLight::Type::directional) {
      l.directional = true;
      l.position = sc.view.topLeftCorner<3, 3>() * -g.direction;
      l.color = g.color * (g.intensity / kLumensPerWatt);
    } else {
      l.position = (sc.view * g.position.homogeneous()).head<3>();
      const double d2 = std::max((g.position - center).squaredNorm(), 1e-12);
      l.color = g.color * (g.intensity / kLumensPerWatt / d2);
      if (g.type == GltfLight::Type::spot)
        notes.push_back(g.where + ": a spot light, drawn as a point light (no cone)");
    }
    sc.world.lights.push_back(l);
  }
}

struct GltfPlacements {  // the cameras and lights of a scene's glTF objects, in world space
  std::vector<GltfCamera> cameras;
  std::vector<GltfLight> lights;
};

// The objects of glTF file `file` (resolved), placed by `model`, into the scene.
void add_gltf(Scene& sc, const std::string& file, const Mat4& model, int resolution,
              GltfPlacements& out) {
  GltfObjects g = gltf_objects(file, model, resolution, sc.notes);
  for (RenderObject& ob : g.objects) sc.world.objects.push_back(std::move(ob));
  // Cameras and lights are placed by the object's model transform too.
  for (GltfCamera& c : g.asset.cameras) {
    c.camera_to_world = model * c.camera_to_world;
    out.cameras.push_back(c);
  }
  for (GltfLight& l : g.asset.lights) {
    l.position = (model * l.position.homogeneous()).head<3>();
    l.direction = model.topLeftCorner<3, 3>() * l.direction;
    out.lights.push_back(l);
  }
}

// The triangles `tris` of `m` as a mesh of their own (vertices renumbered in order of use;
// corner tangents and polygon numbers kept).
TriangleMesh submesh(const TriangleMesh& m, const std::vector<int>& tris) {
  TriangleMesh out;
  std::vector<int> index(m.positions.size(), -1);
  for (const int t : tris) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(
          m.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)]);
      if (index[v] < 0) {
        index[v] = static_cast<int>(out.positions.size());
        out.positions.push_back(m.positions[v]);
        if (!m.normals.empty()) out.normals.push_back(m.normals[v]);
        if (!m.uvs.empty()) out.uvs.push_back(m.uvs[v]);
      }
      tri[static_cast<std::size_t>(k)] = index[v];
      if (!m.corner_tangents.empty())
        out.corner_tangents.push_back(
            m.corner_tangents[3 * static_cast<std::size_t>(t) + static_cast<std::size_t>(k)]);
    }
    out.triangles.push_back(tri);
    if (!m.faces.empty()) out.faces.push_back(m.faces[static_cast<std::size_t>(t)]);
  }
  return out;
}

// An OBJ's objects: one per usemtl group, with its MTL material (scene/mtl.hpp): Kd the
// albedo (times map_Kd, sRGB, through -o/-s), Ks's mean the specular weight, Ns the shininess,
// d the opacity; norm a normal map (OpenGL convention), else bump a height map of amplitude
// -bm in model units. Relative texture names are read beside the MTL file.
void add_obj(Scene& sc, const std::string& file, const Mat4& model, int resolution) {
  TriangleMesh mesh = read_triangle_mesh(file);
  if (!mesh.normals.empty() && !mesh.uvs.empty()) mesh.corner_tangents = mikktspace_tangents(mesh);
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  std::vector<MtlMaterial> library;
  std::vector<std::string> library_files;
  for (const std::string& lib : mesh.material_libraries) {
    const std::string path = (folder / lib).lexically_normal().string();
    std::vector<MtlMaterial> mats = read_mtl(path);
    for (MtlMaterial& m : mats) library.push_back(std::move(m)), library_files.push_back(path);
  }
  // Group the triangles by material (−1: none; in order of first use).
  std::vector<int> group_of(mesh.material_names.size() + 1, -1);
  std::vector<std::vector<int>> groups;
  std::vector<int> group_material;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int m = mesh.triangle_materials.empty() ? -1 : mesh.triangle_materials[t];
    int& g = group_of[static_cast<std::size_t>(m + 1)];
    if (g < 0)
      g = static_cast<int>(groups.size()), groups.emplace_back(), group_material.push_back(m);
    groups[static_cast<std::size_t>(g)].push_back(static_cast<int>(t));
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    RenderObject ob;
    ob.model = model;
    ob.resolution = resolution;
    const int mi = group_material[g];
    const MtlMaterial* mtl = nullptr;
    std::string mtl_file;
    if (mi >= 0) {
      const std::string& name = mesh.material_names[static_cast<std::size_t>(mi)];
      for (std::size_t k = 0; k < library.size() && !mtl; ++k)
        if (library[k].name == name) mtl = &library[k], mtl_file = library_files[k];
      if (!mtl)
        throw MtlError(file + ": usemtl " + name + ": no such material in " +
                       (mesh.material_libraries.empty()
                            ? std::string("its libraries (it has no mtllib)")
                            : "its mtllib files"));
    }
    TriangleMesh part = groups.size() == 1 ? std::move(mesh) : submesh(mesh, groups[g]);
    const bool has_uvs = !part.uvs.empty();
    const std::string where = mtl ? file + " (usemtl " + mtl->name + ")" : file;
    ob.surface = detail::asset_surface_set(std::move(part), where, true);
    if (mtl) {
      const std::string at = mtl_file + ":" + std::to_string(mtl->line) + " (" + mtl->name + ")";
      const std::filesystem::path mfolder = std::filesystem::path(mtl_file).parent_path();
      const auto image = [&](const MtlTexture& t, const char* key) {
        if (!has_uvs)
          throw MtlError(at + ": " + key + " needs texture coordinates; " + file + " has none");
        try {
          return read_image((mfolder / t.file).lexically_normal().string());
        } catch (const ImageError& e) {
          throw MtlError(at + ": " + key + ": " + e.what());
        }
      };
      Material& m = ob.material;
      m.albedo = mtl->Kd;
      m.specular = mtl->Ks.mean();
      m.shininess = mtl->Ns;
      m.opacity = mtl->d;
      if (mtl->map_Kd) {
        m.texture = std::make_shared<Texture>(image(*mtl->map_Kd, "map_Kd"), true);
        const Wrap w = mtl->map_Kd->clamp ? Wrap::clamp_to_edge : Wrap::repeat;
        m.sampler = {w, w, Filter::trilinear};
        m.texture_transform = mtl->map_Kd->transform;
      }
      if (mtl->norm) {
        NormalMapLookup lookup;
        lookup.sampler.wrap_s = lookup.sampler.wrap_t =
            mtl->norm->clamp ? Wrap::clamp_to_edge : Wrap::repeat;
        lookup.transform = mtl->norm->transform;
        ob.bump = std::make_shared<NormalMapDisplacement>(
            std::make_shared<Texture>(image(*mtl->norm, "norm")), NormalMapConvention::opengl,
            lookup, nullptr);
        m.bump_method = NormalMethod::first_order;  // as for glTF normal textures
        if (mtl->bump) sc.notes.push_back(at + ": bump is not drawn (norm is)");
      } else if (mtl->bump) {
        if (!mtl->bump->transform.identity())
          sc.notes.push_back(at + ": the bump map's -o and -s are not applied");
        ob.bump =
            std::make_shared<HeightMap>(image(*mtl->bump, "bump"), mtl->bump->bump_multiplier,
                                        mtl->bump->clamp ? Wrap::clamp_to_edge : Wrap::repeat);
        m.bump_method = NormalMethod::first_order;  // Blinn's, as engines bump a mesh
      }
      if (!mtl->unsupported.empty()) {  // one line per material
        std::string list;
        for (std::size_t k = 0; k < mtl->unsupported.size(); ++k) {
          const auto& u = mtl->unsupported;
          if (std::find(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(k), u[k]) ==
              u.begin() + static_cast<std::ptrdiff_t>(k))
            list += (list.empty() ? "" : ", ") + u[k];
        }
        sc.notes.push_back(at + ": not drawn: " + list);
      }
    }
    sc.world.objects.push_back(std::move(ob));
  }
}

// The camera (unless the scene has its own) and the lights of a scene with glTF objects.
void finish_gltf(Scene& sc, const GltfPlacements& g, bool own_camera, bool width_given) {
  const auto [lo, hi] = world_bounds(sc.world.objects);
  if (!own_camera) {
    if (!g.cameras.empty())
      use_camera(sc, g.cameras.front(), lo, hi, width_given);
    else
      frame_bounds(sc, lo, hi);
  }
  add_lights(sc, g.lights, (lo + hi) / 2, sc.notes);
  if (sc.world.lights.empty()) {  // a default light: from above the viewer's left shoulder
    Light l;
    l.directional = true;
    l.position = Vec3(-0.4, 0.6, 1).normalized();
    sc.world.lights.push_back(l);
  }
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
    sc.settings.background_environment =
        s.choice_or("background", {"clear", "environment"}) == "environment";
    sc.settings.target = s.choice_or("target", kRenderTargetNames, RenderTarget::rgba8);
    sc.settings.framebuffer_srgb = s.bool_or("framebuffer_srgb", false);
    sc.settings.samples = static_cast<int>(s.integer_or("samples", 1, 1, 8));
    if (sc.settings.samples == 3 || (sc.settings.samples > 4 && sc.settings.samples < 8))
      throw SpecError(s.at("samples"), "must be 1, 2, 4 or 8 (MSAA samples per pixel), got " +
                                           std::to_string(sc.settings.samples));
    sc.settings.supersample = static_cast<int>(s.integer_or("supersample", 1, 1, 64));
    if (sc.settings.supersample > 1 && sc.settings.samples > 1)
      throw SpecError(s.at("supersample"),
                      "the supersampled reference is rendered with "
                      "samples 1, got samples " +
                          std::to_string(sc.settings.samples));
    sc.settings.specular_aa = s.choice_or("specular_aa", kSpecularAANames, SpecularAA::none);
    sc.settings.threads = static_cast<int>(s.integer_or("threads", 0, 0, 1024));
    s.finish();
  }
  // Without a camera, a scene with glTF objects takes the first glTF camera, or frames its bounds.
  bool any_asset = false;
  if (r.has("objects") && r.field("objects").is_array())
    for (const json& o : r.field("objects")) any_asset |= o.is_object() && o.contains("gltf");
  const bool own_camera = r.has("camera") || !any_asset;
  const bool width_given =
      r.has("settings") && r.field("settings").is_object() && r.field("settings").contains("width");
  if (own_camera) {
    Reader c(r.field("camera"), r.at("camera"));
    c.type_optional();
    if (c.has("look_at")) {
      Reader l(c.field("look_at"), c.at("look_at"));
      l.type_optional();
      const Vec3 eye = vec3_of(l.field("eye"), l.at("eye")),
                 center = vec3_of(l.field("center"), l.at("center"));
      const Vec3 up = l.has("up") ? vec3_of(l.field("up"), l.at("up")) : Vec3(0, 0, 1);
      l.finish();
      sc.view = construct(
          l, [&] { return look_at(eye, center, up); });  // a degenerate camera names its field
    } else {
      sc.view = transform_of(c.field("view"), c.at("view"));
    }
    sc.fovy = c.number_or("fovy", 40);
    sc.near = c.number_or("near", 0.5);
    sc.far = c.number_or("far", 100);
    if (!(sc.fovy > 0 && sc.fovy < 180))
      throw SpecError(c.at("fovy"), "must be between 0 and 180 degrees, got " + num(sc.fovy));
    if (!(sc.near > 0)) throw SpecError(c.at("near"), "must be positive, got " + num(sc.near));
    if (!(sc.far > sc.near))
      throw SpecError(c.at("far"),
                      "must be greater than near (" + num(sc.near) + "), got " + num(sc.far));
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
      if (l.has("color")) light.color = vec3_of(l.field("color"), l.at("color"));
      light.directional = l.bool_or("directional", false);
      light.shadow = l.bool_or("shadow", false);
      light.shadow_map_size = static_cast<int>(l.integer_or("shadow_map_size", 2048, 1, 16384));
      l.finish();
      sc.world.lights.push_back(light);
    }
  }
  if (r.has("environment"))
    sc.world.environment = environment_from(r.field("environment"), r.at("environment"), cx);
  const json& obs = r.field("objects");
  if (!obs.is_array()) throw SpecError(r.at("objects"), "expected an array, got " + describe(obs));
  GltfPlacements gltf;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const std::string path = r.at("objects") + "[" + std::to_string(k) + "]";
    Reader o(obs[k], path);
    o.type_optional();
    if (o.has("obj")) {  // {"obj": "model.obj", "model": [TRANSFORM…], "resolution": 1}
      const std::string file = o.string("obj");
      const Mat4 model =
          o.has("model") ? transform_of(o.field("model"), o.at("model")) : Mat4::Identity();
      const int res = static_cast<int>(o.integer_or("resolution", 1, 1, 4096));
      o.finish();
      read_named_file(cx, o.at("obj"), file, [&](const std::string& f) {
        try {
          add_obj(sc, f, model, res);
        } catch (const MtlError& e) {
          throw MeshError(e.what());  // named by the object's JSON path like a mesh error
        }
        return 0;
      });
      continue;
    }
    if (o.has("gltf")) {  // {"gltf": "model.glb", "model": [TRANSFORM…], "resolution": 1}
      const std::string file = o.string("gltf");
      const Mat4 model =
          o.has("model") ? transform_of(o.field("model"), o.at("model")) : Mat4::Identity();
      const int res = static_cast<int>(o.integer_or("resolution", 1, 1, 4096));
      o.finish();
      read_named_file(cx, o.at("gltf"), file, [&](const std::string& f) {
        add_gltf(sc, f, model, res, gltf);
        return 0;
      });
      continue;
    }
    RenderObject ob;
    ob.surface = surface_set_from(o.field("surface"), o.at("surface"), cx);
    if (o.has("bump")) ob.bump = bump_from(o.field("bump"), o.at("bump"), cx);
    if (o.has("model")) ob.model = transform_of(o.field("model"), o.at("model"));
    if (o.has("resolution") && o.field("resolution").is_array()) {
      const json& rr = o.field("resolution");
      if (rr.size() != 2)
        throw SpecError(
            o.at("resolution"),
            "expected N or [N_u, N_v], whole numbers from 1 to 4096, got " + describe(rr));
      ob.resolution =
          static_cast<int>(Reader::as_integer(rr[0], o.at("resolution") + "[0]", 1, 4096));
      ob.resolution_v =
          static_cast<int>(Reader::as_integer(rr[1], o.at("resolution") + "[1]", 1, 4096));
    } else {
      // A mesh's faces are its triangles: one cell each by default (the mesh as it is).
      ob.resolution =
          static_cast<int>(o.integer_or("resolution", ob.surface.mesh ? 1 : 32, 1, 4096));
    }
    if (o.has("material")) ob.material = material_from(o.field("material"), o.at("material"), cx);
    ob.displace = o.bool_or("displace", false);
    if (ob.displace && !ob.bump)
      throw SpecError(o.at("displace"), "true displacement needs a bump");
    if (ob.material.reflection == Reflection::planar_mirror && ob.surface.face_count() != 1)
      throw SpecError(o.at("material.reflection"),
                      "a planar mirror must be a one-face (flat) surface");
    o.finish();
    sc.world.objects.push_back(std::move(ob));
  }
  r.finish();
  if (any_asset) finish_gltf(sc, gltf, own_camera, width_given);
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

Scene make_obj_scene(const std::filesystem::path& file) {
  Scene sc;
  try {
    add_obj(sc, file.string(), Mat4::Identity(), 1);
  } catch (const MtlError& e) {
    throw MeshError(e.what());
  }
  finish_gltf(sc, {}, false, false);
  return sc;
}

Scene make_gltf_scene(const std::filesystem::path& file) {
  Scene sc;
  GltfPlacements g;
  add_gltf(sc, file.string(), Mat4::Identity(), 1, g);
  finish_gltf(sc, g, false, false);
  return sc;
}

Image render(const Scene& s, RenderStats* stats) {
  return render(s.world, s.view, s.projection(), s.settings, stats);
}

}  // namespace wrinkle::scene
