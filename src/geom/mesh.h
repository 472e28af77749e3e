// geom/mesh: triangle meshes as the renderer sees them (float positions, 3 indices per triangle)
// and load_mesh, which reads any supported file, drops degenerate triangles and adds normals.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace zs {

/// What a loader read and what it kept; `declared_*` are the file's own counts when it has them.
struct MeshLoadStats {
  std::size_t declared_vertices = 0;      ///< OFF/PLY header count, else the vertices read
  std::size_t declared_faces = 0;         ///< OFF/PLY header count, else the polygons read
  std::size_t loaded_polygons = 0;        ///< faces read from the file, of any arity ≥ 3
  std::size_t polygons_triangulated = 0;  ///< faces with more than 3 vertices
  std::size_t nonsimple_polygons = 0;     ///< polygons ear clipping could not fully triangulate
  std::size_t triangles = 0;              ///< triangles kept (after degenerate ones were dropped)
  std::size_t degenerate_dropped = 0;     ///< zero-area, repeated-index or non-finite triangles
  std::size_t other_primitives_skipped = 0;  ///< points and lines (assimp formats)
  bool normals_generated = false;  ///< the file had no (usable) normals; ours are angle-weighted
  double load_seconds = 0;         ///< wall time of load_mesh
};

/// An indexed triangle mesh in object space. Attribute arrays are per vertex and either empty
/// or as long as `positions`.
struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  ///< unit length; may be empty before finish_mesh
  std::vector<glm::vec2> uvs;      ///< may be empty
  std::vector<glm::vec3> colors;   ///< linear RGB in [0, 1]; may be empty
  /// Per triangle (as `indices` / 3), linear RGB in [0, 1]: OFF face colours; may be empty.
  std::vector<glm::vec3> face_colors;
  std::vector<uint32_t> indices;   ///< 3 per triangle, counter-clockwise seen from the front
  MeshLoadStats stats;

  std::size_t triangle_count() const { return indices.size() / 3; }
  std::size_t vertex_count() const { return positions.size(); }
};

/// Limits that keep a mesh within what Embree's 32-bit indices and memory allow.
inline constexpr std::size_t kMaxMeshTriangles = 50'000'000;
inline constexpr std::size_t kMaxMeshVertices = UINT32_MAX;

/// Reads a mesh by its extension: `.off` with our strict reader (geom/off_reader.h); `.obj`,
/// `.ply`, `.stl`, `.glb`, `.gltf` through assimp (geom/mesh_import.h); then finish_mesh.
/// Throws zs::Error (input) naming the file, the line when known, and what is wrong.
TriangleMesh load_mesh(const std::string& path);

/// Drops degenerate triangles (counted in stats), checks the size limits, and generates
/// angle-weighted vertex normals where the file gave none. Errors if no triangle is left.
void finish_mesh(TriangleMesh& mesh, const std::string& file_name);

/// Throws an input error at `where` if the counts exceed kMaxMeshVertices / kMaxMeshTriangles.
void check_mesh_size(std::size_t vertices, std::size_t triangles, const SourceLoc& where);

/// What a loaded and built mesh costs, roughly: position, normal, uv and colour per vertex;
/// indices, Embree's build primitives and BVH per triangle.
inline constexpr std::size_t kMeshBytesPerVertex = 48;
inline constexpr std::size_t kMeshBytesPerTriangle = 160;

/// Throws an input error at `where` when a mesh of the declared size would need more memory
/// than the machine has available (MemAvailable of /proc/meminfo) — before any of it is read.
void check_mesh_memory(std::size_t vertices, std::size_t triangles, const SourceLoc& where);

/// Whether triangle (a, b, c) has no usable normal: a repeated index, a non-finite corner, or a
/// height below one float ulp of its longest edge (|e1 × e2| ≤ FLT_EPSILON · max edge²).
bool is_degenerate_triangle(const TriangleMesh& mesh, uint32_t a, uint32_t b, uint32_t c);

/// Unit geometric normal of triangle `tri` ((p1 − p0) × (p2 − p0), counter-clockwise front),
/// for flat shading; (0, 0, 0) if it is degenerate.
glm::vec3 face_normal(const TriangleMesh& mesh, std::size_t tri);

/// Angle-weighted vertex normals (Thürmer & Wüthrich 1998): each triangle adds its unit normal
/// weighted by its angle at the vertex. A vertex whose sum vanishes takes the normal of an
/// incident triangle; an unused vertex gets (0, 0, 1).
std::vector<glm::vec3> angle_weighted_normals(const TriangleMesh& mesh);

/// Result of triangulating one polygon: indices into the polygon (3 per triangle).
struct PolygonTriangulation {
  std::vector<uint32_t> corners;  ///< n − 2 triangles for a simple polygon
  bool simple = true;             ///< false if ear clipping had to cut a non-ear
};

/// Triangulates a planar-ish simple polygon (convex or not) by ear clipping in its best-fit
/// plane (Newell normal), keeping its orientation. Returned indices refer to `polygon`.
PolygonTriangulation triangulate_polygon(std::span<const glm::vec3> polygon);

}  // namespace zs
