// geom/gltf_check: a glTF file (.gltf JSON or .glb binary) checked before assimp reads it — its
// nesting, the GLB chunk lengths and what its accessors declare — so that a small file declaring
// huge counts is refused with the count, before assimp allocates for it (geom/mesh_import).
#pragma once

#include <cstddef>
#include <string>

namespace zs {

/// How deep a glTF's JSON may nest arrays and objects: assimp's parser (rapidjson) recurses once
/// per level and overflows the stack near a million; real files nest fewer than ten.
inline constexpr int kMaxGltfNesting = 64;
/// How large a glTF's JSON (a .gltf file, with any base64 buffers in it, or a GLB's JSON chunk)
/// may be.
inline constexpr std::size_t kMaxGltfJsonBytes = std::size_t{256} << 20;

/// What the meshes of a glTF declare, summed over every primitive of every mesh.
struct GltfCounts {
  std::size_t vertices = 0;  ///< POSITION accessor counts
  std::size_t faces = 0;     ///< the faces assimp makes: triangles, or points and lines
};

/// Checks `path` (.gltf or .glb): the GLB header and chunk lengths against the file's size, the
/// JSON's size, nesting (kMaxGltfNesting) and syntax, then the declared vertices and faces against
/// the mesh limits and the memory available (check_mesh_size, check_mesh_memory), and that each
/// accessor fits its buffer view, each view its buffer and each buffer the bytes behind it (the
/// GLB's BIN chunk, a data: URI, an external file). Throws an input zs::Error at `path` (at
/// line:col of a .gltf for a fault of its JSON text) naming the accessor, view or buffer.
GltfCounts check_gltf(const std::string& path);

}  // namespace zs
