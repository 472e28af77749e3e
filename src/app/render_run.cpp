// app/render_run: RenderArgs into overrides and options, the --stats JSON, the warnings; see
// render_run.h.
#include "app/render_run.h"

#include <fmt/format.h>

#include "core/text.h"

namespace zs {
namespace {

/// The "volumes" entry of --stats ("" for a scene without volumes): samples are the cost, the
/// step-doubling difference shows what halving the sampling would change.
std::string volume_stats(const Scene& scene, const RenderStats& s) {
  if (scene.volumes.empty()) return {};
  const VolumeStats& v = s.volumes;
  std::string steps;
  for (const Volume& volume : scene.volumes) {
    if (!steps.empty()) steps += ", ";
    steps += fmt::format("{{\"name\": {}, \"step\": {:.6g}}}", json_quote(volume.name()),
                         volume.step());
  }
  return fmt::format(
      "  \"volumes\": {{\"rays\": {}, \"samples\": {}, \"samples_per_ray\": {:.2f}, "
      "\"early_terminations\": {}, \"shadow_rays\": {}, \"shadow_samples\": {}, "
      "\"nonfinite_densities\": {},\n"
      "    \"step_doubling_difference\": {{\"mean\": {:.6f}, \"max\": {:.6f}}},\n"
      "    \"steps\": [{}]}},\n",
      v.rays, v.samples, v.rays ? static_cast<double>(v.samples) / static_cast<double>(v.rays) : 0.0,
      v.early_terminations, v.shadow_rays, v.shadow_samples, v.nonfinite,
      v.rays ? v.doubling_sum / static_cast<double>(v.rays) : 0.0, v.doubling_max, steps);
}

}  // namespace

SceneOverrides render_overrides(const RenderArgs& args) {
  SceneOverrides overrides;
  overrides.width = args.width;
  overrides.height = args.height;
  overrides.samples = args.samples;
  overrides.strategy = args.strategy;
  overrides.precision = args.precision;
  apply_tuning(args.tuning, overrides);
  return overrides;
}

RenderOptions render_options(const RenderArgs& args, const FilmPlanes& planes) {
  RenderOptions options;
  options.threads = args.threads.value_or(0);
  options.progress = args.progress;
  options.planes = planes;
  apply_tuning(args.tuning, options);
  return options;
}

std::string render_stats_json(const RenderArgs& args, const std::string& output, const Scene& scene,
                              const RenderStats& s, double load_seconds,
                              const RenderPhases& phases, const std::string& tuning,
                              const std::string& frame) {
  const uint64_t rays = s.primary_rays + s.shadow_rays + s.reflection_rays;
  const uint64_t evaluations = s.eval.evals + s.eval.gradient_evals;
  std::string objects;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const EvalStats& e = s.per_object[i];
    const BrickGrid* bricks = scene.objects[i]->bricks();
    if (!objects.empty()) objects += ",";
    objects += fmt::format(
        "\n    {{\"name\": {}, \"strategy\": {}, \"evaluations\": {}, \"steps\": {}, "
        "\"refine_iterations\": {}, \"nonfinite_evaluations\": {}, \"unresolved_spans\": {}, "
        "\"fallbacks\": {}, \"max_slope\": {}, \"bricks\": {}}}",
        json_quote(scene.objects[i]->name()), json_quote(scene.objects[i]->strategy_label()),
        e.evals + e.gradient_evals, e.steps, e.refine_iterations, e.nonfinite, e.unresolved,
        e.fallbacks, e.max_slope, bricks ? bricks->resolution() : 0);
  }
  return fmt::format(
      "{{\n"
      "{}"
      "  \"scene\": {},\n  \"output\": {},\n"
      "  \"width\": {}, \"height\": {}, \"samples\": {}, \"threads\": {},\n"
      "  \"load_seconds\": {:.6f}, \"setup_seconds\": {:.6f}, \"time_seconds\": {:.6f},\n"
      "  \"phases\": {{\"process_start_seconds\": {:.3f}, \"parse_seconds\": {:.6f}, "
      "\"build_scene_seconds\": {:.6f}, \"embree_device_seconds\": {:.6f}, "
      "\"write_seconds\": {:.6f}, \"image_module_wait_seconds\": {:.6f}, "
      "\"image_module_load_seconds\": {:.6f}}},\n"
      "  \"rays\": {}, \"primary_rays\": {}, \"shadow_rays\": {}, \"reflection_rays\": {},\n"
      "  \"evaluations\": {}, \"evaluations_per_ray\": {:.3f},\n"
      "  \"point_evaluations\": {}, \"gradient_evaluations\": {},\n"
      "  \"hits\": {}, \"misses\": {},\n"
      "  \"steps\": {}, \"refine_iterations\": {}, \"brackets\": {},\n"
      "  \"nonfinite_evaluations\": {}, \"budget_exhausted_rays\": {}, \"singular_normals\": {},\n"
      "  \"clamped_radiance\": {},\n"
      "  \"mesh_prototypes\": {}, \"texture_system\": {}, \"embree\": {},\n"
      "  \"cpu_seconds\": {:.6f}, \"coherent_restrictions\": {},\n"
      "  \"shadow_pencils\": {}, \"shadow_restrictions\": {}, \"shadow_fallbacks\": {},\n"
      "  \"tuning\": {},\n"
      "{}"
      "  \"objects\": [{}\n  ]\n"
      "}}\n",
      frame, json_quote(args.scene), json_quote(output), scene.desc.render.width,
      scene.desc.render.height, scene.desc.render.samples, s.threads, load_seconds,
      s.setup_seconds, s.seconds, phases.process_start, phases.parse, phases.build_scene,
      s.device_seconds, phases.write, phases.image_module_wait, phases.image_module_load, rays,
      s.primary_rays, s.shadow_rays, s.reflection_rays, evaluations,
      rays ? static_cast<double>(evaluations) / static_cast<double>(rays) : 0.0, s.eval.evals,
      s.eval.gradient_evals, s.hits, s.misses, s.eval.steps, s.eval.refine_iterations,
      s.eval.brackets, s.eval.nonfinite, s.eval.budget_exhausted, s.singular_normals, s.clamped_radiance,
      s.mesh_prototypes, s.texture_system, s.embree, s.cpu_seconds, s.eval.coherent,
      s.shadow_pencils, s.eval.shadow_restrictions, s.eval.shadow_fallbacks, tuning,
      volume_stats(scene, s),
      objects);
}

