#include "render/stereo.h"

#include <algorithm>
#include <utility>

namespace zs {
namespace {

void add(RenderStats& total, const RenderStats& s) {
  total.seconds += s.seconds;
  total.setup_seconds += s.setup_seconds;
  total.threads = s.threads;
  total.mesh_prototypes = s.mesh_prototypes;
  total.texture_system = total.texture_system || s.texture_system;
  total.primary_rays += s.primary_rays;
  total.shadow_rays += s.shadow_rays;
  total.reflection_rays += s.reflection_rays;
  total.hits += s.hits;
  total.misses += s.misses;
  total.singular_normals += s.singular_normals;
  total.clamped_radiance += s.clamped_radiance;
  total.eval += s.eval;
  total.per_object.resize(s.per_object.size());
  for (size_t i = 0; i < s.per_object.size(); ++i) total.per_object[i] += s.per_object[i];
  total.volumes += s.volumes;
  total.probe += s.probe;
  total.spans_setup_seconds += s.spans_setup_seconds;
}

void copy_pixel(const Film& from, int x, int y, Film& to, int to_x) {
  to.rgba(to_x, y) = from.rgba(x, y);
  const FilmPlanes& planes = to.planes();
  if (planes.depth) to.depth(to_x, y) = from.depth(x, y);
  if (planes.normal) to.normal(to_x, y) = from.normal(x, y);
  if (planes.evals) to.evals(to_x, y) = from.evals(x, y);
  if (planes.unresolved) to.unresolved(to_x, y) = from.unresolved(x, y);
  if (planes.steps) to.steps(to_x, y) = from.steps(x, y);
}

}  // namespace

Camera stereo_camera(const CameraDesc& desc, int width, int height, bool right) {
  const double half = 0.5 * desc.stereo->separation;
  return Camera(desc, width, height, right ? half : -half, desc.stereo->convergence);
}

Film side_by_side(const Film& left, const Film& right) {
  Film out(2 * left.width(), left.height(), left.planes());
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      copy_pixel(left, x, y, out, x);
      copy_pixel(right, x, y, out, left.width() + x);
    }
  return out;
}

Film anaglyph(const Film& left, const Film& right) {
  Film out(left.width(), left.height(), left.planes());
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      copy_pixel(left, x, y, out, x);
      const auto& r = right.rgba(x, y);
      auto& o = out.rgba(x, y);
      o[1] = r[1];
      o[2] = r[2];
      o[3] = std::max(o[3], r[3]);
    }
  return out;
}

RenderResult render_view(const Scene& scene, const RenderOptions& options) {
  const CameraDesc& camera = scene.desc.camera;
  if (!camera.stereo) return render(scene, options);
  const int w = scene.desc.render.width, h = scene.desc.render.height;
  RenderResult left = render(scene, stereo_camera(camera, w, h, false), options);
  RenderResult right = render(scene, stereo_camera(camera, w, h, true), options);
  RenderResult out;
  out.film = camera.stereo->anaglyph ? anaglyph(left.film, right.film)
                                     : side_by_side(left.film, right.film);
  out.stats = std::move(left.stats);
  add(out.stats, right.stats);
  return out;
}

}  // namespace zs
