// OFF and PLY control meshes through OpenMesh (its headers stay in this file).
//
// Built with -Wno-maybe-uninitialized (src/CMakeLists.txt): GCC 12 reports a false positive
// inside OpenMesh's PropertyT<T>::push_back at RelWithDebInfo.
#include "../internal/openmesh_io.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

namespace wrinkle {

namespace {

// --- OFF / PLY via OpenMesh ----------------------------------------------------------------

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

// The face count a file's header declares, to catch faces OpenMesh dropped.
long declared_faces(const std::string& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (ext == "off") {
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::string first;
      if (!(s >> first) || first[0] == '#' || first.find("OFF") != std::string::npos) continue;
      long nv, nf;
      std::istringstream c(line);
      if (c >> nv >> nf) return nf;
      return -1;
    }
  } else {
    while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream s(line);
      std::string a, b;
      long n;
      if (s >> a >> b >> n && a == "element" && b == "face") return n;
    }
  }
  return -1;
}

}  // namespace

ControlMesh read_with_openmesh(const std::string& path, const std::string& ext) {
  PolyMesh m;
  m.request_vertex_texcoords2D();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexTexCoord;
  // OpenMesh reports problems on its own streams; wrinkle reports them as errors instead.
  std::ostringstream sink;
  std::streambuf* old = std::cerr.rdbuf(sink.rdbuf());
  const bool ok = OpenMesh::IO::read_mesh(m, path, opt);
  std::cerr.rdbuf(old);
  if (!ok) throw MeshError(path + ": cannot read as " + ext + " (unreadable, truncated or malformed)");
  const long declared = declared_faces(path, ext);
  if (declared >= 0 && static_cast<long>(m.n_faces()) != declared)
    throw MeshError(path + ": " + std::to_string(declared - static_cast<long>(m.n_faces())) + " of " +
                    std::to_string(declared) +
                    " faces could not be added (a repeated vertex, fewer than 3 vertices, or a non-manifold edge)");
  if (sink.str().find("complex") != std::string::npos)
    throw MeshError(path + ": non-manifold edge (OpenMesh: complex edge)");
  ControlMesh mesh;
  for (const auto v : m.vertices()) {
    const auto p = m.point(v);
    mesh.positions.emplace_back(p[0], p[1], p[2]);
  }
  if (static_cast<std::size_t>(m.n_vertices()) != mesh.positions.size())
    throw MeshError(path + ": vertex count mismatch");
  for (const auto f : m.faces()) {
    int n = 0;
    for (const auto v : m.fv_range(f)) mesh.face_vertices.push_back(v.idx()), ++n;
    mesh.face_sizes.push_back(n);
  }
  if (opt.vertex_has_texcoord()) {
    for (const auto v : m.vertices()) {
      const auto t = m.texcoord2D(v);
      mesh.uvs.emplace_back(t[0], t[1]);
    }
    mesh.face_uvs = mesh.face_vertices;  // per-vertex UVs: the corner's UV is its vertex's
  }
  return mesh;
}


}  // namespace wrinkle
