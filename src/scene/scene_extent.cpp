#include "scene/scene_extent.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "math/transform.h"
#include "scene/scene.h"

namespace zs {
namespace {

std::string vec3_text(const glm::dvec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

/// |v| without overflow or underflow on the way.
double length_of(const glm::dvec3& v) {
  const double m = max_abs(v);
  return m > 0 && std::isfinite(m) ? m * glm::length(v / m) : m;
}

/// The spacing of doubles at magnitude `at`.
double spacing_at(double at) { return at * std::numeric_limits<double>::epsilon(); }

void check_box(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& eye,
               const std::string& name, const SourceLoc& loc) {
  if (!is_finite(lo) || !is_finite(hi))
    fail(loc, fmt::format("object '{}' is placed beyond what a double holds: its world box is "
                          "{} to {}",
                          name, vec3_text(lo), vec3_text(hi)));
  const double far = std::max(max_abs(lo - eye), max_abs(hi - eye));
  if (far > kMaxFrameDistance)
    fail(loc, fmt::format("object '{}' reaches {:.3g} from the camera eye {}: rays are traced in "
                          "float coordinates relative to the eye, which hold at most {:.0e}; move "
                          "the camera or the object",
                          name, far, vec3_text(eye), kMaxFrameDistance));
  const double extent = max_abs(hi - lo);
  if (extent < kMinFrameExtent)
    fail(loc, fmt::format("object '{}' spans {:.3g}, less than the {:.0e} that float coordinates "
                          "resolve; scale the scene up",
                          name, extent, kMinFrameExtent));
  const double at = std::max(max_abs(lo), max_abs(hi));
  if (extent < at * kMinRelativeExtent)
    fail(loc, fmt::format("object '{}' spans {:.3g} at coordinates of {:.3g}, where doubles are "
                          "{:.3g} apart: too coarse to trace it; move it nearer the origin",
                          name, extent, at, spacing_at(at)));
}

}  // namespace

void check_camera_geometry(const CameraDesc& camera) {
  const SourceLoc& loc = camera.loc;
  if (!is_finite(camera.eye) || !is_finite(camera.target) || !is_finite(camera.up))
    fail(loc, "camera eye, target and up must be finite");
  const glm::dvec3 view = camera.target - camera.eye;
  if (view == glm::dvec3(0))
    fail(loc, fmt::format("camera eye and target are the same point {}", vec3_text(camera.eye)));
  if (!is_finite(view) || max_abs(view) > kMaxFrameDistance)
    fail(loc, fmt::format("camera eye {} is {:.3g} from the target {}: rays are traced in float "
                          "coordinates relative to the eye, which hold at most {:.0e}",
                          vec3_text(camera.eye), length_of(view),
                          vec3_text(camera.target), kMaxFrameDistance));
  const double at = std::max(max_abs(camera.eye), max_abs(camera.target));
  if (max_abs(view) < at * kMinRelativeExtent)
    fail(loc, fmt::format("camera eye {} is {:.3g} from the target at coordinates of {:.3g}, "
                          "where doubles are {:.3g} apart: too close to give a view direction",
                          vec3_text(camera.eye), max_abs(view), at, spacing_at(at)));
  if (camera.up == glm::dvec3(0)) fail(loc, "camera up is the zero vector");
  // sin(angle between up and view) below 1e-9: no usable image plane (docs/architecture.md §4
  // builds u = normalize(cross(up, w))). Unit vectors at their own scale (math/transform) keep
  // the test independent of the scale of either.
  if (!(glm::length(glm::cross(unit_vector(camera.up), unit_vector(view))) >= 1e-9))
    fail(loc, fmt::format("camera up {} is parallel to the view direction {} (target - eye)",
                          vec3_text(camera.up), vec3_text(view)));
  if (camera.orthographic && !(camera.height <= kMaxFrameDistance))
    fail(loc, fmt::format("orthographic height {:.3g} is more than {:.0e}, what float coordinates "
                          "relative to the eye hold",
                          camera.height, kMaxFrameDistance));
  if (camera.stereo && !(camera.stereo->separation <= kMaxFrameDistance))
    fail(camera.stereo->loc.line > 0 ? camera.stereo->loc : loc,
         fmt::format("stereo separation {:.3g} is more than {:.0e}, what float coordinates "
                     "relative to the eye hold",
                     camera.stereo->separation, kMaxFrameDistance));
}

void check_scene_extent(const Scene& scene, const SceneDesc& desc) {
  const CameraDesc& camera = desc.camera;
  check_camera_geometry(camera);
  const double aspect = static_cast<double>(desc.render.width) / desc.render.height;
  if (camera.orthographic && !(0.5 * camera.height * std::max(1.0, aspect) <= kMaxFrameDistance))
    fail(camera.loc, fmt::format("an orthographic window {:.3g} wide is more than {:.0e}, what "
                                 "float coordinates relative to the eye hold",
                                 camera.height * aspect, kMaxFrameDistance));
  for (size_t i = 0; i < desc.lights.size() && i < scene.lights.size(); ++i)
    if (!is_finite(scene.lights[i].direction) || !is_finite(scene.lights[i].radiance))
      fail(desc.lights[i].loc, "the light's direction or radiance is not a finite number");

  size_t implicit = 0, mesh = 0;
  for (const ObjectDesc& o : desc.objects) {
    if (o.mesh) {
      if (mesh >= scene.meshes.size()) break;
      const MeshObject& m = scene.meshes[mesh++];
      if (m.mesh->positions.empty()) continue;
      glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
      for (const glm::vec3& p : m.mesh->positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
      }
      glm::dvec3 wlo(std::numeric_limits<double>::infinity()), whi(-wlo);
      for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 c((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y,
                           (corner & 4) ? hi.z : lo.z, 1.0);
        const glm::dvec3 w(m.world_from_object * c);
        wlo = glm::min(wlo, w);
        whi = glm::max(whi, w);
      }
      check_box(wlo, whi, camera.eye, o.name, o.loc);
    } else {
      if (implicit >= scene.objects.size()) break;
      const auto [lo, hi] = scene.objects[implicit++]->world_box();
      check_box(lo, hi, camera.eye, o.name, o.loc);
    }
  }
}

}  // namespace zs
