// Control-mesh reading. OFF and PLY go through OpenMesh; OBJ is parsed here, because
// OpenMesh's OBJ reader keeps neither the `vt` index of each corner nor OpenSubdiv's `t`
// tags, and drops bad faces silently where we must refuse them.
#include "wrinkle/surface/mesh_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include <unistd.h>

#include "../core/detail/atomic_write.hpp"
#include "../core/detail/path.hpp"
#include "../core/detail/validate.hpp"
#include "detail/openmesh_io.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::surface {

namespace {

// --- OBJ ---------------------------------------------------------------------------------

struct ObjParser {
  const std::string& name;
  ControlMesh mesh;
  std::vector<Vec2> vt;
  std::map<std::pair<double, double>, int> weld;  // equal vt values share one index
  long line_no = 0;
  int material = -1;  // the current usemtl

  [[noreturn]] void fail(const std::string& what) const {
    throw MeshError(name + ":" + std::to_string(line_no) + ": " + what);
  }

  // A token parsed whole as a double ("nan" and "inf" included, so that they can be refused
  // by name rather than as a syntax error).
  static bool number(std::istringstream& s, double& x) {
    std::string token;
    if (!(s >> token)) return false;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), x);
    return r.ec == std::errc() && r.ptr == token.data() + token.size();
  }

  // OBJ indices are 1-based, negative ones count back from the end.
  int resolve(long idx, std::size_t count, const char* what) const {
    const long n = static_cast<long>(count);
    const long r = idx > 0 ? idx - 1 : n + idx;
    if (idx == 0 || r < 0 || r >= n)
      fail(std::string(what) + " index " + std::to_string(idx) + " out of range (" +
           std::to_string(n) + " defined so far)");
    return static_cast<int>(r);
  }

  void face(std::istringstream& s) {
    std::string corner;
    int count = 0;
    bool with_uv = false, without_uv = false, with_n = false, without_n = false;
    while (s >> corner) {
      long vi = 0, ti = 0, ni = 0;
      const char* p = corner.data();
      const char* end = p + corner.size();
      auto r = std::from_chars(p, end, vi);
      if (r.ec != std::errc()) fail("malformed face corner '" + corner + "'");
      p = r.ptr;
      if (p < end && *p == '/') {
        ++p;
        if (p < end && *p != '/') {
          r = std::from_chars(p, end, ti);
          if (r.ec != std::errc()) fail("malformed face corner '" + corner + "'");
          p = r.ptr;
        }
        if (p < end && *p == '/') {  // normal index (subdivision ignores it: the limit has its own)
          ++p;
          r = std::from_chars(p, end, ni);
          if (r.ec != std::errc()) fail("malformed face corner '" + corner + "'");
          p = r.ptr;
        }
      }
      if (p != end) fail("malformed face corner '" + corner + "'");
      mesh.face_vertices.push_back(resolve(vi, mesh.positions.size(), "vertex"));
      if (ti != 0) {
        const Vec2 t = vt[static_cast<std::size_t>(resolve(ti, vt.size(), "texture"))];
        const auto key = std::make_pair(t.x(), t.y());
        auto it = weld.find(key);
        if (it == weld.end()) {
          it = weld.emplace(key, static_cast<int>(mesh.uvs.size())).first;
          mesh.uvs.push_back(t);
        }
        mesh.face_uvs.push_back(it->second);
        with_uv = true;
      } else {
        without_uv = true;
      }
      if (ni != 0) {
        mesh.face_normals.push_back(resolve(ni, mesh.normals.size(), "normal"));
        with_n = true;
      } else {
        without_n = true;
      }
      ++count;
    }
    if (with_uv && without_uv) fail("face mixes corners with and without texture coordinates");
    if (with_n && without_n) fail("face mixes corners with and without normals");
    if (with_n != (mesh.face_normals.size() == mesh.face_vertices.size()))
      fail("some faces have normals and others do not");
    if (with_uv != (mesh.face_uvs.size() == mesh.face_vertices.size()))
      fail("some faces have texture coordinates and others do not");
    mesh.face_sizes.push_back(count);
    mesh.face_lines.push_back(line_no);
    if (material >= 0 || !mesh.face_materials.empty()) {
      mesh.face_materials.resize(mesh.face_sizes.size() - 1, -1);
      mesh.face_materials.push_back(material);
    }
  }

  void tag(std::istringstream& s) {
    std::string kind, counts;
    if (!(s >> kind >> counts)) fail("malformed tag");
    // "ni/nf/ns", each a whole number no larger than the words left on the line (a fuzzed
    // "2/5555…51/0" asked for 4 GB of arguments; sscanf's %d on it was undefined behavior).
    std::vector<std::string> rest;
    for (std::string w; s >> w;) rest.push_back(w);
    s.clear();
    int n[3] = {0, 0, 0};
    {
      const char* p = counts.data();
      const char* const end = counts.data() + counts.size();
      for (int k = 0; k < 3; ++k) {
        const auto r = std::from_chars(p, end, n[k]);
        if (r.ec != std::errc() || n[k] < 0 || static_cast<std::size_t>(n[k]) > rest.size() ||
            (k < 2 && (r.ptr == end || *r.ptr != '/')) || (k == 2 && r.ptr != end))
          fail("malformed tag counts '" + counts.substr(0, 40) +
               "' (expected ni/nf/ns, at most the arguments on the line)");
        p = r.ptr + (k < 2 ? 1 : 0);
      }
    }
    const int ni = n[0], nf = n[1];
    std::vector<long> ints(static_cast<std::size_t>(ni));
    std::vector<double> floats(static_cast<std::size_t>(nf));
    std::istringstream args([&] {
      std::string joined;
      for (const std::string& w : rest) joined += w + ' ';
      return joined;
    }());
    for (long& x : ints)
      if (!(args >> x)) fail("tag '" + kind + "': missing integer argument");
    for (double& x : floats)
      if (!(args >> x)) fail("tag '" + kind + "': missing float argument");
    const auto vertex = [&](long i) {
      if (i < 0 || i >= static_cast<long>(mesh.positions.size()))
        fail("tag '" + kind + "': vertex " + std::to_string(i) + " out of range");
      return static_cast<int>(i);
    };
    const auto sharp = [&](double x) {
      if (!(std::isfinite(x) && x >= 0))
        fail("tag '" + kind + "': sharpness must be a finite number ≥ 0");
      return x;
    };
    if (kind == "crease") {
      // "t crease 2/1/0 a b s", or OpenSubdiv's chained form 2k/1/0 v0 … with one sharpness.
      if (ni < 2 || nf < 1) fail("tag 'crease' needs at least 2 vertices and a sharpness");
      for (int k = 0; k + 1 < ni; ++k)
        mesh.creases.push_back({vertex(ints[static_cast<std::size_t>(k)]),
                                vertex(ints[static_cast<std::size_t>(k + 1)]), sharp(floats[0])});
    } else if (kind == "corner") {
      if (ni < 1 || nf < 1) fail("tag 'corner' needs a vertex and a sharpness");
      for (int k = 0; k < ni; ++k)
        mesh.corners.push_back(
            {vertex(ints[static_cast<std::size_t>(k)]),
             sharp(floats[std::min<std::size_t>(static_cast<std::size_t>(k), floats.size() - 1)])});
    }
    // Other tags (interpolateboundary, facevaryingpropagatecorners, …) are options, not topology.
  }

  ControlMesh parse(std::istream& in) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_no;
      std::istringstream s(line);
      std::string key;
      if (!(s >> key) || key[0] == '#') continue;
      if (key == "v") {
        Vec3 p;
        if (!(number(s, p.x()) && number(s, p.y()) && number(s, p.z())))
          fail("vertex needs three numbers");
        if (!p.allFinite())
          fail("vertex " + std::to_string(mesh.positions.size() + 1) +
               " (counting from 1) is not finite");
        mesh.positions.push_back(p);
      } else if (key == "vt") {
        Vec2 t;
        if (!(number(s, t.x()) && number(s, t.y()))) fail("texture coordinate needs two numbers");
        if (!t.allFinite()) fail("texture coordinate is not finite");
        vt.push_back(t);
      } else if (key == "vn") {
        Vec3 n;
        if (!(number(s, n.x()) && number(s, n.y()) && number(s, n.z())))
          fail("normal needs three numbers");
        if (!n.allFinite() || n.squaredNorm() == 0)
          fail("normal " + std::to_string(mesh.normals.size() + 1) +
               " (counting from 1) is not finite or is zero");
        mesh.normals.push_back(n);
      } else if (key == "f") {
        face(s);
      } else if (key == "t") {
        tag(s);
      } else if (key == "mtllib") {  // file names (a name with spaces is one word here)
        std::string file;
        while (s >> file) mesh.material_libraries.push_back(file);
      } else if (key == "usemtl") {
        std::string m;
        if (!(s >> m)) fail("usemtl needs a material name");
        const auto it = std::find(mesh.material_names.begin(), mesh.material_names.end(), m);
        material = static_cast<int>(it - mesh.material_names.begin());
        if (it == mesh.material_names.end()) mesh.material_names.push_back(m);
      }
    }
    if (in.bad()) throw MeshError(name + ": read error");
    if (!mesh.has_uvs()) mesh.uvs.clear();
    if (mesh.face_normals.empty()) mesh.normals.clear();
    if (!mesh.face_materials.empty()) mesh.face_materials.resize(mesh.face_sizes.size(), -1);
    mesh.file_index_base = 1;
    return std::move(mesh);
  }
};

}  // namespace

