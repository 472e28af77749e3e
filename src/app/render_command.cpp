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
#include "app/render_run.h"
#include "core/text.h"
#include "image/image_backend.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "render/stereo.h"
#include "scene/scene.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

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

/// The warnings of render_warnings on stderr.
void report_warnings(const Scene& scene, const RenderStats& stats) {
  for (const std::string& w : render_warnings(scene, stats)) fmt::print(stderr, "warning: {}\n", w);
}

/// The film planes write_image reads for `path`: depth and normal for EXR; for PNG/JPEG none,
/// and the colour as the file's sRGB codes (a fifth of the memory to fault in), unless the
/// views of a stereo pair are combined afterwards, in linear light (render/stereo).
FilmPlanes planes_written(const std::string& path, const SceneDesc& desc) {
  const ImageFormat format = image_format_for(path);
  if (format == ImageFormat::exr) {
    FilmPlanes planes = FilmPlanes::colour_only();
    planes.depth = planes.normal = true;
    return planes;
  }
  return desc.camera.stereo ? FilmPlanes::colour_only() : FilmPlanes::srgb8_only();
}

/// Renders each frame to its numbered file. The first and last frames are built before any is
/// traced, so a bad value fails early; each frame's scene lives only while it renders.
int render_frames(const RenderArgs& args, const std::vector<SceneDesc>& frames,
                  const SceneOverrides& overrides, const std::string& output,
                  double parse_seconds) {
  build_scene(frames.back(), overrides);
  // As in run_render: no frame is traced when the image module is needed and cannot load.
  if (image_format_for(output) != ImageFormat::png) image_backend();
  const RenderOptions options = render_options(args, planes_written(output, frames.front()));
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto start = std::chrono::steady_clock::now();
    RenderPhases phases;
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
    // --stats: one JSON object per frame and line (JSON Lines), numbered from 1 as the files.
    if (args.stats)
      fmt::print("{}", one_line(render_stats_json(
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
  RenderPhases phases;
  phases.process_start = seconds_since_process_start();
  const auto start = clock::now();
  const std::string output = args.output.empty() ? default_output(args.scene) : args.output;
  // Before any work: a render that cannot be saved is not started.
  check_writable(output);
  // PNG is written without OpenImageIO; JPEG and EXR need the image module, which then loads
  // while the scene is built (textures load it when the render opens them). Not before the
  // parse: an exit on a bad scene file would wait for the load to finish.
  const bool image_module = image_format_for(output) != ImageFormat::png;

  const SceneOverrides overrides = render_overrides(args);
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

  const RenderOptions options = render_options(args, planes_written(output, scene.desc));
  const RenderResult result = render_view(scene, options);
  const auto write_start = clock::now();
  write_image(output, result.film);
  phases.write = since(write_start);
  phases.image_module_wait = image_backend_wait_seconds();
  phases.image_module_load = image_backend_load_seconds();

  report_warnings(scene, result.stats);
  if (args.stats)
    fmt::print("{}", render_stats_json(args, output, scene, result.stats, load_seconds, phases,
                                       tuning_json(options, overrides)));
  else fmt::print(stderr, "wrote {} ({}x{}, {:.2f} s)\n", output, scene.desc.render.width,
                  scene.desc.render.height, result.stats.seconds);
  return 0;
}

}  // namespace zs
