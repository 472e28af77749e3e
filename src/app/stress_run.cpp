#include "app/stress_run.h"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "image/film_metrics.h"
#include "scene/scene_file.h"

namespace zs {

Scene build_stress_scene(const StressCase& c, int size, const std::string& strategy,
                         const std::string& precision, bool reference, const Tuning& tuning) {
  const std::string& toml = reference && !c.reference_toml.empty() ? c.reference_toml : c.toml;
  const std::string text =
      fmt::format("[render]\nwidth = {0}\nheight = {0}\nsamples = 1\n", size) + toml;
  SceneOverrides overrides;
  if (!strategy.empty()) overrides.strategy = strategy;
  if (!precision.empty()) overrides.precision = precision;
  apply_tuning(tuning, overrides);
  Scene scene = build_scene(parse_scene_text(text, "stress:" + c.id), overrides);
  const auto& modify = reference ? (c.reference_toml.empty() ? c.modify : c.modify_reference) : c.modify;
  if (modify) modify(scene);
  return scene;
}

StressReference make_stress_reference(const StressCase& c, int size) {
  const auto start = std::chrono::steady_clock::now();
  StressReference r;
  const Scene scene = build_stress_scene(c, size, "", "", true);  // no bricks: the reference
  r.render = reference_render(scene);
  r.tangent = tangent_pixels(r.render.film, r.render.view_cosines);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::isfinite(r.render.film.depth(x, y)) && !r.tangent[static_cast<size_t>(y) * size + x]) ++r.hits;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

long count_nonfinite_pixels(const Film& film) {
  long n = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      bool bad = std::isnan(film.depth(x, y));
      for (float v : film.rgba(x, y)) bad = bad || !std::isfinite(v);
      for (float v : film.normal(x, y)) bad = bad || !std::isfinite(v);
      n += bad;
    }
  return n;
}

StressCell run_stress_cell(const StressCase& c, const StressReference& reference, int size,
                           const std::string& strategy, const std::string& precision, int threads,
                           const Tuning& tuning) {
  StressCell cell;
  cell.strategy = strategy.empty() ? "embree" : strategy;
  cell.precision = precision.empty() ? "double" : precision;
  Scene scene;
  try {
    scene = build_stress_scene(c, size, strategy, precision, false, tuning);
  } catch (const Error& e) {
    cell.error = e.message();
    return cell;
  }
  RenderOptions options{.threads = threads, .progress = false};
  apply_tuning(tuning, options);
  cell.result = render(scene, options);
  const RenderStats& s = cell.result.stats;
  const FilmComparison cmp = compare_films(reference.render.film, cell.result.film, reference.tangent);
  cell.pixels = cmp.pixels;
  cell.compared = cmp.pixels - cmp.tangent_pixels;
  cell.false_hits = cmp.false_hits;
  cell.false_misses = cmp.false_misses;
  cell.tangent_pixels = cmp.tangent_pixels;
  cell.tangent_mismatches = cmp.tangent_mismatches;
  // The film clamps non-finite colour (render/integrator); a clamp still counts as a NaN pixel
  // here, so the suite keeps seeing what the renderer computed.
  cell.nonfinite_pixels = count_nonfinite_pixels(cell.result.film) +
                          static_cast<long>(cell.result.stats.clamped_radiance);
  cell.evals_per_pixel = cmp.evals_per_pixel_mean;
  const uint64_t rays = s.primary_rays + s.shadow_rays + s.reflection_rays;
  cell.evals_per_ray = rays ? static_cast<double>(s.eval.evals + s.eval.gradient_evals) / static_cast<double>(rays) : 0;
  cell.nonfinite_evals = s.eval.nonfinite;
  cell.singular_normals = s.singular_normals;
  cell.depth_error_max = cmp.depth_error_max / c.scale;
  cell.seconds = s.seconds;
  for (const auto& w : scene.warnings) cell.warnings.push_back(w);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (s.per_object[i].nonfinite > 0)
      cell.warnings.push_back(fmt::format("object '{}': {} evaluations of f returned NaN or infinity",
                                          scene.objects[i]->name(), s.per_object[i].nonfinite));
  return cell;
}

}  // namespace zs