namespace {
// How validation messages name things: "<file>:<line>: face 3 (counting from 1)" and
// "vertex 7 (counting from 1, as OBJ numbers them)" — the file's own numbering.
struct MeshNames {
  const ControlMesh& mesh;
  const std::string& name;

  std::string numbering() const {
    return mesh.file_index_base == 1 ? "counting from 1, as OBJ numbers them" : "counting from 0";
  }
  std::string vertex(int v) const {
    return "vertex " + std::to_string(v + mesh.file_index_base) + " (" + numbering() + ")";
  }
  std::string edge(int a, int b) const {
    return "edge " + std::to_string(a + mesh.file_index_base) + "-" +
           std::to_string(b + mesh.file_index_base) + " (vertices " + numbering() + ")";
  }
  // "<file>:<line>: face 3 (counting from 1)" or "<file>: face 3 (counting from 1)".
  std::string face(int f) const {
    const std::size_t k = static_cast<std::size_t>(f);
    const std::string where =
        k < mesh.face_lines.size() ? name + ":" + std::to_string(mesh.face_lines[k]) : name;
    return where + ": face " + std::to_string(f + 1) + " (counting from 1)";
  }
  std::string face_ref(int f) const {
    const std::size_t k = static_cast<std::size_t>(f);
    return std::to_string(f + 1) +
           (k < mesh.face_lines.size() ? " (line " + std::to_string(mesh.face_lines[k]) + ")" : "");
  }
};
}  // namespace

