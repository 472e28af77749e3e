// load_mesh: dispatch by extension, normals, degenerate triangles, size limits, and the assimp
// formats (OBJ, PLY, STL, glTF) on small files written here.
#include "geom/mesh.h"

#include <assimp/scene.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "geom/mesh_import.h"
#include "mesh_test_util.h"
#include "../support/require.h"

namespace zs {
namespace {

const char* const kCubeOff =
    "OFF\n8 6 0\n"
    "-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

std::string expect_load_error(const std::string& path) {
  try {
    load_mesh(path);
    ADD_FAILURE() << "no error loading " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().file, path);
    return e.message();
  }
  return {};
}

TEST(Mesh, LoadsOffByExtensionAnyCase) {
  const test::TempDir dir;
  for (const char* name : {"cube.off", "CUBE.OFF"}) {
    const TriangleMesh mesh = load_mesh(dir.write(name, kCubeOff));
    EXPECT_EQ(mesh.vertex_count(), 8u) << name;
    EXPECT_EQ(mesh.triangle_count(), 12u) << name;
    EXPECT_EQ(mesh.stats.declared_faces, 6u);
    EXPECT_EQ(mesh.stats.loaded_polygons, 6u);
    EXPECT_EQ(mesh.stats.triangles, 12u);
    EXPECT_TRUE(mesh.stats.normals_generated);
    EXPECT_GE(mesh.stats.load_seconds, 0);
  }
}

TEST(Mesh, MissingFileAndUnknownExtension) {
  const test::TempDir dir;
  EXPECT_EQ(expect_load_error(dir.path("nowhere.off")), "cannot open the mesh file: no such file");
  EXPECT_EQ(expect_load_error(dir.path("nowhere.obj")), "cannot open the mesh file: no such file");
  EXPECT_EQ(expect_load_error(dir.write("mesh.xyz", "1 2 3\n")),
            "unknown mesh file extension '.xyz' (supported: .off .obj .ply .stl .glb .gltf)");
}

TEST(MeshNormals, CubeNormalsPointAlongTheDiagonals) {
  // Each corner sees three faces with π/2 each, however the quads are split: the angle-weighted
  // normal is exactly the diagonal (an area-weighted one would not be).
  const test::TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("cube.off", kCubeOff));
  ASSERT_EQ(mesh.normals.size(), 8u);
  for (std::size_t v = 0; v < 8; ++v) {
    const glm::vec3 expected = glm::normalize(mesh.positions[v]);
    EXPECT_NEAR(glm::distance(mesh.normals[v], expected), 0, 1e-6) << "vertex " << v;
  }
  // Face normals are the axis directions, pointing out.
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const glm::vec3 n = face_normal(mesh, t);
    const glm::vec3 centre =
        (mesh.positions[mesh.indices[3 * t]] + mesh.positions[mesh.indices[3 * t + 1]] +
         mesh.positions[mesh.indices[3 * t + 2]]) /
        3.0f;
    EXPECT_FLOAT_EQ(glm::length(n), 1);
    EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1) << "triangle " << t;
    EXPECT_GT(glm::dot(n, centre), 0) << "triangle " << t;
  }
}

TEST(MeshNormals, FlatQuadNormalsEqualItsFaceNormal) {
  const test::TempDir dir;
  // A quad in the plane x + y + z = 1, counter-clockwise seen from (1, 1, 1).
  const TriangleMesh mesh =
      load_mesh(dir.write("quad.off", "OFF\n4 1 0\n1 0 0\n0 1 0\n-1 1 1\n0 0 1\n4 0 1 2 3\n"));
  ASSERT_EQ(mesh.triangle_count(), 2u);
  const glm::vec3 expected = glm::normalize(glm::vec3(1, 1, 1));
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_NEAR(glm::distance(face_normal(mesh, t), expected), 0, 1e-6) << "triangle " << t;
  }
  for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(glm::distance(n, expected), 0, 1e-6);
}

