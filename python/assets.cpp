// Assets for engines: glTF export and the engine-loss report (texture/atlas_bake.hpp), the
// same calls `wrinkle export` makes.
#include "common.hpp"

namespace wrinkle::python {

namespace {

EngineAssetOptions asset_options(int resolution, int map_size, const std::string& convention,
                                 bool displace, bool keep_samples) {
  if (resolution < 1 || resolution > 4096)
    throw py::value_error("resolution: must be from 1 to 4096, got " + std::to_string(resolution));
  EngineAssetOptions o;
  o.resolution = resolution;
  o.displace = displace;
  o.map.size = map_size;
  o.map.convention = enum_argument("convention", kNormalMapConventionNames, convention);
  o.map.keep_samples = keep_samples;
  return o;  // map.method: the caller's reference_method
}

DisplacementPtr optional_bump(py::handle bump) {
  return bump.is_none() ? nullptr : make_bump_handle(bump).ptr;
}

py::dict summary(const AngleSummary& s) {
  py::dict d;
  d["max"] = s.max * kPi / 180, d["median"] = s.median * kPi / 180, d["p99"] = s.p99 * kPi / 180;
  d["count"] = s.count;
  return d;
}

py::dict engine_loss_dict(py::handle surface, py::handle bump, int resolution, int map_size,
                          const std::string& convention, bool displace, std::size_t points,
                          unsigned seed, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const DisplacementPtr b = optional_bump(bump);
  if (map_size < 16 || map_size > 16384)
    throw py::value_error("map_size: must be from 16 to 16384, got " + std::to_string(map_size));
  EngineAssetOptions o = asset_options(resolution, map_size, convention, displace, true);
  o.map.method = reference_method(s.set);
  o.threads = batch(threads).threads;
  EngineLossReport r;
  std::size_t vertices = 0, triangles = 0;
  {
    py::gil_scoped_release release;
    const EngineAsset asset = make_engine_asset(s.set, b, o);
    r = engine_loss_report(s.set, b, asset, points, seed);
    vertices = asset.tessellation.mesh.positions.size();
    triangles = asset.tessellation.mesh.triangles.size();
  }
  py::dict d, q;
  for (const EngineLoss* l : {&r.bits8, &r.bits16}) {
    py::dict e = summary(l->angle);
    e["bound"] = l->bound * kPi / 180;
    q[py::int_(l->bits)] = e;
  }
  d["quantization"] = q;
  d["interpolation"] = summary(r.interpolation);
  d["frame"] = summary(r.frame);
  if (r.first_order.count > 0) d["first_order"] = summary(r.first_order);
  d["reference"] = kNormalMethodNames.name(o.map.method);
  d["texels"] = r.texels, d["vertices"] = vertices, d["triangles"] = triangles;
  return d;
}

void export_gltf(const std::string& path, py::handle surface, py::handle bump, int resolution,
                 int map_size, int map_bits, const std::string& convention, bool displace,
                 int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const DisplacementPtr b = optional_bump(bump);
  if (displace && !b) throw py::value_error("displace: needs a bump");
  if (b && !displace && map_size == 0)
    throw py::value_error(
        "map_size: a bump without displace=True goes into the normal map; give map_size (or "
        "displace=True to put it into the geometry)");
  if (map_size != 0 && (map_size < 16 || map_size > 16384))
    throw py::value_error("map_size: must be 0 (no map) or from 16 to 16384, got " +
                          std::to_string(map_size));
  if (map_bits != 8 && map_bits != 16)
    throw py::value_error("map_bits: must be 8 or 16, got " + std::to_string(map_bits));
  EngineAssetOptions o = asset_options(resolution, map_size, convention, displace, false);
  o.map.method = reference_method(s.set);
  o.threads = batch(threads).threads;
  py::gil_scoped_release release;
  EngineAsset asset = make_engine_asset(s.set, b, o);
  GltfExport out;
  out.mesh = std::move(asset.tessellation.mesh);
  out.normal_map = std::move(asset.bake.map);
  out.normal_map_bits = map_bits;
  write_gltf(path, out);
}

}  // namespace

void bind_assets(py::module_& m) {
  m.def("engine_loss", &engine_loss_dict, py::arg("surface"), py::arg("bump") = py::none(),
        py::arg("resolution") = 16, py::arg("map_size") = 1024, py::arg("convention") = "opengl",
        py::arg("displace") = false, py::arg("points") = 65536, py::arg("seed") = 1,
        py::arg("threads") = 0,
        "engine_loss(surface, bump=None, resolution=16, map_size=1024, convention='opengl',\n"
        "            displace=False, points=65536, seed=1, threads=0) -> dict\n\n"
        "How far a glTF engine's normal is from the exact one on the mesh and map that\n"
        "`export` writes (as `wrinkle export --report`). Each entry is a dict of 'max',\n"
        "'median', 'p99' (radians) and 'count':\n"
        "'quantization': {8: ..., 16: ...}, the map stored at that depth and decoded in the\n"
        "mesh's interpolated frame, at every covered texel center, with its 'bound';\n"
        "'interpolation': the float map filtered bilinearly at `points` random points between\n"
        "texel centers (where all four taps are covered);\n"
        "'frame': the float map decoded in an orthonormalized frame at the texel centers;\n"
        "'first_order': the first-order (Blinn) normal at the texel centers (with a bump).\n"
        "Also 'reference' (the normal compared with: 'exact', or 'first-order' of the shading\n"
        "normals on a triangle mesh), 'texels', 'vertices', 'triangles'.");
  m.def("export", &export_gltf, py::arg("path"), py::arg("surface"), py::arg("bump") = py::none(),
        py::arg("resolution") = 16, py::arg("map_size") = 0, py::arg("map_bits") = 8,
        py::arg("convention") = "opengl", py::arg("displace") = false, py::arg("threads") = 0,
        "export(path, surface, bump=None, resolution=16, map_size=0, map_bits=8,\n"
        "       convention='opengl', displace=False, threads=0)\n\n"
        "Writes the surface as glTF 2.0 (.glb or .gltf), as `wrinkle export`: the welded mesh at\n"
        "`resolution` cells a face side with its atlas UVs and MikkTSpace tangents, and with\n"
        "map_size > 0 a normal map baked against that mesh's own frame. A bump needs map_size\n"
        "or displace=True (the bump in the geometry; the map then carries what the mesh does\n"
        "not resolve).");
}

}  // namespace wrinkle::python
