// render/texture: image textures through one OpenImageIO TextureSystem (MIP-mapped, filtered,
// wrap modes), returning linear RGB whatever the file stores. Created only when a scene uses an
// image (environment or material): a scene without textures never starts the texture system.
#pragma once

#include <memory>
#include <string>

#include <glm/vec3.hpp>

#include "core/error.h"
#include "scene/scene_desc.h"

namespace zs {

/// How lookups outside [0, 1] behave.
enum class TextureWrap { clamp, periodic };

/// How (s, t) change across a pixel's footprint (render/footprint); all zero reads MIP level 0.
struct TextureFootprint {
  double dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
};

/// Opened textures by id. Lookups are thread-safe.
class TextureCache {
 public:
  TextureCache();
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  /// Opens `path` now, so a bad file is an error before rendering (at `where`), and returns its
  /// id. The same path opened twice gives the same id.
  int open(const std::string& path, const SourceLoc& where);

  /// Linear RGB at (s, t), t = 0 at the top of the image, filtered by `filter` over the MIP
  /// level the footprint asks for.
  glm::dvec3 lookup(int id, double s, double t, TextureWrap wrap, TextureFilter filter,
                    const TextureFootprint& footprint = {}) const;
  /// Linear RGB of a lat-long environment map along `direction` (y up); `ddx`, `ddy` are the
  /// footprint's spread of directions (zero: level 0).
  glm::dvec3 environment(int id, const glm::dvec3& direction, TextureFilter filter,
                         const glm::dvec3& ddx = glm::dvec3(0),
                         const glm::dvec3& ddy = glm::dvec3(0)) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace zs
