// app/render_run: one render as `zeroset render` runs it — its scene overrides and options from
// RenderArgs, and what it reports (the --stats JSON, the warnings) — shared by the render
// command and the Python module (src/python/), so both give the same figures.
#pragma once

#include <string>
#include <vector>

#include "app/commands.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace zs {

/// Where a render's wall time went before and after the pixel loop (--stats "phases").
struct RenderPhases {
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

/// The scene overrides of `args`: size, samples, strategy, precision and the bricks switch.
SceneOverrides render_overrides(const RenderArgs& args);

/// The render options of `args` for a film of `planes`: threads, progress and the switches.
RenderOptions render_options(const RenderArgs& args, const FilmPlanes& planes);

/// The --stats JSON object of one render (several lines, indented). `tuning`: tuning_json's
/// object, the switches the render ran with; `frame`: "" or the "frame" entries of a sequence.
std::string render_stats_json(const RenderArgs& args, const std::string& output, const Scene& scene,
                              const RenderStats& stats, double load_seconds,
                              const RenderPhases& phases, const std::string& tuning,
                              const std::string& frame = "");

/// What may have cost accuracy, one line each without the "warning: " prefix: the scene's own
/// warnings, clamped colours, per object non-finite values, exhausted budgets, the strategy's
/// checks and unresolved spans, and non-finite volume densities.
std::vector<std::string> render_warnings(const Scene& scene, const RenderStats& stats);

}  // namespace zs