TEST(MeshNormals, FileNormalsAreKeptNormalisedAndHolesFilled) {
  const test::TempDir dir;
  // NOFF with a non-unit normal (kept, normalised) and a zero one (replaced by ours).
  const TriangleMesh mesh = load_mesh(
      dir.write("n.off", "NOFF\n3 1 0\n0 0 0 0 0 2\n1 0 0 0 0 0\n0 1 0 0.6 0 0.8\n3 0 1 2\n"));
  ASSERT_EQ(mesh.normals.size(), 3u);
  EXPECT_EQ(mesh.normals[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(mesh.normals[1], glm::vec3(0, 0, 1));
  EXPECT_NEAR(glm::distance(mesh.normals[2], glm::vec3(0.6f, 0, 0.8f)), 0, 1e-6);
  EXPECT_TRUE(mesh.stats.normals_generated);
}

TEST(MeshNormals, BackToBackTrianglesStillGetAUnitNormal) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.indices = {0, 1, 2, 0, 2, 1};  // the same triangle, both ways: the sums cancel
  finish_mesh(mesh, "two-sided");
  for (const glm::vec3& n : mesh.normals) {
    EXPECT_FLOAT_EQ(glm::length(n), 1);
    EXPECT_FLOAT_EQ(std::abs(n.z), 1);
  }
}

TEST(MeshDegenerate, DroppedAndCounted) {
  const test::TempDir dir;
  // A tetrahedron plus a repeated index, three collinear corners, and two vertices at one place.
  const TriangleMesh mesh = load_mesh(dir.write("degenerate.off",
                                                "OFF\n6 7 0\n"
                                                "0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 0\n0 0 0\n"
                                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
                                                "3 0 0 1\n"     // repeated index
                                                "3 0 1 4\n"     // collinear: zero area
                                                "3 0 5 2\n"));  // 0 and 5 coincide
  EXPECT_EQ(mesh.stats.declared_faces, 7u);
  EXPECT_EQ(mesh.stats.loaded_polygons, 7u);
  EXPECT_EQ(mesh.stats.degenerate_dropped, 3u);
  EXPECT_EQ(mesh.stats.triangles, 4u);
  EXPECT_EQ(mesh.triangle_count(), 4u);
  for (const glm::vec3& n : mesh.normals) {
    EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
  }
}

TEST(MeshDegenerate, NonFiniteAndSliverTriangles) {
  TriangleMesh mesh;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {nan, 0, 0}, {0, inf, 0}, {0.5f, 1e-9f, 0}};
  mesh.indices = {0, 1, 2, 0, 1, 3, 4, 1, 2, 0, 5, 1};  // good, NaN, inf, a 1e-9 sliver
  EXPECT_FALSE(is_degenerate_triangle(mesh, 0, 1, 2));
  EXPECT_TRUE(is_degenerate_triangle(mesh, 0, 5, 1));
  finish_mesh(mesh, "mixed");
  EXPECT_EQ(mesh.stats.degenerate_dropped, 3u);
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(face_normal(mesh, 0), glm::vec3(0, 0, 1));
}

TEST(MeshDegenerate, NothingLeftIsAnError) {
  const test::TempDir dir;
  EXPECT_EQ(expect_load_error(dir.write("flat.off",
                                        "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n"
                                        "3 0 1 2\n3 0 0 1\n")),
            "all 2 triangles of the mesh are degenerate (zero area, repeated or non-finite "
            "vertices)");
  EXPECT_EQ(expect_load_error(dir.write("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")),
            "the mesh has no faces");
}

TEST(MeshLimits, SizeChecks) {
  EXPECT_NO_THROW(check_mesh_size(kMaxMeshVertices, kMaxMeshTriangles, SourceLoc{"m"}));
  try {
    check_mesh_size(kMaxMeshVertices + 1, 1, SourceLoc{"m"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "the mesh has 4294967296 vertices, more than the limit of 4294967295 "
              "(32-bit indices)");
  }
  try {
    check_mesh_size(3, kMaxMeshTriangles + 1, SourceLoc{"m"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "the mesh has 50000001 triangles, more than the limit of 50000000");
  }
}

// ---- assimp formats ---------------------------------------------------------------------------

const char* const kTetraStl =
    "solid tetra\n"
    "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n"
    " endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n"
    " endloop\nendfacet\n"
    "facet normal 0.577 0.577 0.577\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n"
    "  vertex 0 0 1\n endloop\nendfacet\n"
    "endsolid tetra\n";

/// Every triangle faces away from the centroid (outward), and so does every vertex normal.
void expect_outward(const TriangleMesh& mesh) {
  glm::vec3 centre(0);
  for (const glm::vec3& p : mesh.positions) centre += p;
  centre /= static_cast<float>(mesh.positions.size());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    EXPECT_GT(glm::dot(face_normal(mesh, t), mesh.positions[mesh.indices[3 * t]] - centre), 0)
        << "triangle " << t;
  }
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    EXPECT_GT(glm::dot(mesh.normals[v], mesh.positions[v] - centre), 0) << "vertex " << v;
  }
}

