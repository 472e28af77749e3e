#include "geom/mesh_import.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <assimp/Importer.hpp>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/text.h"
#include "geom/gltf_check.h"
#include "math/transform.h"

namespace zs {
namespace {

/// Polygon counts of the scene as the node hierarchy instantiates it.
struct FaceCounts {
  std::size_t vertices = 0;
  std::size_t polygons = 0;   ///< faces with ≥ 3 corners
  std::size_t triangles = 0;  ///< n − 2 per polygon: what triangulation must give
  std::size_t other = 0;      ///< points and lines
  std::size_t ngons = 0;      ///< polygons with more than 3 corners
};

void count_faces(const aiScene& scene, const aiNode& node, FaceCounts& counts) {
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    counts.vertices += mesh.mNumVertices;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const unsigned n = mesh.mFaces[f].mNumIndices;
      if (n >= 3) {
        ++counts.polygons;
        counts.triangles += n - 2;
        if (n > 3) ++counts.ngons;
      } else {
        ++counts.other;
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) count_faces(scene, *node.mChildren[c], counts);
}

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // assimp matrices are row-major (a1 a2 a3 a4 is the first row); glm is column-major.
  return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4,
                    m.b4, m.c4, m.d4);
}

struct Flattener {
  explicit Flattener(const aiScene& s) : scene(s) {}

  const aiScene& scene;
  bool any_normals = false, any_uvs = false, any_colors = false;
  TriangleMesh out;
  std::size_t other = 0;

  void add_node(const aiNode& node, const glm::dmat4& parent, const std::string& path) {
    const glm::dmat4 world = parent * to_glm(node.mTransformation);
    const glm::dmat3 normals_to_world = normal_matrix(world);  // math/transform, as for objects
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      add_mesh(*scene.mMeshes[node.mMeshes[m]], world, normals_to_world, path);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) add_node(*node.mChildren[c], world, path);
  }

  void add_mesh(const aiMesh& mesh, const glm::dmat4& world, const glm::dmat3& normals_to_world,
                const std::string& path) {
    const std::size_t base = out.positions.size();
    check_mesh_size(base + mesh.mNumVertices, out.triangle_count(), SourceLoc{path});
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      out.positions.emplace_back(world * glm::dvec4(p.x, p.y, p.z, 1.0));
      if (mesh.HasNormals()) {
        const aiVector3D& n = mesh.mNormals[i];
        out.normals.emplace_back(normals_to_world * glm::dvec3(n.x, n.y, n.z));
      } else {
        out.normals.emplace_back(0.0f);  // finish_mesh replaces zero normals with generated ones
      }
      if (mesh.HasTextureCoords(0)) {
        const aiVector3D& t = mesh.mTextureCoords[0][i];
        out.uvs.emplace_back(t.x, t.y);
      } else {
        out.uvs.emplace_back(0.0f);
      }
      if (mesh.HasVertexColors(0)) {
        const aiColor4D& c = mesh.mColors[0][i];
        out.colors.emplace_back(c.r, c.g, c.b);
      } else {
        out.colors.emplace_back(1.0f);
      }
    }
    any_normals = any_normals || mesh.HasNormals();
    any_uvs = any_uvs || mesh.HasTextureCoords(0);
    any_colors = any_colors || mesh.HasVertexColors(0);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++other;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw Error(SourceLoc{path}, fmt::format("assimp returned vertex index {} for a mesh "
                                                   "of {} vertices",
                                                   face.mIndices[k], mesh.mNumVertices));
        }
        out.indices.push_back(static_cast<uint32_t>(base + face.mIndices[k]));
      }
    }
    check_mesh_size(out.positions.size(), out.triangle_count(), SourceLoc{path});
  }
};

/// What a PLY header declares: the vertex and face counts and, for an ASCII file, the number of
/// element lines (one per element instance) and how many data lines really follow.
struct PlyHeader {
  std::optional<std::size_t> vertices, faces;
  bool ascii = false;
  std::size_t declared_lines = 0;
  std::size_t data_lines = 0;  ///< non-blank lines after end_header (ASCII only)
};

PlyHeader read_ply_header(const std::string& path) {
  PlyHeader header;
  std::ifstream file(path, std::ios::binary);
  std::string line;
  bool ended = false;
  for (int i = 0; i < 1000 && std::getline(file, line); ++i) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") {
      ended = true;
      break;
    }
    std::istringstream words(line);
    std::string keyword, name;
    std::size_t count = 0;
    if (!(words >> keyword >> name)) continue;
    if (keyword == "format") header.ascii = name == "ascii";
    if (keyword == "element" && words >> count) {
      header.declared_lines += count;
      if (name == "vertex") header.vertices = count;
      if (name == "face") header.faces = count;
    }
  }
  if (ended && header.ascii) {
    while (std::getline(file, line)) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++header.data_lines;
    }
  }
  return header;
}