void validate_control_mesh(const ControlMesh& mesh, const std::string& name) {
  const MeshNames at{mesh, name};
  if (mesh.face_count() == 0) throw MeshError(name + ": no faces");
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    if (!detail::in_range(mesh.positions[i]))
      throw MeshError(name + ": " + at.vertex(static_cast<int>(i)) +
                      (mesh.positions[i].allFinite() ? " has a coordinate of magnitude over 1e30"
                                                     : " is not finite"));
  std::map<std::pair<int, int>, int> directed;  // directed edge → face
  std::map<std::pair<int, int>, int> undirected_uses;
  // The last face each vertex was seen in: a repeat inside a face in O(1), not O(n) per corner
  // (checked pairwise, a 65,536-gon OBJ took 2.7 s to refuse; 0.31 s now, both while two
  // fuzzers ran).
  std::vector<int> seen_in(mesh.positions.size(), -1);
  std::size_t offset = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int n = mesh.face_sizes[static_cast<std::size_t>(f)];
    const std::string face = at.face(f);
    if (n < 3)
      throw MeshError(face + " has " + std::to_string(n) + " vertices (at least 3 needed)");
    if (offset + static_cast<std::size_t>(n) > mesh.face_vertices.size())
      throw MeshError(face + " is truncated");
    for (int k = 0; k < n; ++k) {
      const int a = mesh.face_vertices[offset + static_cast<std::size_t>(k)];
      const int b = mesh.face_vertices[offset + static_cast<std::size_t>((k + 1) % n)];
      if (a < 0 || a >= mesh.vertex_count())
        throw MeshError(face + ": " + at.vertex(a) + " out of range (the mesh has " +
                        std::to_string(mesh.vertex_count()) + " vertices)");
      int& last = seen_in[static_cast<std::size_t>(a)];
      if (last == f) throw MeshError(face + " repeats " + at.vertex(a));
      last = f;
      if (!directed.emplace(std::make_pair(a, b), f).second)
        throw MeshError(face + ": " + at.edge(a, b) +
                        " is used twice in the same direction (faces " +
                        at.face_ref(directed[{a, b}]) + " and " + at.face_ref(f) +
                        ", counting from 1): non-manifold or inconsistently oriented");
      if (++undirected_uses[{std::min(a, b), std::max(a, b)}] > 2)
        throw MeshError(face + ": " + at.edge(a, b) +
                        " is shared by more than two faces (non-manifold)");
    }
    offset += static_cast<std::size_t>(n);
  }
  if (offset != mesh.face_vertices.size())
    throw MeshError(name + ": face index array has extra entries");
  if (mesh.has_uvs()) {
    if (mesh.face_uvs.size() != mesh.face_vertices.size())
      throw MeshError(name + ": " + std::to_string(mesh.face_uvs.size()) +
                      " texture-coordinate indices (face_uvs) for " +
                      std::to_string(mesh.face_vertices.size()) +
                      " face corners (face_vertices): one per corner is needed");
    std::size_t corner = 0;
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < mesh.face_sizes[static_cast<std::size_t>(f)]; ++k, ++corner) {
        const int t = mesh.face_uvs[corner];
        if (t < 0 || t >= static_cast<int>(mesh.uvs.size()))
          throw MeshError(at.face(f) + ", corner " + std::to_string(k + 1) + ": texture index " +
                          std::to_string(t) + " out of range (0-based, " +
                          std::to_string(mesh.uvs.size()) + " texture coordinates)");
      }
  }
  // Creases and corners come from OBJ 't' tags, whose vertex indices count from 0 (OpenSubdiv's
  // shape files), whatever the file's own numbering.
  for (const Crease& c : mesh.creases)
    if (!undirected_uses.count({std::min(c.v0, c.v1), std::max(c.v0, c.v1)}))
      throw MeshError(name + ": crease " + std::to_string(c.v0) + "-" + std::to_string(c.v1) +
                      " (vertices counting from 0, as 't' tags number them) is not an edge");
}

