// Real data no one here wrote: every mesh of Debian's libcgal-demo (CGAL 5.5's data/meshes),
// fetched by scripts/fetch-data into $ZS_DATA_DIR (default build/data). Skipped when absent.
// Test names start with "RealData." so ctest can label them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "geom/mesh.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

fs::path cgal_meshes_dir() {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path data = env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data";
  return data / "cgal" / "meshes";
}

#define ZS_REQUIRE_CGAL_DATA(dir)                                                       \
  if (!fs::is_directory(dir)) {                                                         \
    ZS_SKIP_OR_FAIL(fs::path(dir).string() + " is absent: run scripts/fetch-data (or set ZS_DATA_DIR)"); \
  }

std::vector<fs::path> files_with_extension(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ext) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The vertex and face counts of an OFF header, read independently of our reader (naively:
/// the first numbers after the keyword, comments and blank lines skipped).
std::pair<std::size_t, std::size_t> header_counts(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::size_t> numbers;
  while (numbers.size() < 2 && std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string word;
    while (numbers.size() < 2 && words >> word) {
      if (word.find("OFF") == std::string::npos) numbers.push_back(std::stoul(word));
    }
  }
  return {numbers.at(0), numbers.at(1)};
}

/// Files of libcgal-demo 5.5.1 that are genuinely broken, with the exact error we give.
const std::map<std::string, std::string> kInvalid = {
    // The header says 7 faces; the file lists 8 (the eighth is the triangle 8 9 10, on the
    // three vertices the cube does not use). assimp 5.2 reads only 5 of them (preflight [5]).
    {"prim.off", ":24:3: error: unexpected '3' after the last of the 7 faces the header declares"},
};

TEST(RealData, AllCgalOffMeshesLoadWithTheirDeclaredCounts) {
  const fs::path dir = cgal_meshes_dir();
  ZS_REQUIRE_CGAL_DATA(dir);
  const std::vector<fs::path> files = files_with_extension(dir, ".off");
  EXPECT_EQ(files.size(), 138u) << "libcgal-demo 5.5.1 ships 138 OFF meshes";
  std::size_t loaded = 0, failed = 0, triangles = 0, degenerate = 0;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    SCOPED_TRACE(name);
    const auto invalid = kInvalid.find(name);
    try {
      const TriangleMesh mesh = load_mesh(file.string());
      EXPECT_EQ(invalid, kInvalid.end()) << "expected an error";
      const auto [vertices, faces] = header_counts(file);
      EXPECT_EQ(mesh.vertex_count(), vertices);
      EXPECT_EQ(mesh.stats.declared_faces, faces);
      EXPECT_EQ(mesh.stats.loaded_polygons, faces);
      EXPECT_EQ(mesh.stats.nonsimple_polygons, 0u);
      // n − 2 triangles per n-gon, kept or dropped as degenerate.
      const std::size_t made = mesh.stats.triangles + mesh.stats.degenerate_dropped;
      if (mesh.stats.polygons_triangulated == 0) {
        EXPECT_EQ(made, faces);
      } else {
        EXPECT_GT(made, faces);
      }
      EXPECT_EQ(mesh.normals.size(), mesh.vertex_count());
      ++loaded;
      triangles += mesh.stats.triangles;
      degenerate += mesh.stats.degenerate_dropped;
    } catch (const Error& e) {
      ++failed;
      if (invalid == kInvalid.end()) {
        ADD_FAILURE() << e.report();
      } else {
        EXPECT_EQ(std::string(e.what()), file.string() + invalid->second);
      }
    }
  }
  EXPECT_EQ(failed, kInvalid.size());
  EXPECT_EQ(loaded + failed, files.size());
  // Only degtri_sliding.off, a CGAL test case for degenerate triangles, has any: 4 of its 8.
  // (The 666 n-gons, non-convex ones included, triangulate without a single sliver.)
  EXPECT_EQ(degenerate, 4u);
  std::cout << "[ RealData ] " << loaded << " of " << files.size() << " CGAL OFF meshes loaded, "
            << triangles << " triangles, " << degenerate << " degenerate dropped\n";
}

TEST(RealData, CgalBunnyCounts) {
  const fs::path dir = cgal_meshes_dir();
  ZS_REQUIRE_CGAL_DATA(dir);
  const TriangleMesh bunny = load_mesh((dir / "bunny00.off").string());
  EXPECT_EQ(bunny.vertex_count(), 37706u);
  EXPECT_EQ(bunny.triangle_count(), 75408u);
  EXPECT_EQ(bunny.stats.declared_faces, 75408u);
  EXPECT_EQ(bunny.stats.degenerate_dropped, 0u);
  EXPECT_TRUE(bunny.stats.normals_generated);
  std::cout << "[ RealData ] bunny00.off loaded in " << bunny.stats.load_seconds * 1e3 << " ms\n";
}

TEST(RealData, CgalPlyAndStlMeshesThroughAssimp) {
  const fs::path dir = cgal_meshes_dir();
  ZS_REQUIRE_CGAL_DATA(dir);
  // The non-OFF meshes of the same package; b9.ply is a point cloud (no faces).
  // STL stores every corner apart: the vertex counts show assimp joined them.
  const std::map<std::string, std::pair<std::size_t, std::size_t>> expected = {
      {"colored_tetra.ply", {4, 4}},
      {"pig.stl", {8642, 16848}},
      {"sphere.ply", {162, 320}},
      {"sphere.stl", {162, 320}}};
  for (const auto& [name, counts] : expected) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = load_mesh((dir / name).string());
    EXPECT_EQ(mesh.vertex_count(), counts.first);
    EXPECT_EQ(mesh.triangle_count(), counts.second);
    EXPECT_EQ(mesh.stats.loaded_polygons, mesh.stats.declared_faces);
    EXPECT_EQ(mesh.stats.degenerate_dropped, 0u);
  }
  try {
    load_mesh((dir / "b9.ply").string());
    ADD_FAILURE() << "b9.ply loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "the PLY header declares 22300 vertices and no faces (a point "
              "cloud?): there is no surface to render");
  }
}

}  // namespace
}  // namespace zs
