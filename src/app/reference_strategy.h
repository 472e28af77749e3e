// app/reference_strategy: what a render is judged against — the reference strategy of a scene
// and the view cosines that mark its tangent pixels — shared by `compare` and `view`'s error
// heat map.
#pragma once

#include <string>
#include <vector>

#include "image/film.h"
#include "scene/scene.h"

namespace zs {

/// The strategy a comparison measures against when none is named: exact for polynomials
/// (sturm), interval arithmetic otherwise.
std::string default_reference(const SceneDesc& desc);

/// n·d of the reference hit per pixel (camera ray through the pixel centre), for tangent_pixels.
std::vector<float> view_cosines(const Scene& scene, const Film& film);

}  // namespace zs