namespace {

void write_obj(std::ostream& out, const TriangleMesh& m) {
  char buf[128];
  out << "# written by wrinkle\n";
  for (const Vec3& p : m.positions) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    out << buf;
  }
  for (const Vec2& t : m.uvs) {
    std::snprintf(buf, sizeof buf, "vt %.17g %.17g\n", t.x(), t.y());
    out << buf;
  }
  for (const Vec3& n : m.normals) {
    std::snprintf(buf, sizeof buf, "vn %.17g %.17g %.17g\n", n.x(), n.y(), n.z());
    out << buf;
  }
  const bool t = !m.uvs.empty(), n = !m.normals.empty();
  for (const auto& tri : m.triangles) {
    out << 'f';
    for (const int k : tri) {
      const int i = k + 1;
      out << ' ' << i;
      if (t && n)
        out << '/' << i << '/' << i;
      else if (t)
        out << '/' << i;
      else if (n)
        out << "//" << i;
    }
    out << '\n';
  }
}

template <class T>
void put(std::ostream& out, T x) {
  out.write(reinterpret_cast<const char*>(&x), sizeof x);  // x86-64 and aarch64 are little-endian
}

void write_ply(std::ostream& out, const TriangleMesh& m,
               const std::vector<Eigen::Vector4d>& tangents) {
  out << "ply\nformat binary_little_endian 1.0\ncomment written by wrinkle\n";
  out << "element vertex " << m.positions.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!m.normals.empty()) out << "property double nx\nproperty double ny\nproperty double nz\n";
  if (!m.uvs.empty()) out << "property double s\nproperty double t\n";
  if (!tangents.empty())
    out << "property double tx\nproperty double ty\nproperty double tz\nproperty double tw\n";
  out << "element face " << m.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    for (int c = 0; c < 3; ++c) put(out, m.positions[i][c]);
    if (!m.normals.empty())
      for (int c = 0; c < 3; ++c) put(out, m.normals[i][c]);
    if (!m.uvs.empty())
      for (int c = 0; c < 2; ++c) put(out, m.uvs[i][c]);
    if (!tangents.empty())
      for (int c = 0; c < 4; ++c) put(out, tangents[i][c]);
  }
  for (const auto& tri : m.triangles) {
    put(out, static_cast<unsigned char>(3));
    for (const int k : tri) put(out, static_cast<std::int32_t>(k));
  }
}

}  // namespace

