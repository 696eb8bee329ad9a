// wrinkle/surface/mesh_io.hpp — control meshes: reading OBJ/OFF/PLY, validation.
//
// A ControlMesh is a polygon mesh with optional face-varying texture coordinates and
// subdivision tags (creases on edges, corners on vertices; sharpness ≥ 0, 10 or more is
// infinitely sharp, as in OpenSubdiv). OBJ tags follow OpenSubdiv's shape files:
//   t crease 2/1/0 v0 v1 sharpness        (0-based vertex indices)
//   t corner 1/1/0 v sharpness
// Bad meshes are refused with a MeshError naming the file and the problem — never a silent
// repair: unreadable or truncated file, NaN/inf coordinate, face with fewer than 3
// vertices, repeated vertex in a face, index out of range, non-manifold edge (used by more
// than two faces, or twice in the same direction).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace surface {

/// A malformed or unreadable mesh file; the message starts with the file name.
class MeshError : public Error {
 public:
  using Error::Error;
};

struct Crease {
  int v0, v1;
  double sharpness;
};

struct Corner {
  int vertex;
  double sharpness;
};

struct ControlMesh {
  std::vector<Vec3> positions;
  std::vector<int> face_sizes;     ///< vertices per face
  std::vector<int> face_vertices;  ///< all faces' vertex indices, concatenated
  std::vector<Vec2> uvs;           ///< face-varying texture coordinates (welded values)
  std::vector<int> face_uvs;       ///< per corner, an index into uvs; empty if no UVs
  std::vector<Vec3> normals;       ///< OBJ's vn (triangle meshes use them; subdivision does not)
  std::vector<int> face_normals;   ///< per corner, an index into normals; empty if none
  std::vector<Crease> creases;
  std::vector<Corner> corners;
  /// Where the mesh came from, for messages only: the line of each face in its file (OBJ;
  /// empty when unknown) and how the file numbers vertices (1 for OBJ, 0 for OFF, PLY and
  /// meshes built in code). Every index in this struct is 0-based whatever the file's base.
  std::vector<long> face_lines;
  int file_index_base = 0;
  /// OBJ materials: the `mtllib` files as written (relative to the OBJ's folder), the names of
  /// `usemtl`, and per face an index into them (−1 before any usemtl). Empty without usemtl.
  std::vector<std::string> material_libraries;
  std::vector<std::string> material_names;
  std::vector<int> face_materials;

  int vertex_count() const { return static_cast<int>(positions.size()); }
  int face_count() const { return static_cast<int>(face_sizes.size()); }
  bool has_uvs() const { return !face_uvs.empty(); }
};

/// Reads an OBJ, OFF or PLY control mesh (chosen by the file's extension) and validates it.
/// OFF and PLY go through OpenMesh, whose readers store coordinates through a float (≈ 6e-8
/// relative), even for PLY double properties; OBJ is read in full double precision. OFF and PLY
/// files are first walked as OpenMesh will read them (counts against the file size, list
/// lengths, header words) so that a malformed file is refused instead of hanging or exhausting
/// memory in OpenMesh; binary OFF is refused (OpenMesh reads it in the host's byte order).
ControlMesh read_control_mesh(const std::string& path);

/// read_control_mesh without validate_control_mesh: any polygon mesh (non-manifold ones too),
/// as triangle-mesh surfaces take them. The file's own syntax is still checked.
ControlMesh read_polygon_mesh(const std::string& path);

/// Throws MeshError ("<name>: …") if the mesh breaks any rule in the header comment. The
/// message gives the file's line where it is known ("cube.obj:12: face 3 …") and says which
/// numbering each figure uses: faces count from 1 in file order, vertices as the file numbers
/// them (from 1 in OBJ, from 0 in OFF and PLY).
void validate_control_mesh(const ControlMesh& mesh, const std::string& name);

