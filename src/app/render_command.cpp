#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <unistd.h>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/frames.h"
#include "core/text.h"
#include "image/image_backend.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "render/stereo.h"
#include "scene/scene.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

/// Where a render's wall time went before and after the pixel loop (--stats "phases").
struct Phases {
  double process_start = -1;  ///< process creation to run_render: the dynamic loader's share
  double parse = 0;           ///< reading the scene file (and the catalogue entries it names)
  double build_scene = 0;     ///< compiling equations, choosing strategies, loading meshes
  double write = 0;           ///< encoding and writing the image
  /// Time blocked waiting for the image module (image/image_backend.h): for a JPEG or EXR
  /// output it loads on a background thread from the end of the parse and is joined before
  /// the pixel loop; textures load it when the render opens them; a PNG-only render never does
  double image_module_wait = 0;
  double image_module_load = 0;  ///< how long loading the image module took (in the background)
};

/// Seconds since this process was created, from /proc/self/stat (clock-tick resolution, usually
/// 10 ms); −1 where /proc cannot tell.
double seconds_since_process_start() {
  std::FILE* f = std::fopen("/proc/self/stat", "r");
  if (!f) return -1;
  char buffer[1024];
  const size_t n = std::fread(buffer, 1, sizeof buffer - 1, f);
  std::fclose(f);
  buffer[n] = 0;
  // Field 22 (starttime) counts from the ')' that ends field 2, which may contain spaces.
  const char* p = std::strrchr(buffer, ')');
  if (!p) return -1;
  unsigned long long start_ticks = 0;
  int field = 2;
  for (const char* c = p + 1; *c && field < 22; ++c)
    if (*c == ' ' && ++field == 22) start_ticks = std::strtoull(c + 1, nullptr, 10);
  timespec now{};
  if (field != 22 || clock_gettime(CLOCK_BOOTTIME, &now) != 0) return -1;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec) -
         static_cast<double>(start_ticks) / ticks;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string default_output(const std::string& scene_path) {
  return std::filesystem::path(scene_path).stem().string() + ".png";
}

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

/// The --stats JSON object of one render (several lines, indented). `tuning`: tuning_json's
/// object, the switches the render ran with; `frame`: "" or the "frame" entries of a sequence.
std::string stats_json(const RenderArgs& args, const std::string& output, const Scene& scene,
                       const RenderStats& s, double load_seconds, const Phases& phases,
                       const std::string& tuning, const std::string& frame = "") {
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

/// `json` on one line (JSON Lines): its line breaks and indentation are layout only, since
/// json_quote escapes every control character inside strings.
std::string one_line(const std::string& json) {
  std::string out;
  for (size_t i = 0; i < json.size(); ++i) {
    if (json[i] != '\n') {
      out += json[i];
      continue;
    }
    while (i + 1 < json.size() && json[i + 1] == ' ') ++i;
    if (i + 1 < json.size() && out.back() != '{' && out.back() != '[' && json[i + 1] != '}' &&
        json[i + 1] != ']')
      out += ' ';
  }
  return out + "\n";
}

/// Per-object warnings about work that may have cost accuracy.
void report_warnings(const Scene& scene, const RenderStats& stats) {
  for (const auto& w : scene.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (stats.clamped_radiance > 0)
    fmt::print(stderr, "warning: {} colour values were NaN or beyond ±{:.0e} and were clamped at "
                       "the film\n", stats.clamped_radiance, kMaxFilmRadiance);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const EvalStats& s = stats.per_object[i];
    const std::string& name = scene.objects[i]->name();
    if (s.nonfinite > 0)
      fmt::print(stderr, "warning: object '{}': {} evaluations of f returned NaN or infinity\n",
                 name, s.nonfinite);
    if (s.budget_exhausted > 0)
      fmt::print(stderr,
                 "warning: object '{}': {} rays reached the strategy's iteration limit\n", name,
                 s.budget_exhausted);
    // What the strategy itself checks of its work (roots: StrategyInfo::check_render).
    if (const StrategyInfo* strategy = scene.objects[i]->strategy; strategy && strategy->check_render)
      for (const std::string& w : strategy->check_render(scene.objects[i]->strategy_options, s))
        fmt::print(stderr, "warning: object '{}': {}\n", name, w);
    if (s.unresolved > 0)
      fmt::print(stderr, "warning: object '{}': {} spans could not be resolved (tangent contacts)\n",
                 name, s.unresolved);
  }
}

/// Volume densities that were not finite.
void report_volume_warnings(const RenderStats& stats) {
  if (stats.volumes.nonfinite > 0)
    fmt::print(stderr, "warning: {} volume density samples were NaN or infinite (taken as 0)\n",
               stats.volumes.nonfinite);
}

/// The film planes write_image reads for `path`: depth and normal for EXR, none for PNG/JPEG.
FilmPlanes planes_written(const std::string& path) {
  FilmPlanes planes = FilmPlanes::colour_only();
  if (image_format_for(path) == ImageFormat::exr) planes.depth = planes.normal = true;
  return planes;
}

/// Renders each frame to its numbered file. The first and last frames are built before any is
/// traced, so a bad value fails early; each frame's scene lives only while it renders.
int render_frames(const RenderArgs& args, const std::vector<SceneDesc>& frames,
                  const SceneOverrides& overrides, const std::string& output,
                  double parse_seconds) {
  build_scene(frames.back(), overrides);
  // As in run_render: no frame is traced when the image module is needed and cannot load.
  if (image_format_for(output) != ImageFormat::png) image_backend();
  RenderOptions options;
  options.threads = args.threads.value_or(0);
  options.progress = args.progress;
  options.planes = planes_written(output);
  apply_tuning(args.tuning, options);
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto start = std::chrono::steady_clock::now();
    Phases phases;
    phases.parse = parse_seconds;
    const Scene scene = build_scene(frames[k], overrides);
    phases.build_scene = seconds_since(start);
    const RenderResult result = render_view(scene, options);
    const std::string path = frame_path(output, static_cast<int>(k));
    const auto write_start = std::chrono::steady_clock::now();
    write_image(path, result.film);
    phases.write = seconds_since(write_start);
    phases.image_module_wait = image_backend_wait_seconds();
    phases.image_module_load = image_backend_load_seconds();
    report_warnings(scene, result.stats);
    report_volume_warnings(result.stats);
    // --stats: one JSON object per frame and line (JSON Lines), numbered from 1 as the files.
    if (args.stats)
      fmt::print("{}", one_line(stats_json(
                           args, path, scene, result.stats, phases.build_scene, phases,
                           tuning_json(options, overrides),
                           fmt::format("  \"frame\": {}, \"frames\": {},\n", k + 1, frames.size()))));
    fmt::print(stderr, "wrote {} ({:.2f} s)\n", path, result.stats.seconds);
  }
  return 0;
}

}  // namespace

