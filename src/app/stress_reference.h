// app/stress_reference: the high-precision reference of the extremes suite — every camera ray
// traced again in long double, independently of the renderer's camera, Embree, bounds clipping
// and root finders: dense sampling of g(t) with dip detection, bisection in long double.
#pragma once

#include <vector>

#include "image/film.h"
#include "scene/scene.h"

namespace zs {

/// Per pixel, the first root of the exact (long double) camera ray through the pixel centre
/// over the scene's implicit objects. `film` has depth (+inf on a miss) and world normals
/// (±∇f/|∇f|, turned to face the viewer as the renderer's film normals are);
/// `film.unresolved` is 1 where the ray grazes a surface without crossing it (within half a
/// pixel footprint) or hits a singular point, so compare's tangent_pixels sets it apart.
struct ReferenceRender {
  Film film;
  std::vector<float> view_cosines;  ///< n·d of the reference hit per pixel (0 on a miss)
  long grazing_pixels = 0;          ///< pixels marked unresolved
  long singular_hits = 0;           ///< hits where ∇f vanished
};

/// Samples per ray of the reference (uniform in t over the ray's span in the bounds).
inline constexpr int reference_samples = 1024;

/// Traces `scene` (implicit objects only; meshes are ignored) at its render size.
ReferenceRender reference_render(const Scene& scene);

}  // namespace zs