TangentSplit tangent_split(const TriangleMesh& m) {
  if (m.corner_tangents.size() != 3 * m.triangles.size())
    throw MeshError("split_by_tangents: the mesh has no corner tangents (3 per triangle)");
  const std::size_t nv = m.positions.size();
  TangentSplit r;
  r.tangents.assign(nv, Eigen::Vector4d::Zero());
  r.vertex.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) r.vertex[v] = static_cast<int>(v);
  r.triangles = m.triangles;
  // The copies made of each vertex so far, by index; the first corner sets the original's
  // tangent. Copies are rare (seams), so they are listed only for the vertices that have some.
  std::unordered_map<int, std::vector<int>> copies;
  std::vector<unsigned char> set(nv, 0);
  for (std::size_t f = 0; f < r.triangles.size(); ++f)
    for (std::size_t c = 0; c < 3; ++c) {
      const Eigen::Vector4d& t = m.corner_tangents[3 * f + c];
      int& corner = r.triangles[f][c];
      const auto v = static_cast<std::size_t>(corner);
      if (!set[v]) {
        set[v] = 1, r.tangents[v] = t;
        continue;
      }
      if (r.tangents[v] == t) continue;
      std::vector<int>& mine = copies[corner];
      int found = -1;
      for (const int k : mine)
        if (r.tangents[static_cast<std::size_t>(k)] == t) found = k;
      if (found < 0) {
        found = static_cast<int>(r.vertex.size());
        r.tangents.push_back(t);
        r.vertex.push_back(corner);
        mine.push_back(found);
      }
      corner = found;
    }
  return r;
}

std::vector<Eigen::Vector4d> split_by_tangents(TriangleMesh& m, std::vector<int>* old_vertex) {
  TangentSplit s = tangent_split(m);
  const std::size_t nv = m.positions.size();
  for (std::size_t k = nv; k < s.vertex.size(); ++k) {
    const auto v = static_cast<std::size_t>(s.vertex[k]);
    m.positions.push_back(m.positions[v]);
    if (!m.normals.empty()) m.normals.push_back(m.normals[v]);
    if (!m.uvs.empty()) m.uvs.push_back(m.uvs[v]);
  }
  m.triangles = std::move(s.triangles);
  if (old_vertex) *old_vertex = std::move(s.vertex);
  return std::move(s.tangents);
}

