// check_gltf: what a glTF declares is checked before assimp reads it — the counts summed over
// primitives by their mode, the nesting that overflows assimp's parser, and counts that are not
// counts. The catalogue (tests/bad_inputs/mesh_gl*.toml) has the limit cases through the binary.
#include "geom/gltf_check.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "geom/mesh.h"
#include "mesh_test_util.h"

namespace zs {
namespace {

/// A glTF of two primitives on one buffer `data.bin` of 1 000 bytes: a triangle list of
/// `vertices_a` positions and `indices` indices, and a primitive of mode `mode_b` drawing its
/// `vertices_b` positions without indices.
std::string write_two_primitives(const test::TempDir& dir, int vertices_a, int indices,
                                 int vertices_b, int mode_b, const std::string& count_b = "") {
  dir.write("data.bin", std::string(1000, '\0'));
  return dir.write("two.gltf", fmt::format(R"({{
  "asset": {{"version": "2.0"}},
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}},
             {{"primitives": [{{"attributes": {{"POSITION": 2}}, "mode": {}}}]}}],
  "buffers": [{{"uri": "data.bin", "byteLength": 1000}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 400}},
                  {{"buffer": 0, "byteOffset": 400, "byteLength": 200}},
                  {{"buffer": 0, "byteOffset": 600, "byteLength": 400}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": {}, "type": "VEC3"}},
                {{"bufferView": 1, "componentType": 5123, "count": {}, "type": "SCALAR"}},
                {{"bufferView": 2, "componentType": 5126, "count": {}, "type": "VEC3"}}]
}}
)", mode_b, vertices_a, indices, count_b.empty() ? std::to_string(vertices_b) : count_b));
}

TEST(GltfCheck, CountsAreSummedOverPrimitivesAsAssimpMakesFaces) {
  const test::TempDir dir;
  // 30 indices are 10 triangles; 12 vertices in a strip or fan are 10 triangles, as points 12
  // faces, as lines 6, as a line strip 11, as a loop 12 (assimp makes one face per segment).
  const std::pair<int, std::size_t> modes[] = {{5, 10}, {6, 10}, {0, 12}, {1, 6}, {3, 11}, {2, 12}, {4, 4}};
  for (const auto& [mode, faces] : modes) {
    const GltfCounts counts = check_gltf(write_two_primitives(dir, 20, 30, 12, mode));
    EXPECT_EQ(counts.vertices, 20u + 12u) << "mode " << mode;
    EXPECT_EQ(counts.faces, 10u + faces) << "mode " << mode;
  }
}

TEST(GltfCheck, AnAccessorBeyondItsViewIsNamed) {
  const test::TempDir dir;
  // 34 VEC3 floats are 408 bytes; the view holds 400 (33 fit: 396).
  EXPECT_NO_THROW(check_gltf(write_two_primitives(dir, 33, 30, 12, 4)));
  try {
    check_gltf(write_two_primitives(dir, 34, 30, 12, 4));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "accessors[0] declares 34 elements of 12 bytes (to byte 408 of its "
                           "view), more than the 400 bytes of bufferViews[0]");
  }
}

TEST(GltfCheck, ACountThatIsNoCountIsRefused) {
  const test::TempDir dir;
  EXPECT_NO_THROW(check_gltf(write_two_primitives(dir, 20, 30, 12, 4, "12.0")));
  for (const char* bad : {"-1", "1.5", "\"12\"", "1e300"}) {
    try {
      check_gltf(write_two_primitives(dir, 20, 30, 12, 4, bad));
      ADD_FAILURE() << bad << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(e.message().find("accessors[2]: 'count' must be a non-negative integer"),
                std::string::npos)
          << bad << ": " << e.message();
    }
  }
  try {
    check_gltf(write_two_primitives(dir, 20, 30, 12, 4, "1e400"));
    ADD_FAILURE() << "1e400: no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "the glTF JSON is not valid: number overflow parsing '1e400'");
  }
}

// A million nested arrays in `extras` overflow the stack of assimp's JSON parser (segfault,
// tried); the bound refuses them first, at the bracket that opens level 65.
TEST(GltfCheck, NestingDeeperThanTheBoundIsRefusedAtItsBracket) {
  const test::TempDir dir;
  const int depth = 1'000'000;
  const std::string path = dir.write(
      "deep.gltf", "{\"asset\": {\"version\": \"2.0\"},\n  \"extras\": " + std::string(depth, '[') +
                       std::string(depth, ']') + "}\n");
  try {
    load_mesh(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.loc().line, 2);
    // Level 1 is the outer object, so the 64th '[' opens level 65: after 12 characters, 63 '['.
    EXPECT_EQ(e.loc().column, 13 + 63);
    EXPECT_EQ(e.message(), "the glTF JSON nests arrays and objects deeper than 64");
  }
}

}  // namespace
}  // namespace zs