std::vector<std::string> render_warnings(const Scene& scene, const RenderStats& stats) {
  std::vector<std::string> out = scene.warnings;
  if (stats.clamped_radiance > 0)
    out.push_back(fmt::format("{} colour values were NaN or beyond ±{:.0e} and were clamped at "
                              "the film", stats.clamped_radiance, kMaxFilmRadiance));
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const EvalStats& s = stats.per_object[i];
    const std::string& name = scene.objects[i]->name();
    if (s.nonfinite > 0)
      out.push_back(fmt::format("object '{}': {} evaluations of f returned NaN or infinity", name,
                                s.nonfinite));
    if (s.budget_exhausted > 0)
      out.push_back(fmt::format("object '{}': {} rays reached the strategy's iteration limit",
                                name, s.budget_exhausted));
    // What the strategy itself checks of its work (roots: StrategyInfo::check_render).
    if (const StrategyInfo* strategy = scene.objects[i]->strategy; strategy && strategy->check_render)
      for (const std::string& w : strategy->check_render(scene.objects[i]->strategy_options, s))
        out.push_back(fmt::format("object '{}': {}", name, w));
    if (s.unresolved > 0)
      out.push_back(fmt::format("object '{}': {} spans could not be resolved (tangent contacts)",
                                name, s.unresolved));
  }
  if (stats.volumes.nonfinite > 0)
    out.push_back(fmt::format("{} volume density samples were NaN or infinite (taken as 0)",
                              stats.volumes.nonfinite));
  return out;
}

}  // namespace zs