/// The triangle count a binary STL declares (the 32-bit word after its 80-byte header), checked
/// against the file's size (50 bytes per triangle); nullopt for an ASCII STL.
std::optional<std::size_t> binary_stl_triangles(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::array<char, 84> head{};
  if (!file.read(head.data(), head.size())) return std::nullopt;
  file.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(std::max<std::streamoff>(file.tellg(), 0));
  const std::uint32_t count = static_cast<std::uint32_t>(static_cast<unsigned char>(head[80])) |
                              static_cast<std::uint32_t>(static_cast<unsigned char>(head[81])) << 8 |
                              static_cast<std::uint32_t>(static_cast<unsigned char>(head[82])) << 16 |
                              static_cast<std::uint32_t>(static_cast<unsigned char>(head[83])) << 24;
  // ASCII STL starts with "solid" and does not have the binary size (assimp decides the same way).
  const bool ascii = std::string_view(head.data(), 5) == "solid" && size != 84 + 50 * std::size_t{count};
  if (ascii) return std::nullopt;
  return count;
}

}  // namespace

bool is_assimp_mesh_extension(std::string_view ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".glb" || ext == ".gltf";
}

TriangleMesh import_mesh(const std::string& path) {
  const SourceLoc where{path};
  const std::string ext = lowercase(std::filesystem::path(path).extension().string());
  PlyHeader ply;
  // Every count a header declares is checked against the limits before assimp allocates for it
  // (a 200-byte PLY declaring 10^8 faces once made assimp take 1.6 GB before failing).
  if (ext == ".ply") {
    ply = read_ply_header(path);
    // Each face is at least one triangle.
    check_mesh_size(ply.vertices.value_or(0), ply.faces.value_or(0), where);
    check_mesh_memory(ply.vertices.value_or(0), ply.faces.value_or(0), where);
    if (ply.faces && *ply.faces == 0) {
      throw Error(where, fmt::format("the PLY header declares {} vertices and no faces (a point "
                                     "cloud?): there is no surface to render",
                                     ply.vertices.value_or(0)));
    }
    // assimp 5.2 pads a truncated ASCII PLY with copies of its last face: count the lines.
    if (ply.ascii && ply.data_lines != ply.declared_lines) {
      throw Error(where, fmt::format("the PLY header declares {} element lines ({} vertices, {} "
                                     "faces), the file has {}",
                                     ply.declared_lines, ply.vertices.value_or(0),
                                     ply.faces.value_or(0), ply.data_lines));
    }
  }
  if (ext == ".stl") {
    if (const auto triangles = binary_stl_triangles(path)) {
      check_mesh_size(3 * *triangles, *triangles, where);
      const auto size = std::filesystem::file_size(path);
      if (size < 84 + 50 * *triangles)
        throw Error(where, fmt::format("the binary STL header declares {} triangles ({} bytes), "
                                       "the file has {} bytes",
                                       *triangles, 84 + 50 * *triangles, size));
      check_mesh_memory(3 * *triangles, *triangles, where);
    }
  }
  // A glTF's accessors declare its counts; a GLB its chunk lengths (assimp allocates the JSON
  // chunk as declared) — and its JSON may nest deeper than assimp's parser can recurse.
  if (ext == ".glb" || ext == ".gltf") check_gltf(path);
  Assimp::Importer importer;
  // Read first without post-processing to count the polygons as the file has them.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw Error(where,
                fmt::format("assimp could not read the mesh: {}", importer.GetErrorString()));
  }
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0) {
    throw Error(where, "the file holds no mesh");
  }
  FaceCounts before;
  count_faces(*scene, *scene->mRootNode, before);
  std::size_t declared_vertices = before.vertices, declared_faces = before.polygons;
  // assimp's PLY reader is sound (preflight [5]), but the header states the count: check it.
  if (ply.faces && *ply.faces != before.polygons + before.other) {
    throw Error(where, fmt::format("the PLY header declares {} faces, assimp read {}", *ply.faces,
                                   before.polygons + before.other));
  }
  if (ply.faces) declared_faces = *ply.faces;
  if (ply.vertices) declared_vertices = *ply.vertices;

  unsigned steps =
      aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;
  if (ext == ".stl") {
    // STL stores one normal per facet; keeping them would keep every corner apart (no joined
    // vertices, hence no smooth normals). We generate angle-weighted ones instead.
    importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS);
    steps |= aiProcess_RemoveComponent;
  }
  scene = importer.ApplyPostProcessing(steps);
  if (scene == nullptr) {
    throw Error(where, fmt::format("assimp failed to post-process the mesh: {}",
                                   importer.GetErrorString()));
  }

  Flattener flat(*scene);
  flat.add_node(*scene->mRootNode, glm::dmat4(1.0), path);
  TriangleMesh mesh = std::move(flat.out);
  if (!flat.any_normals) mesh.normals.clear();
  if (!flat.any_uvs) mesh.uvs.clear();
  if (!flat.any_colors) mesh.colors.clear();
  if (mesh.triangle_count() != before.triangles) {
    throw Error(where, fmt::format("assimp made {} triangles of the {} polygons it read, expected "
                                   "{} (n - 2 per n-gon)",
                                   mesh.triangle_count(), before.polygons, before.triangles));
  }
  mesh.stats.declared_vertices = declared_vertices;
  mesh.stats.declared_faces = declared_faces;
  mesh.stats.loaded_polygons = before.polygons;
  mesh.stats.polygons_triangulated = before.ngons;
  mesh.stats.other_primitives_skipped = before.other;
  mesh.stats.triangles = mesh.triangle_count();
  return mesh;
}

}  // namespace zs
