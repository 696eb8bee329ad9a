// OFF and PLY control meshes through OpenMesh (its headers stay in this file).
//
// Built with -Wno-maybe-uninitialized (src/CMakeLists.txt): GCC 12 reports a false positive
// inside OpenMesh's PropertyT<T>::push_back at RelWithDebInfo.
#include "../internal/openmesh_io.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <vector>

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

// OpenMesh reserves memory for the element counts a header declares before reading them: a
// 30-byte file declaring 10⁹ vertices made it allocate gigabytes and hang (found by fuzzing).
// The header is checked first: a known OFF keyword, and no more elements than the file has
// bytes (every element takes at least one).
void check_header(const std::string& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw MeshError(path + ": cannot open");
  const long long bytes = static_cast<long long>(in.tellg());
  in.seekg(0);
  const auto too_many = [&](long long n, const char* what) {
    if (n < 0 || n > bytes)
      throw MeshError(path + ": the header declares " + std::to_string(n) + " " + what + ", more than the file's " +
                      std::to_string(bytes) + " bytes can hold");
  };
  std::string line;
  if (ext == "off") {
    std::string keyword;
    if (!(in >> keyword)) throw MeshError(path + ": empty OFF file");
    // [ST][C][N][4][n]OFF, optionally followed by BINARY.
    std::size_t k = 0;
    for (const char c : std::string("STCN4n"))
      if (k < keyword.size() && keyword[k] == c) ++k;
    if (keyword.substr(k) != "OFF") throw MeshError(path + ": not an OFF file (keyword '" + keyword.substr(0, 16) + "')");
    std::getline(in, line);
    if (line.find("BINARY") != std::string::npos) {
      unsigned char b[12];
      if (!in.read(reinterpret_cast<char*>(b), 12)) throw MeshError(path + ": truncated OFF header");
      for (int i = 0; i < 3; ++i)
        too_many((static_cast<long long>(b[4 * i]) << 24) | (b[4 * i + 1] << 16) | (b[4 * i + 2] << 8) | b[4 * i + 3],
                 i == 0 ? "vertices" : i == 1 ? "faces" : "edges");
      return;
    }
    long long n[3] = {0, 0, 0};
    int got = 0;
    std::string tok;
    while (got < 3 && in >> tok) {
      if (tok[0] == '#') {
        std::getline(in, line);
        continue;
      }
      char* end = nullptr;
      const long long x = std::strtoll(tok.c_str(), &end, 10);
      if (end == tok.c_str() || *end) throw MeshError(path + ": OFF header: expected counts, got '" + tok.substr(0, 16) + "'");
      n[got++] = x;
    }
    if (got < 2) throw MeshError(path + ": OFF header: missing vertex and face counts");
    too_many(n[0], "vertices"), too_many(n[1], "faces"), too_many(n[2], "edges");
    // OpenMesh reads a face's declared vertex count of indices whatever follows (a face line
    // "3429496729 …" kept it looping for minutes; fuzzing): each face line must list its count.
    std::getline(in, line);  // the rest of the counts line
    long long vertices_left = n[0], faces_left = n[1];
    while (faces_left > 0 && std::getline(in, line)) {
      std::istringstream ls(line);
      std::vector<std::string> words;
      for (std::string t; ls >> t;) {
        if (t[0] == '#') break;
        words.push_back(t);
      }
      if (words.empty()) continue;
      if (vertices_left > 0) {
        --vertices_left;
        continue;
      }
      --faces_left;
      char* end = nullptr;
      const long long valence = std::strtoll(words[0].c_str(), &end, 10);
      if (end == words[0].c_str() || *end || valence < 1 || valence > static_cast<long long>(words.size()) - 1)
        throw MeshError(path + ": OFF face line declares " + words[0].substr(0, 20) + " vertices but lists " +
                        std::to_string(words.size() - 1));
    }
    return;
  }
  // PLY: OpenMesh loops on a header without end_header or with a malformed property (fuzzing):
  // the header must be well-formed before OpenMesh sees it.
  static const std::set<std::string> types = {"char",  "uchar",  "short", "ushort", "int",    "uint",   "float",  "double",
                                              "int8",  "uint8",  "int16", "uint16", "int32",  "uint32", "float32", "float64"};
  const auto bad = [&](const std::string& what) { throw MeshError(path + ": PLY header: " + what); };
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) bad("the first line must be 'ply'");
  long long total = 0;
  bool ended = false, has_format = false, ascii = false;
  std::vector<std::pair<long long, bool>> elements;  // count, first property is a list
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") {
      ended = true;
      break;
    }
    std::istringstream ls(line);
    std::string a;
    if (!(ls >> a) || a == "comment" || a == "obj_info") continue;
    if (a == "format") {
      std::string f, v;
      if (!(ls >> f >> v) || (f != "ascii" && f != "binary_little_endian" && f != "binary_big_endian") || v != "1.0")
        bad("unknown format line '" + line.substr(0, 60) + "'");
      has_format = true;
      ascii = f == "ascii";
    } else if (a == "element") {
      std::string name, count;
      if (!(ls >> name >> count)) bad("element without a name and count");
      char* end = nullptr;
      const long long n = std::strtoll(count.c_str(), &end, 10);
      if (end == count.c_str() || *end) bad("element '" + name + "': count '" + count.substr(0, 16) + "' is not a number");
      too_many(n, ("'" + name + "' elements").c_str());
      total += n;
      too_many(total, "elements");
      elements.emplace_back(n, false);
    } else if (a == "property") {
      // OpenMesh dereferences the current element: a property before any crashed it (fuzzing).
      if (elements.empty()) bad("property before any element");
      std::string t, t2, t3, name;
      if (!(ls >> t)) bad("empty property");
      if (t == "list") {
        if (!(ls >> t2 >> t3 >> name) || !types.count(t2) || !types.count(t3)) bad("malformed list property '" + line.substr(0, 60) + "'");
        if (!elements.empty() && !elements.back().second) elements.back().second = true;
      } else if (!types.count(t) || !(ls >> name)) {
        bad("malformed property '" + line.substr(0, 60) + "'");
      }
    } else {
      bad("unknown header line '" + line.substr(0, 60) + "' (is end_header missing?)");
    }
  }
  if (!has_format) bad("no format line");
  if (!ended) bad("no end_header");
  if (!ascii) return;  // binary lists have 1-byte or fixed-width counts read with the data
  // ASCII lists: OpenMesh reads a list's declared length of values whatever the line holds
  // (fuzzing: a face "342949672 …" made it loop); each list line must hold what it declares.
  long long line_no = 0;
  for (const auto& [count, list_first] : elements) {
    for (long long i = 0; i < count; ++i) {
      if (!std::getline(in, line)) return;  // truncated: OpenMesh's own check reports it
      ++line_no;
      if (!list_first) continue;
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      if (tok.empty()) bad("empty list line " + std::to_string(line_no) + " after the header");
      char* end = nullptr;
      const long long k = std::strtoll(tok[0].c_str(), &end, 10);
      if (end == tok[0].c_str() || *end || k < 0 || k > static_cast<long long>(tok.size()) - 1)
        bad("line " + std::to_string(line_no) + " after the header declares " + tok[0].substr(0, 20) + " values but lists " +
            std::to_string(tok.size() - 1));
    }
  }
}

}  // namespace

ControlMesh read_with_openmesh(const std::string& path, const std::string& ext) {
  check_header(path, ext);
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