std::size_t mesh_file_bytes(const std::string& path, std::size_t vertices, std::size_t triangles,
                            bool normals, bool uvs, bool tangents) {
  const std::string ext = detail::lower_extension(path);
  if (ext != "obj" && ext != "ply")
    throw MeshError(path + ": unknown mesh format '." + ext +
                    "' for writing (expected .obj or .ply)");
  const std::size_t values = 3 + (normals ? 3 : 0) + (uvs ? 2 : 0);
  // PLY: doubles, and per triangle a count byte and three int32. OBJ: "%.17g" is at most 24
  // characters plus a separator, a line key and newline per attribute, and a corner "a/b/c" of
  // up to three indices of the vertex count's digits, its slashes and a space.
  if (ext == "ply") return 512 + vertices * (values + (tangents ? 4 : 0)) * 8 + triangles * 13;
  std::size_t digits = 1;
  for (std::size_t v = vertices; v >= 10; v /= 10) ++digits;
  const std::size_t attributes = 1 + (normals ? 1 : 0) + (uvs ? 1 : 0);
  return 32 + vertices * (values * 25 + attributes * 4) +
         triangles * (3 * (attributes * (digits + 1) + 1) + 3);
}

void write_triangle_mesh(const std::string& path, const TriangleMesh& m) {
  const std::string ext = detail::lower_extension(path);
  if (ext != "obj" && ext != "ply")
    throw MeshError(path + ": unknown mesh format '." + ext +
                    "' for writing (expected .obj or .ply)");
  if ((!m.normals.empty() && m.normals.size() != m.positions.size()) ||
      (!m.uvs.empty() && m.uvs.size() != m.positions.size()))
    throw MeshError(path + ": normals and texture coordinates must be one per vertex");
  for (const auto& tri : m.triangles)
    for (const int k : tri)
      if (k < 0 || k >= static_cast<int>(m.positions.size()))
        throw MeshError(path + ": triangle index out of range");
  // PLY stores tangents per vertex: split where corners disagree, before the size is known.
  const bool tangents = ext == "ply" && !m.corner_tangents.empty();
  TriangleMesh split;
  std::vector<Eigen::Vector4d> vertex_tangents;
  if (tangents) {
    split = m;
    vertex_tangents = split_by_tangents(split);
  }
  const TriangleMesh& w = tangents ? split : m;
  // No multi-gigabyte file appears without a word.
  check_memory(mesh_file_bytes(path, w.positions.size(), w.triangles.size(), !w.normals.empty(),
                               !w.uvs.empty(), tangents),
               path + ": a mesh file of " + std::to_string(w.positions.size()) + " vertices and " +
                   std::to_string(w.triangles.size()) + " triangles");
  detail::write_atomically<MeshError>(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw MeshError(path + ": cannot create (is the folder writable?)");
    if (ext == "obj")
      write_obj(out, w);
    else
      write_ply(out, w, vertex_tangents);
    out.close();
    if (!out) throw MeshError(path + ": write failed (disk full?)");
  });
}

ControlMesh read_control_mesh(const std::string& path) {
  ControlMesh mesh = read_polygon_mesh(path);
  validate_control_mesh(mesh, path);
  return mesh;
}

ControlMesh read_polygon_mesh(const std::string& path) {
  const std::string ext = detail::lower_extension(path);
  {
    // A mesh in memory (ours, OpenMesh's kernel while reading, the refiner later) takes at most
    // ~64 bytes per byte of its file: larger files are refused before reading (core/limits.hpp).
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec) {
      try {
        check_memory(static_cast<std::size_t>(bytes) * 64,
                     path + ": a mesh file of " + std::to_string(bytes) + " bytes");
      } catch (const Error& e) {
        throw MeshError(e.what());
      }
    }
  }
  ControlMesh mesh;
  if (ext == "obj") {
    std::ifstream in(path);
    if (!in) throw MeshError(path + ": cannot open");
    ObjParser parser{path, {}, {}, {}};
    mesh = parser.parse(in);
  } else if (ext == "off" || ext == "ply") {
    {
      std::ifstream probe(path);
      if (!probe) throw MeshError(path + ": cannot open");
    }
    mesh = read_with_openmesh(path, ext);
  } else {
    throw MeshError(path + ": unknown mesh format '." + ext + "' (expected .obj, .off or .ply)");
  }
  return mesh;
}

