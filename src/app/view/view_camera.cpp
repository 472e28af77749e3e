// app/view/view_camera: trackball turns, zoom and pan of a CameraDesc (docs/architecture.md §4).
#include "app/view/view_camera.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "math/trackball.h"
#include "math/transform.h"

namespace zs {
namespace {

/// The camera's frame of §4: u right, v up, w from the target towards the eye.
glm::dmat3 camera_frame(const CameraDesc& c) {
  const glm::dvec3 w = unit_vector(c.eye - c.target);
  const glm::dvec3 u = unit_vector(glm::cross(c.up, w));
  return glm::dmat3(u, glm::cross(w, u), w);
}

/// The half-extent of the image's shorter side at the target's depth, in world units.
double half_view(const CameraDesc& c) {
  if (c.orthographic) return c.height / 2;
  return glm::length(c.eye - c.target) * std::tan(c.fov * M_PI / 360.0);
}

}  // namespace

CameraDesc turned(const CameraDesc& camera, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dmat3 frame = camera_frame(camera);
  // The trackball's rotation in the camera's coordinates, carried to world space: B R Bᵀ. The
  // surface turns by it, so the camera about the target by its inverse (the transpose).
  const glm::dmat3 turn = frame * trackball_rotation(a, b) * glm::transpose(frame);
  const glm::dmat3 inverse = glm::transpose(turn);
  CameraDesc out = camera;
  out.eye = camera.target + inverse * (camera.eye - camera.target);
  out.up = inverse * frame[1];
  return out;
}

CameraDesc zoomed(const CameraDesc& camera, double factor) {
  CameraDesc out = camera;
  if (camera.orthographic) out.height = camera.height * factor;
  else out.eye = camera.target + factor * (camera.eye - camera.target);
  return out;
}

CameraDesc panned(const CameraDesc& camera, const glm::dvec2& d) {
  const glm::dmat3 frame = camera_frame(camera);
  // Dragging right moves the picture right: the camera moves left.
  const glm::dvec3 shift = -half_view(camera) * (d.x * frame[0] + d.y * frame[1]);
  CameraDesc out = camera;
  out.eye += shift;
  out.target += shift;
  return out;
}

std::string camera_problem(const CameraDesc& c) {
  constexpr double limit = 1e6;
  for (const glm::dvec3& v : {c.eye, c.target, c.up})
    if (!is_finite(v) || max_abs(v) > limit) return "camera vectors must be finite and within ±1e6";
  const glm::dvec3 view = c.eye - c.target;
  if (!(max_abs(view) > 1e-9)) return "the eye must not be at the target";
  if (!(max_abs(c.up) > 0)) return "up must not be zero";
  const double sine = glm::length(glm::cross(unit_vector(view), unit_vector(c.up)));
  if (!(sine > 1e-6)) return "up must not be parallel to the view";
  if (c.orthographic ? !(c.height > 1e-9 && c.height < limit) : !(c.fov > 0.1 && c.fov < 179))
    return "the view's height or fov is out of range";
  return {};
}

}  // namespace zs
