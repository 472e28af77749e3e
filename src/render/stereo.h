// render/stereo: two views of a scene for depth — parallel eyes with off-axis frusta converging
// at a set distance — combined into a side-by-side pair or a red–cyan anaglyph.
#pragma once

#include "image/film.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace zs {

/// The left (right = false) or right eye of `desc.stereo` (which must be set): the eye moved by
/// ∓separation/2 along the camera's right vector, converging at `desc.stereo->convergence`.
Camera stereo_camera(const CameraDesc& desc, int width, int height, bool right);

/// Left view on the left, right view on the right (for parallel free-viewing and stereo
/// viewers): a 2W × H film, AOVs included.
Film side_by_side(const Film& left, const Film& right);

/// Red from the left view, green and blue from the right (red–cyan glasses, red over the left
/// eye), in linear light; the AOVs are the left view's.
Film anaglyph(const Film& left, const Film& right);

/// The scene's image: one view, or with [camera] stereo both eyes combined as `stereo_output`
/// asks. The statistics are the two views' together.
RenderResult render_view(const Scene& scene, const RenderOptions& options = {});

}  // namespace zs