TriangleMesh triangulate(const ControlMesh& m, const std::string& name) {
  const auto where = [&](std::size_t f) {
    return name + (f < m.face_lines.size() ? ":" + std::to_string(m.face_lines[f]) : "") +
           ": face " + std::to_string(f + 1);
  };
  const bool uvs = m.has_uvs(), normals = !m.face_normals.empty();
  if (normals && m.face_normals.size() != m.face_vertices.size())
    throw MeshError(name + ": " + std::to_string(m.face_normals.size()) + " corner normals for " +
                    std::to_string(m.face_vertices.size()) + " corners");
  TriangleMesh t;
  // One vertex per distinct (position, uv, normal) index triple, in order of first use.
  std::map<std::array<int, 3>, int> vertex;
  std::vector<int> corner(m.face_vertices.size());
  for (std::size_t c = 0; c < m.face_vertices.size(); ++c) {
    const int v = m.face_vertices[c];
    if (v < 0 || v >= m.vertex_count())
      throw MeshError(name + ": corner " + std::to_string(c) + " names vertex " +
                      std::to_string(v) + " of " + std::to_string(m.vertex_count()));
    const std::array<int, 3> key{v, uvs ? m.face_uvs[c] : -1, normals ? m.face_normals[c] : -1};
    const auto [it, added] = vertex.emplace(key, static_cast<int>(t.positions.size()));
    if (added) {
      t.positions.push_back(m.positions[static_cast<std::size_t>(v)]);
      if (uvs) t.uvs.push_back(m.uvs[static_cast<std::size_t>(key[1])]);
      if (normals) t.normals.push_back(m.normals[static_cast<std::size_t>(key[2])].normalized());
    }
    corner[c] = it->second;
  }
  const bool materials = m.face_materials.size() == m.face_sizes.size();
  int next_face = 0;
  for (std::size_t f = 0, o = 0; f < m.face_sizes.size();
       o += static_cast<std::size_t>(m.face_sizes[f]), ++f) {
    const int k = m.face_sizes[f];
    if (k < 3) throw MeshError(where(f) + " has " + std::to_string(k) + " vertices (at least 3)");
    const int* c = corner.data() + o;
    if (k == 4) {  // as MikkTSpace splits it, and one face to it
      std::array<Vec3, 4> p;
      std::array<Vec2, 4> w{};
      for (int i = 0; i < 4; ++i) {
        p[static_cast<std::size_t>(i)] = t.positions[static_cast<std::size_t>(c[i])];
        if (uvs) w[static_cast<std::size_t>(i)] = t.uvs[static_cast<std::size_t>(c[i])];
      }
      if (quad_split_02(p, w))
        t.triangles.push_back({c[0], c[1], c[2]}), t.triangles.push_back({c[0], c[2], c[3]});
      else
        t.triangles.push_back({c[0], c[1], c[3]}), t.triangles.push_back({c[1], c[2], c[3]});
      t.faces.push_back(next_face), t.faces.push_back(next_face++);
      if (materials)
        t.triangle_materials.insert(t.triangle_materials.end(), 2, m.face_materials[f]);
      continue;
    }
    for (int i = 1; i + 1 < k; ++i) {  // a triangle, or an n-gon's fan: separate faces
      t.triangles.push_back({c[0], c[i], c[i + 1]});
      t.faces.push_back(next_face++);
      if (materials) t.triangle_materials.push_back(m.face_materials[f]);
    }
  }
  t.material_names = m.material_names;
  t.material_libraries = m.material_libraries;
  return t;
}

TriangleMesh read_triangle_mesh(const std::string& path) {
  return triangulate(read_polygon_mesh(path), path);
}

bool quad_split_02(const std::array<Vec3, 4>& p, const std::array<Vec2, 4>& uv) {
  const auto dist2 = [](const auto& a, const auto& b) {
    float s = 0;
    for (int i = 0; i < static_cast<int>(a.size()); ++i) {
      const float d = static_cast<float>(b[i]) - static_cast<float>(a[i]);
      s += d * d;
    }
    return s;
  };
  const float uv02 = dist2(uv[0], uv[2]), uv13 = dist2(uv[1], uv[3]);
  if (uv02 != uv13) return uv02 < uv13;
  return !(dist2(p[1], p[3]) < dist2(p[0], p[2]));
}

}  // namespace wrinkle::surface