/// A triangle mesh: positions, optional per-vertex normals and texture coordinates (empty or
/// one per position), counter-clockwise triangles.
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  std::vector<std::array<int, 3>> triangles;
  /// Empty, or per corner (3 per triangle, in triangle order) the tangent (T, w) with
  /// B = w (N × T): MikkTSpace's (texture/tangents.hpp) or a file's.
  std::vector<Eigen::Vector4d> corner_tangents;
  /// Empty, or per triangle the polygon of the source it came from. Two consecutive triangles
  /// of one polygon (and no third) are a quad to MikkTSpace, split as quad_split_02 says.
  std::vector<int> faces;
  /// Empty, or per triangle an index into material_names (−1: none): an OBJ's usemtl groups,
  /// with its mtllib files in material_libraries (ControlMesh's).
  std::vector<int> triangle_materials;
  std::vector<std::string> material_names, material_libraries;
};

/// Makes every vertex's corners carry one tangent: a vertex whose corners' corner_tangents
/// differ (a mirrored island's seam, a hard edge of the frame) is split into one vertex per
/// distinct tangent, position, normal and UV copied. Returns the per-vertex tangents (T, w) that
/// per-vertex formats (glTF's TANGENT, PLY) store; `old_vertex[i]` names the vertex that new
/// vertex i was copied from. Throws MeshError if the mesh has no corner tangents.
std::vector<Eigen::Vector4d> split_by_tangents(TriangleMesh& mesh,
                                               std::vector<int>* old_vertex = nullptr);

/// What split_by_tangents makes, without copying the mesh: per vertex of the split mesh its
/// tangent and the vertex it copies (the first positions.size() are the mesh's own, in order),
/// and the triangles renumbered.
struct TangentSplit {
  std::vector<Eigen::Vector4d> tangents;
  std::vector<int> vertex;
  std::vector<std::array<int, 3>> triangles;
};
TangentSplit tangent_split(const TriangleMesh& mesh);

/// How MikkTSpace splits the quad 0 1 2 3: along the diagonal 0–2, into (0, 1, 2) and
/// (0, 2, 3), if that diagonal is shorter in UV than 1–3; else into (0, 1, 3) and (1, 2, 3).
/// A tie goes by the positions the same way, and a second tie to 0–2. The lengths are compared
/// in float, as the reference compares them.
bool quad_split_02(const std::array<Vec3, 4>& positions, const std::array<Vec2, 4>& uvs);

/// The triangle mesh of a polygon mesh: one vertex per distinct (position, UV, normal) of its
/// corners (normals normalized), quads split as MikkTSpace splits them (quad_split_02) and
/// numbered as one face in TriangleMesh::faces, other polygons fanned from their first corner
/// (each triangle its own face). MeshError names the face of a polygon with fewer than 3
/// corners or an index out of range.
TriangleMesh triangulate(const ControlMesh& mesh, const std::string& name);

/// read_polygon_mesh, then triangulate.
TriangleMesh read_triangle_mesh(const std::string& path);

/// Writes an OBJ (ASCII, %.17g: exact round trip) or PLY (binary little-endian doubles),
/// chosen by the extension. A PLY of a mesh with corner tangents also stores them per vertex as
/// `tx ty tz tw` (B = tw (N × T)), its vertices split where corners disagree (split_by_tangents);
/// OBJ has no place for them. The file is written to a temporary file in the same folder and
/// renamed, so a failure never leaves a partial file; throws MeshError naming the path.
/// The file goes through the memory budget (core/limits.hpp) like inputs do: a mesh whose file
/// (mesh_file_bytes) would exceed it is refused before anything is written.
void write_triangle_mesh(const std::string& path, const TriangleMesh& mesh);

/// An upper estimate of the file write_triangle_mesh makes (PLY: exact but for the header;
/// OBJ: 25 characters a number). Throws MeshError for an extension other than .obj or .ply.
std::size_t mesh_file_bytes(const std::string& path, std::size_t vertices, std::size_t triangles,
                            bool normals, bool uvs, bool tangents = false);

}  // namespace surface
}  // namespace wrinkle