int run_render(const RenderArgs& args) {
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  Phases phases;
  phases.process_start = seconds_since_process_start();
  const auto start = clock::now();
  const std::string output = args.output.empty() ? default_output(args.scene) : args.output;
  // Before any work: a render that cannot be saved is not started.
  check_writable(output);
  // PNG is written without OpenImageIO; JPEG and EXR need the image module, which then loads
  // while the scene is built (textures load it when the render opens them). Not before the
  // parse: an exit on a bad scene file would wait for the load to finish.
  const bool image_module = image_format_for(output) != ImageFormat::png;

  SceneOverrides overrides;
  overrides.width = args.width;
  overrides.height = args.height;
  overrides.samples = args.samples;
  overrides.strategy = args.strategy;
  overrides.precision = args.precision;
  apply_tuning(args.tuning, overrides);
  const auto parse_start = clock::now();
  SceneDesc desc = read_any_scene_file(args.scene);
  phases.parse = since(parse_start);
  if (image_module) preload_image_backend();
  if (args.param_sweep || args.orbit) {
    if (args.param_sweep && args.orbit)
      fail(SourceLoc{"--orbit"}, "give --param or --orbit, not both");
    const std::vector<SceneDesc> frames = args.param_sweep
                                              ? sweep_frames(desc, parse_param_sweep(*args.param_sweep))
                                              : orbit_frames(desc, *args.orbit);
    return render_frames(args, frames, overrides, output, phases.parse);
  }
  const auto build_start = clock::now();
  const Scene scene = build_scene(std::move(desc), overrides);
  phases.build_scene = since(build_start);
  // Joins the image module's load: a render whose image cannot be written is not started.
  if (image_module) image_backend();
  const double load_seconds = since(start);

  RenderOptions options;
  options.threads = args.threads.value_or(0);
  options.progress = args.progress;
  options.planes = planes_written(output);
  apply_tuning(args.tuning, options);
  const RenderResult result = render_view(scene, options);
  const auto write_start = clock::now();
  write_image(output, result.film);
  phases.write = since(write_start);
  phases.image_module_wait = image_backend_wait_seconds();
  phases.image_module_load = image_backend_load_seconds();

  report_warnings(scene, result.stats);
  report_volume_warnings(result.stats);
  if (args.stats)
    fmt::print("{}", stats_json(args, output, scene, result.stats, load_seconds, phases,
                                tuning_json(options, overrides)));
  else fmt::print(stderr, "wrote {} ({}x{}, {:.2f} s)\n", output, scene.desc.render.width,
                  scene.desc.render.height, result.stats.seconds);
  return 0;
}

}  // namespace zs