TEST(MeshImport, AsciiStlTetrahedronJoinsVertices) {
  const test::TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("tetra.stl", kTetraStl));
  EXPECT_EQ(mesh.triangle_count(), 4u);
  EXPECT_EQ(mesh.stats.loaded_polygons, 4u);
  // The facet normals are dropped so the 12 corners join into 4 vertices with smooth normals.
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_TRUE(mesh.stats.normals_generated);
  expect_outward(mesh);
}

TEST(MeshImport, ObjWithQuadsAndTextureCoordinates) {
  const test::TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("cube.obj",
                                                "# a cube of quads\n"
                                                "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
                                                "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                                                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                                "f 1/1 4/4 3/3 2/2\nf 5/1 6/2 7/3 8/4\n"
                                                "f 1/1 2/2 6/3 5/4\nf 3/1 4/2 8/3 7/4\n"
                                                "f 2/1 3/2 7/3 6/4\nf 1/1 5/2 8/3 4/4\n"));
  EXPECT_EQ(mesh.stats.declared_faces, 6u);
  EXPECT_EQ(mesh.stats.loaded_polygons, 6u);
  EXPECT_EQ(mesh.stats.polygons_triangulated, 6u);
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.uvs.size(), mesh.vertex_count());
  expect_outward(mesh);
}

TEST(MeshImport, ObjTetrahedron) {
  const test::TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write(
      "tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"));
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangle_count(), 4u);
  expect_outward(mesh);
}

const char* const kTetraPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(MeshImport, PlyFaceCountIsCheckedAgainstItsHeader) {
  const test::TempDir dir;
  const TriangleMesh mesh =
      load_mesh(dir.write("tetra.ply", fmt::format(fmt::runtime(kTetraPlyHeader), 4)));
  EXPECT_EQ(mesh.stats.declared_vertices, 4u);
  EXPECT_EQ(mesh.stats.declared_faces, 4u);
  EXPECT_EQ(mesh.triangle_count(), 4u);
  expect_outward(mesh);
  // assimp 5.2 fills a truncated ASCII PLY with copies of its last face; we count the lines.
  EXPECT_EQ(
      expect_load_error(dir.write("short.ply", fmt::format(fmt::runtime(kTetraPlyHeader), 5))),
      "the PLY header declares 9 element lines (4 vertices, 5 faces), the file has 8");
  EXPECT_EQ(expect_load_error(dir.write("long.ply", fmt::format(fmt::runtime(kTetraPlyHeader), 3))),
            "the PLY header declares 7 element lines (4 vertices, 3 faces), the file has 8");
  // A point cloud has nothing to render.
  EXPECT_EQ(
      expect_load_error(dir.write("cloud.ply", fmt::format(fmt::runtime(kTetraPlyHeader), 0))),
      "the PLY header declares 4 vertices and no faces (a point cloud?): there is no "
      "surface to render");
}

TEST(MeshImport, AssimpFailureCarriesItsMessage) {
  const test::TempDir dir;
  const std::string message = expect_load_error(dir.write("garbage.obj", "this is not an OBJ\n"));
  EXPECT_EQ(message.rfind("assimp could not read the mesh: ", 0), 0u) << message;
}

