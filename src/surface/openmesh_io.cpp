// OFF and PLY control meshes through OpenMesh (its headers stay in this file).
//
// Built with -Wno-maybe-uninitialized (src/CMakeLists.txt): GCC 12 reports a false positive
// inside OpenMesh's PropertyT<T>::push_back at RelWithDebInfo.
#include "detail/openmesh_io.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

namespace wrinkle::surface {

namespace {

// --- OFF / PLY via OpenMesh ----------------------------------------------------------------

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

// OpenMesh's importer compares every pair of a face's vertices (ImporterT::add_face), n²/2 for
// a face of n: a 65,535-gon in a 131 KB file is 2·10⁹ comparisons; at 1024, at most 256 per
// byte of a binary file.
constexpr long long kMaxFaceVertices = 1024;
const std::string kFaceLimit =
    "; OFF and PLY faces may have at most 1024 (OpenMesh's import compares every pair of a face's "
    "vertices)";

// The element counts a file declares.
struct Declared {
  long long vertices = 0, faces = 0;
};

// The file under check, read as OpenMesh will read it.
class Source {
 public:
  explicit Source(const std::string& path)
      : in(path, std::ios::binary | std::ios::ate), path_(path) {
    if (!in) throw MeshError(path + ": cannot open");
    bytes_ = static_cast<long long>(in.tellg());
    in.seekg(0);
  }

  std::ifstream in;

  [[noreturn]] void fail(const std::string& what) const { throw MeshError(path_ + ": " + what); }
  long long bytes() const { return bytes_; }
  long long left() { return bytes_ - static_cast<long long>(in.tellg()); }

  // OpenMesh reserves memory for the element counts a header declares before reading them: a
  // 30-byte file declaring 10⁹ vertices made it allocate gigabytes and hang (found by fuzzing).
  // No more elements than the file has bytes (every element takes at least one).
  void at_most_bytes(long long n, const std::string& what) const {
    if (n < 0 || n > bytes_)
      fail("the header declares " + std::to_string(n) + " " + what + ", more than the file's " +
           std::to_string(bytes_) + " bytes can hold");
  }

  // One whitespace-separated token read as T with `>>`, refused unless the number is the whole
  // token. OpenMesh's readers extract numbers with `>>`, which stops inside a token ("6-1" is
  // two numbers to it: a fuzzed PLY shifted every later count that way), so the walks accept
  // only clean tokens, on which they and OpenMesh read the same values and fail alike. One
  // string stream serves every token (constructing one per token was most of the walk's time).
  template <class T>
  bool clean_number(T& out) {
    if (!(in >> token_)) return false;
    token_stream_.clear();
    token_stream_.str(token_);
    token_stream_ >> out;
    return !token_stream_.fail() && token_stream_.peek() == std::char_traits<char>::eof();
  }

  bool skip_token() { return static_cast<bool>(in >> token_); }

