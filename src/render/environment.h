// render/environment: what a ray that leaves the scene sees — a colour, a lat-long image or a
// cube map — for the background and for mirror reflections. Built only when a scene has an
// [environment]; images are sampled through the scene's TextureCache.
#pragma once

#include <array>
#include <filesystem>
#include <memory>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "render/texture.h"
#include "scene/scene_desc.h"

namespace zs {

/// The cube-map face for a direction by its major axis, OpenGL convention: 0..5 = +x −x +y −y
/// +z −z, with (s, t) in [0, 1]² and t = 0 at the top of the face image.
int cube_face(const glm::dvec3& direction, double& s, double& t);
/// (s, t) of `direction` projected onto cube face `face` (as cube_face gives them on its own
/// face), for the footprint of a lookup whose directions straddle a face's edge.
void face_coordinates(int face, const glm::dvec3& direction, double& s, double& t);

/// Radiance arriving from infinitely far away along a direction.
class Environment {
 public:
  /// Opens the images in `textures` (which must outlive the environment); throws zs::Error at
  /// the [environment] path if one cannot be read. `textures` may be null for a colour.
  Environment(const EnvironmentDesc& desc, TextureCache* textures);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  /// Linear RGB seen looking along `direction` (world space, any length) by a ray cone of
  /// angle `spread` (render/footprint; 0: MIP level 0). Thread-safe.
  glm::dvec3 radiance(const glm::dvec3& direction, double spread = 0) const;

 private:
  EnvironmentDesc::Kind kind_;
  glm::dvec3 color_;
  double intensity_;
  TextureFilter filter_;
  glm::dmat3 env_from_world_;  ///< undoes `rotate`
  TextureCache* textures_ = nullptr;
  int latlong_ = -1;
  std::array<int, 6> faces_{};
  std::filesystem::path scratch_;  ///< faces cut out of a cross-layout image, removed with us
};

}  // namespace zs
