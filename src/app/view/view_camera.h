// app/view/view_camera: what a drag, the wheel and a pan do to the camera of `zeroset view` —
// the virtual trackball (math/trackball) turning the view about its target, zoom along the view,
// pan in the image plane. The page sends the gesture; the arithmetic lives here, once.
#pragma once

#include <glm/vec2.hpp>

#include "scene/scene_desc.h"

namespace zs {

/// Turns the camera about its target as the trackball turns the surface for a drag from a to b
/// (image coordinates: x right, y up, the shorter image side spanning [−1, 1]; the ball has
/// radius 1). The surface follows the mouse, so the camera turns the other way.
CameraDesc turned(const CameraDesc& camera, const glm::dvec2& a, const glm::dvec2& b);

/// The eye moved towards the target by `factor` (< 1 closer, > 1 farther; orthographic views
/// scale their height instead).
CameraDesc zoomed(const CameraDesc& camera, double factor);

/// Eye and target moved together in the image plane by `d` in the same image coordinates, so
/// the point at the target's depth follows the mouse.
CameraDesc panned(const CameraDesc& camera, const glm::dvec2& d);

/// Empty when `camera` can be rendered, else why not (eye at the target, up along the view, a
/// value not finite or beyond 1e6): the message of a 400.
std::string camera_problem(const CameraDesc& camera);

}  // namespace zs