 private:
  std::string path_;
  long long bytes_ = 0;
  std::string token_;
  std::istringstream token_stream_;
};

// OFF: a known keyword, then the same extractions as OpenMesh's ASCII reader, so that what is
// checked is what it will read.
Declared check_off(Source& src) {
  std::string keyword, line;
  if (!(src.in >> keyword)) src.fail("empty OFF file");
  // [ST][C][N][4][n]OFF, optionally followed by BINARY.
  std::size_t k = 0;
  for (const char c : std::string("STCN4n"))
    if (k < keyword.size() && keyword[k] == c) ++k;
  if (keyword.substr(k) != "OFF")
    src.fail("not an OFF file (keyword '" + keyword.substr(0, 16) + "')");
  std::getline(src.in, line);
  // OpenMesh reads binary OFF in the machine's byte order (the format is big-endian), so a file
  // written elsewhere would be misread: refused rather than guessed.
  if (line.find("BINARY") != std::string::npos)
    src.fail("binary OFF is not supported (write it as ASCII OFF, OBJ or PLY)");
  // Counts and indices as unsigned (a "-1" is 4294967295), coordinates as float, the rest of
  // each vertex line skipped, faces read token by token ("3 0 1 2 -1" leaves "-1" as the next
  // face's count: a fuzzed file that made it push 4·10⁹ indices).
  const bool normals = keyword.find('N') < k, colors = keyword.find('C') < k;
  // A failed extraction leaves OpenMesh's variable untouched (uninitialized for the counts: a
  // 5-byte "NOFF\n" made it reserve gigabytes; fuzzing), so the body must hold everything the
  // header declares.
  const auto truncated = [&](const std::string& what) {
    src.fail("truncated or malformed OFF (" + what + ")");
  };
  unsigned counts[3] = {0, 0, 0};
  for (unsigned& c : counts)
    if (!src.clean_number(c)) truncated("missing vertex and face counts");
  src.at_most_bytes(counts[0], "vertices");
  src.at_most_bytes(counts[1], "faces");
  src.at_most_bytes(counts[2], "edges");
  float x;
  for (unsigned i = 0; i < counts[0] && !src.in.eof(); ++i) {
    for (int c = 0; c < (normals ? 6 : 3); ++c)
      if (!src.clean_number(x))
        truncated("vertex " + std::to_string(i) + " of " + std::to_string(counts[0]));
    std::getline(src.in, line);
  }
  for (unsigned f = 0; f < counts[1]; ++f) {
    // Faces count from 1 in messages ("face 2 of 6"), as in validate_control_mesh.
    const auto face = [&] {
      return "face " + std::to_string(f + 1) + " of " + std::to_string(counts[1]);
    };
    unsigned valence = 0, index = 0;
    if (!src.clean_number(valence)) truncated(face());
    const long long left = src.left();
    if (valence > left / 2 + 1)
      src.fail("OFF face " + std::to_string(f + 1) + " (counting from 1) declares " +
               std::to_string(valence) + " vertices, more than the rest of the file (" +
               std::to_string(left) + " bytes) holds");
    if (valence > kMaxFaceVertices)
      src.fail("OFF face " + std::to_string(f + 1) + " (counting from 1) has " +
               std::to_string(valence) + " vertices" + kFaceLimit);
    for (unsigned j = 0; j < valence; ++j)
      if (!src.clean_number(index)) truncated(face());
    if (colors) std::getline(src.in, line);
  }
  return {counts[0], counts[1]};
}

struct PlyProperty {
  bool list = false;
  std::string count_type, type, name;  // count_type for lists only
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  bool ascii = false, big_endian = false;
  std::vector<PlyElement> elements;
};

// How OpenMesh's PLY reader treats a property (PLYReader.cc, read_ascii/read_binary).
enum class PlyRole {
  indices,     // the face element's vertex_indices (or vertex_index) list
  coordinate,  // vertex x y z, nx ny nz, u v / s t: read as float (binary: float or double only)
  color,       // vertex or face red green blue alpha (and vertex diffuse_*): float or integer
  other,       // anything else: one scalar of the declared type, skipped
};
PlyRole ply_role(const std::string& element, const PlyProperty& p) {
  static const std::set<std::string> coordinates = {"x",  "y", "z", "nx", "ny",
                                                    "nz", "u", "v", "s",  "t"};
  static const std::set<std::string> vertex_colors = {
      "red", "green", "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue"};
  static const std::set<std::string> face_colors = {"red", "green", "blue", "alpha"};
  if (element == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
    return PlyRole::indices;
  if (element == "vertex" && !p.list && coordinates.count(p.name)) return PlyRole::coordinate;
  if (!p.list && ((element == "vertex" && vertex_colors.count(p.name)) ||
                  (element == "face" && face_colors.count(p.name))))
    return PlyRole::color;
  return PlyRole::other;
}
bool is_float_type(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

// PLY header: OpenMesh loops on a header without end_header or with a malformed property
// (fuzzing), so it must be well-formed before OpenMesh sees it, and every property it reads must
// be one it reads as declared. Leaves `src` at the body.
PlyHeader check_ply_header(Source& src) {
  static const std::set<std::string> types = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const auto bad = [&](const std::string& what) { src.fail("PLY header: " + what); };
  std::string line;
  if (!std::getline(src.in, line) || (line != "ply" && line != "ply\r"))
    bad("the first line must be 'ply'");
  PlyHeader h;
  long long total = 0;
  bool ended = false, has_format = false;
  // Byte offsets: `at` is where the next line starts; `last_word_end` is where OpenMesh's header
  // stream stands after the last word it read before end_header (after a comment, which it reads
  // with getline, that is the start of the next line).
  long long at = static_cast<long long>(line.size()) + 1, last_word_end = at;
  while (std::getline(src.in, line)) {
    const long long line_start = at;
    at += static_cast<long long>(line.size()) + (src.in.eof() ? 0 : 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") {
      ended = true;
      break;
    }
    std::istringstream ls(line);
    std::string a;
    if (!(ls >> a)) continue;
    // OpenMesh takes the three words after "ply" as the format line, whatever they are (a
    // comment's words could make it binary): the format comes first.
    if (!has_format && a != "format") bad("the format line must follow 'ply'");
    if (a == "comment") {
      last_word_end = at;
      continue;
    }
    last_word_end = line_start + static_cast<long long>(line.find_last_not_of(" \t\v\f")) + 1;
    // OpenMesh parses the header word by word, so a stray word is read as the next keyword (a
    // fuzzed "property float face perst …" made it loop on "Unsupported keyword"): every line
    // must have exactly its words, printable ones.
    std::size_t words = 1;
    bool keyword_inside = false;
    std::string second;
    for (std::string w; ls >> w; ++words) {
      if (words == 1) second = w;
      keyword_inside = keyword_inside || w == "element" || w == "property" || w == "comment" ||
                       w == "end_header";
    }
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
        bad("a control character in line '" + line.substr(0, 40) + "'");
    if (a == "obj_info") {
      // OpenMesh reads "obj_info" as an unknown keyword and its words as the next keywords.
      if (keyword_inside) bad("a header keyword inside '" + line.substr(0, 60) + "'");
      continue;
    }
    // A property is a list when its second word is "list" ("property float z list property"
    // has five words but is no list: OpenMesh read "property" as the next keyword; fuzzing).
    const std::size_t expected = a == "format" || a == "element" ? 3
                                 : a == "property"               ? (second == "list" ? 5 : 3)
                                                                 : 0;
    if (expected && words != expected)
      bad("'" + line.substr(0, 60) + "' has " + std::to_string(words) + " words, not " +
          std::to_string(expected));
    ls.clear();
    ls.seekg(0);
    ls >> a;
    if (a == "format") {
      std::string f, v;
      if (!(ls >> f >> v) ||
          (f != "ascii" && f != "binary_little_endian" && f != "binary_big_endian") || v != "1.0")
        bad("unknown format line '" + line.substr(0, 60) + "'");
      // OpenMesh takes the first format line (a fuzzed header with a second one, binary, made
      // the body walk and OpenMesh disagree, and OpenMesh hung): one only.
      if (has_format) bad("more than one format line");
      has_format = true;
      h.ascii = f == "ascii";
      h.big_endian = f == "binary_big_endian";
    } else if (a == "element") {
      std::string name, count;
      if (!(ls >> name >> count)) bad("element without a name and count");
      char* end = nullptr;
      const long long n = std::strtoll(count.c_str(), &end, 10);
      if (end == count.c_str() || *end)
        bad("element '" + name + "': count '" + count.substr(0, 16) + "' is not a number");
      src.at_most_bytes(n, "'" + name + "' elements");
      total += n;
      src.at_most_bytes(total, "elements");
      for (const PlyElement& e : h.elements)
        if (e.name == name) bad("element '" + name.substr(0, 40) + "' declared twice");
      h.elements.push_back({name, n, {}});
    } else if (a == "property") {
      // OpenMesh dereferences the current element: a property before any crashed it (fuzzing).
      if (h.elements.empty()) bad("property before any element");
      std::string t, t2, t3, name;
      if (!(ls >> t)) bad("empty property");
      if (t == "list") {
        if (!(ls >> t2 >> t3 >> name) || !types.count(t2) || !types.count(t3))
          bad("malformed list property '" + line.substr(0, 60) + "'");
        // The only list counts OpenMesh reads.
        if (t2 != "uchar" && t2 != "uint8" && t2 != "uint16" && t2 != "int")
          bad("list property '" + name.substr(0, 40) + "' has count type " + t2 +
              " (OpenMesh reads uchar, uint8, uint16 or int)");
        h.elements.back().properties.push_back({true, t2, t3, name});
      } else if (!types.count(t) || !(ls >> name)) {
        bad("malformed property '" + line.substr(0, 60) + "'");
      } else {
        h.elements.back().properties.push_back({false, "", t, name});
      }
      // OpenMesh takes whichever of the two words is a type name as the type, looking for
      // "float" before "short": "property short float" would be a float to it.
      if (types.count(name)) bad("property name '" + name + "' is a type name");
    } else {
      bad("unknown header line '" + line.substr(0, 60) + "' (is end_header missing?)");
    }
  }
  if (!has_format) bad("no format line");
  if (!ended) bad("no end_header");

  // Properties of the elements OpenMesh reads (up to the faces) must be read as declared: it
  // reads a binary integer coordinate, a double color or float indices as zero bytes (a fuzzed
  // binary file with a short z: every later count came from the wrong bytes, and it pushed
  // indices without end), and any list but the faces' vertex_indices as one scalar.
  for (const PlyElement& e : h.elements) {
    for (const PlyProperty& p : e.properties) {
      const std::string what = e.name.substr(0, 40) + " property '" + p.name.substr(0, 40) + "'";
      switch (ply_role(e.name, p)) {
        case PlyRole::indices:
          if (is_float_type(p.type))
            bad(what + " lists " + p.type + " values; vertex indices must be integers");
          break;
        case PlyRole::coordinate:
          if (!h.ascii && !is_float_type(p.type))
            bad(what + " is " + p.type +
                "; binary coordinates, normals and texture coordinates must be float or double");
          break;
        case PlyRole::color:
          if (p.type == "double" || p.type == "float64")
            bad(what + " is " + p.type + "; colors must be float or integers");
          break;
        case PlyRole::other:
          if (p.list)
            bad(what + " is a list; the only list read is the face element's vertex_indices");
          break;
      }
    }
    if (e.name == "face") break;  // OpenMesh stops reading after the faces
  }

  // OpenMesh finds a binary body 12 bytes after the last header word before end_header (14 if
  // the byte there starts "\r\n"): right for "…word\nend_header\n", wrong after a comment, a
  // blank line, trailing spaces or mixed line endings.
  if (!h.ascii) {
    char c[2] = {0, 0};
    src.in.clear();
    src.in.seekg(last_word_end);
    src.in.read(c, 2);
    const long long openmesh_body = last_word_end + (c[0] == '\r' && c[1] == '\n' ? 14 : 12);
    if (openmesh_body != at)
      bad("OpenMesh would start the binary body at byte " + std::to_string(openmesh_body) +
          ", not " + std::to_string(at) +
          " (end_header must follow the last element or property line directly, with one line "
          "ending, no comment, blank "
          "line or trailing space)");
    src.in.clear();
    src.in.seekg(at);
  }
  return h;
}

// PLY body, walked as OpenMesh reads it: ASCII token by token (a list's count is followed by
// that many values whatever the lines hold: "3 0 1 2 -1" left "-1" as the next face's count,
// and OpenMesh looped on it; fuzzing), binary by the declared types and byte order. Every list
// count must be non-negative and fit in the rest of the file.
void check_ply_body(Source& src, const PlyHeader& h) {
  const auto size_of = [](const std::string& t) -> int {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4;
  };
  std::string element;
  long long row = 0;
  const auto bad_row = [&](const std::string& what) {
    src.fail("PLY " + element + " " + std::to_string(row + 1) + " (counting from 1): " + what);
  };
  const auto check_count = [&](long long n, int item_bytes) {
    const long long left = src.left();
    if (n < 0 || n > left / item_bytes + 1)
      bad_row("a list of " + std::to_string(n) + " values, more than the rest of the file (" +
              std::to_string(left) + " bytes) holds");
    if (n > kMaxFaceVertices) bad_row("a face of " + std::to_string(n) + " vertices" + kFaceLimit);
  };
  const char* ends =
      "the body ends or holds a malformed number before the values the header declares";
  for (const PlyElement& e : h.elements) {
    if (element == "face") return;  // OpenMesh stops reading after the faces
    element = e.name;
    std::vector<PlyRole> roles;  // lists are indices (the header refused others)
    for (const PlyProperty& p : e.properties) roles.push_back(ply_role(element, p));
    for (row = 0; row < e.count; ++row) {
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const PlyProperty& p = e.properties[i];
        const PlyRole role = roles[i];
        if (h.ascii) {
          // As OpenMesh reads ASCII: indices as unsigned, coordinates as float, colors as
          // float or int by type, anything else as one word.
          if (role == PlyRole::indices) {
            unsigned n = 0, index = 0;
            if (!src.clean_number(n)) bad_row(ends);
            check_count(n, 2);
            for (unsigned k = 0; k < n; ++k)
              if (!src.clean_number(index)) bad_row(ends);
          } else if (role == PlyRole::coordinate ||
                     (role == PlyRole::color && is_float_type(p.type))) {
            float value = 0;
            if (!src.clean_number(value)) bad_row(ends);
          } else if (role == PlyRole::color) {
            int value = 0;
            if (!src.clean_number(value)) bad_row(ends);
          } else if (!src.skip_token()) {
            bad_row(ends);
          }
        } else if (role != PlyRole::indices) {
          if (!src.in.seekg(size_of(p.type), std::ios::cur)) return;
        } else {
          const int cb = size_of(p.count_type);
          unsigned char b[8] = {};
          if (!src.in.read(reinterpret_cast<char*>(b), cb))
            bad_row("the body ends before the values the header declares");
          unsigned long long u = 0;
          for (int k = 0; k < cb; ++k)
            u |= static_cast<unsigned long long>(b[h.big_endian ? cb - 1 - k : k]) << (8 * k);
          long long n = static_cast<long long>(u);
          const bool is_signed = p.count_type[0] != 'u';
          if (is_signed && cb < 8 && (u >> (8 * cb - 1)) & 1) n -= 1LL << (8 * cb);  // sign-extend
          const int ib = size_of(p.type);
          check_count(n, ib);
          if (!src.in.seekg(n * ib, std::ios::cur)) return;
        }
      }
    }
  }
}

// Everything OpenMesh would hang, crash or allocate without bound on is refused here first.
// Returns the counts the file declares, to catch what OpenMesh drops or adds.
Declared check_before_openmesh(const std::string& path, const std::string& ext) {
  Source src(path);
  if (ext == "off") return check_off(src);
  const PlyHeader h = check_ply_header(src);
  check_ply_body(src, h);
  Declared d;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex") d.vertices = e.count;
    if (e.name == "face") d.faces = e.count;
  }
  return d;
}

}  // namespace

// Disables OpenMesh's log streams for its lifetime, restoring each one's previous state.
class QuietOpenMesh {
 public:
  QuietOpenMesh() {
    for (std::size_t k = 0; k < 3; ++k) {
      was_enabled_[k] = streams_[k]->is_enabled();
      streams_[k]->disable();
    }
  }
  ~QuietOpenMesh() {
    for (std::size_t k = 0; k < 3; ++k)
      if (was_enabled_[k]) streams_[k]->enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  OpenMesh::mostream* streams_[3] = {&omerr(), &omlog(), &omout()};
  bool was_enabled_[3] = {};
};

ControlMesh read_with_openmesh(const std::string& path, const std::string& ext) {
  const Declared declared = check_before_openmesh(path, ext);
  PolyMesh m;
  m.request_vertex_texcoords2D();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexTexCoord;
  bool ok = false;
  {
    // OpenMesh reports problems on its own streams (omerr, omlog, omout); wrinkle reports them as
    // errors instead, so they are switched off while it reads — OpenMesh's streams, not the
    // process's std::cerr, which other threads may be using. Both the switch and OpenMesh's
    // IOManager are process-wide, so reads are serialized, and the guard restores the streams
    // however the read ends (a throw included).
    static std::mutex openmesh_mutex;
    const std::lock_guard<std::mutex> lock(openmesh_mutex);
    const QuietOpenMesh quiet;
    ok = OpenMesh::IO::read_mesh(m, path, opt);
  }
  if (!ok)
    throw MeshError(path + ": cannot read as " + ext + " (unreadable, truncated or malformed)");
  const auto faces = static_cast<long long>(m.n_faces());
  if (faces != declared.faces)
    throw MeshError(path + ": " + std::to_string(declared.faces - faces) + " of " +
                    std::to_string(declared.faces) +
                    " faces could not be added (a repeated vertex, fewer than 3 vertices, or a "
                    "non-manifold edge)");
  // A face OpenMesh cannot attach (an edge already used in its direction) is added on copies of
  // its vertices and marked: the mesh would silently fall apart there. Its messages cannot tell
  // (the PLY reader mutes them while it reads), its marks can.
  for (const auto f : m.faces())
    if (m.status(f).fixed_nonmanifold())
      throw MeshError(path + ": face " + std::to_string(f.idx() + 1) + " (counting from 1)" +
                      " has an edge already used by another face in the same direction "
                      "(non-manifold or inconsistently oriented)");
  if (static_cast<long long>(m.n_vertices()) != declared.vertices)
    throw MeshError(path + ": " + std::to_string(m.n_vertices()) + " vertices read, " +
                    std::to_string(declared.vertices) + " declared");
  ControlMesh mesh;
  for (const auto v : m.vertices()) {
    const auto p = m.point(v);
    mesh.positions.emplace_back(p[0], p[1], p[2]);
  }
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

}  // namespace wrinkle::surface