TEST(MeshImport, GlbWrittenByAssimpRoundTrips) {
  const test::TempDir dir;
  const std::string obj = dir.write(
      "tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(obj, 0);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  const std::string glb = dir.path("tetra.glb");
  if (exporter.Export(scene, "glb2", glb) != AI_SUCCESS) {
    ZS_SKIP_OR_FAIL(std::string("this assimp cannot write glb: ") + exporter.GetErrorString());
  }
  const TriangleMesh mesh = load_mesh(glb);
  EXPECT_EQ(mesh.triangle_count(), 4u);
  EXPECT_EQ(mesh.stats.loaded_polygons, 4u);
  expect_outward(mesh);
}

/// A glTF file with one triangle, its vertex normals and a node matrix (column-major, as glTF
/// writes it), the buffer beside it as `tri.bin`.
std::string write_placed_triangle(const test::TempDir& dir, const float (&positions)[9],
                                  const float (&normal)[3], const double (&matrix)[16]) {
  std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
  for (int v = 0; v < 3; ++v) bin.append(reinterpret_cast<const char*>(normal), sizeof normal);
  dir.write("tri.bin", bin);
  std::string m;
  for (double x : matrix) m += fmt::format("{}{}", m.empty() ? "" : ", ", x);
  return dir.write("tri.gltf", fmt::format(R"({{
  "asset": {{"version": "2.0"}},
  "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0, "matrix": [{}]}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "mode": 4}}]}}],
  "buffers": [{{"uri": "tri.bin", "byteLength": 72}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
                  {{"buffer": 0, "byteOffset": 36, "byteLength": 36}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
      "min": [0, 0, 0], "max": [1, 1, 1]}},
    {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}}]
}}
)", m));
}

TEST(MeshImport, NodeTransformTakesFileNormalsByTheNormalMatrix) {
  // The triangle (1,0,0), (0,1,0), (0,0,1) with its true normal (1,1,1)/√3 in the file, placed
  // by a node matrix with a shear and an uneven scale. The normal the import keeps must be the
  // placed triangle's own face normal, computed here from the placed corners: M n (or M⁻¹ n,
  // the inverse without the transpose) would tilt it.
  const test::TempDir dir;
  const float positions[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const float s = static_cast<float>(1 / std::sqrt(3.0));
  const float normal[3] = {s, s, s};
  // Columns: M e_x = (2, 0, 0), M e_y = (1.5, 1, 0), M e_z = (0, 0.7, 0.5); translation (0.3, -1, 4).
  const double matrix[16] = {2, 0, 0, 0, 1.5, 1, 0, 0, 0, 0.7, 0.5, 0, 0.3, -1, 4, 1};
  const TriangleMesh mesh = load_mesh(write_placed_triangle(dir, positions, normal, matrix));
  ASSERT_EQ(mesh.triangle_count(), 1u);
  ASSERT_EQ(mesh.vertex_count(), 3u);
  ASSERT_EQ(mesh.normals.size(), 3u);
  EXPECT_FALSE(mesh.stats.normals_generated);
  // The placed corners themselves: M p + translation, written out.
  auto placed = [](double x, double y, double z) {
    return glm::dvec3(2 * x + 1.5 * y + 0.3, y + 0.7 * z - 1, 0.5 * z + 4);
  };
  for (std::size_t v = 0; v < 3; ++v) {
    const glm::vec3 p = mesh.positions[v];
    bool found = false;
    for (const glm::dvec3 q : {placed(1, 0, 0), placed(0, 1, 0), placed(0, 0, 1)})
      found = found || glm::length(glm::dvec3(p) - q) < 1e-6;
    EXPECT_TRUE(found) << "vertex " << v << " at " << p.x << " " << p.y << " " << p.z;
  }
  const glm::dvec3 a = placed(1, 0, 0), b = placed(0, 1, 0), c = placed(0, 0, 1);
  const glm::dvec3 expected = glm::normalize(glm::cross(b - a, c - a));  // det M > 0: same side
  for (std::size_t v = 0; v < 3; ++v) {
    const glm::dvec3 n(mesh.normals[v]);
    EXPECT_NEAR(n.x, expected.x, 1e-6) << "vertex " << v;
    EXPECT_NEAR(n.y, expected.y, 1e-6) << "vertex " << v;
    EXPECT_NEAR(n.z, expected.z, 1e-6) << "vertex " << v;
  }
}

}  // namespace
}  // namespace zs
