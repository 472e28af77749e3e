// python/render_binding: zeroset.load → Scene, Scene.render → Result (the film's planes as
// NumPy arrays, the --stats figures as a dict), through app/render_run as `zeroset render`.
#include <chrono>
#include <filesystem>
#include <optional>
#include <system_error>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "app/frames.h"
#include "app/render_run.h"
#include "python/bindings.h"
#include "render/stereo.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "scene/scene_input.h"

namespace zs::python {
namespace {

namespace fs = std::filesystem;

/// The name messages use for a scene given as text.
constexpr const char* text_source = "<string>";

/// A scene file if `input` names an existing file, else TOML text. A one-line input without '='
/// ending in .toml or .jsurf is a path that does not exist: read as one, it gets the file error.
PyScene load_scene(const std::string& input) {
  std::error_code ec;
  const bool file = fs::is_regular_file(input, ec);
  const fs::path p(input);
  const bool path_like = input.find_first_of("\n=") == std::string::npos &&
                         (p.extension() == ".toml" || is_jsurf_path(input));
  if (file || path_like) return {read_any_scene_file(input), input};
  return {parse_scene_text(input, text_source), text_source};
}

/// What Scene.render returns.
struct PyResult {
  py::dict arrays;
  py::object stats;
  std::vector<std::string> warnings;
  int width = 0, height = 0;
};

PyResult render_scene(const PyScene& scene, std::optional<int> width, std::optional<int> height,
                      std::optional<int> samples, std::optional<std::string> strategy,
                      std::optional<int> threads, const std::map<std::string, double>& params,
                      const py::object& tune, std::optional<std::string> precision) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  check_render_keywords(width, height, samples, threads, precision);
  RenderArgs args;
  args.scene = scene.source;
  args.width = width;
  args.height = height;
  args.samples = samples;
  args.strategy = strategy;
  args.threads = threads;
  args.precision = precision;
  args.progress = false;
  args.tuning = tuning_argument(tune);
  SceneDesc desc = scene.desc;
  for (const auto& [name, value] : params)
    if (!set_parameter(desc, name, {value, SourceLoc{"params." + name}}))
      fail(SourceLoc{"params"}, fmt::format("no object of the scene has a parameter '{}'", name));
  const SceneOverrides overrides = render_overrides(args);
  RenderPhases phases;
  std::optional<Scene> built;
  std::shared_ptr<Film> film;
  RenderStats stats;
  RenderOptions options = render_options(args, FilmPlanes::all());
  double load_seconds = 0;
  run_interruptible([&](const std::atomic<bool>* cancel) {
    const auto build_start = clock::now();
    built.emplace(build_scene(std::move(desc), overrides));
    phases.build_scene = std::chrono::duration<double>(clock::now() - build_start).count();
    load_seconds = std::chrono::duration<double>(clock::now() - start).count();
    options.cancel = cancel;
    RenderResult result = render_view(*built, options);
    film = std::make_shared<Film>(std::move(result.film));
    stats = std::move(result.stats);
  });
  PyResult out;
  out.arrays = film_arrays(film);
  out.stats = json_value(render_stats_json(args, "", *built, stats, load_seconds, phases,
                                           tuning_json(options, overrides)));
  out.warnings = render_warnings(*built, stats);
  out.width = film->width();
  out.height = film->height();
  return out;
}

}  // namespace

void bind_render(py::module_& m) {
  py::class_<PyScene>(m, "Scene", "A scene read by zeroset.load, ready to render with overrides.")
      .def_readonly("source", &PyScene::source, "the file's path, or \"<string>\" for TOML text")
      .def_property_readonly("width", [](const PyScene& s) { return s.desc.render.width; })
      .def_property_readonly("height", [](const PyScene& s) { return s.desc.render.height; })
      .def_property_readonly("samples", [](const PyScene& s) { return s.desc.render.samples; })
      .def_property_readonly(
          "params",
          [](const PyScene& s) {
            // Every object's parameters (a catalogue surface's resolved ones, derived included).
            std::map<std::string, double> out;
            for (const ObjectDesc& o : s.desc.objects)
              for (const auto& [name, v] : o.params) out[name] = v.value;
            return out;
          },
          "parameter values by name, over every object")
      .def("render", &render_scene, py::kw_only(), py::arg("width") = py::none(),
           py::arg("height") = py::none(), py::arg("samples") = py::none(),
           py::arg("strategy") = py::none(), py::arg("threads") = py::none(),
           py::arg("params") = std::map<std::string, double>{}, py::arg("tune") = py::none(),
           py::arg("precision") = py::none(),
           "Renders the scene as `zeroset render` does, with every film plane. The GIL is released "
           "meanwhile; Ctrl-C stops the render and raises KeyboardInterrupt.")
      .def("__repr__", [](const PyScene& s) {
        return fmt::format("<zeroset.Scene {} {}x{}, {} object(s)>", s.source, s.desc.render.width,
                           s.desc.render.height, s.desc.objects.size());
      });

  py::class_<PyResult>(m, "Result",
                       "A render: the film's planes as read-only NumPy views (no copy), row y from "
                       "the top, column x from the left, and the --stats figures.")
      .def_property_readonly(
          "rgb", [](const PyResult& r) { return r.arrays["rgb"]; },
          "H×W×3 float32, linear colour as the film holds it (before sRGB)")
      .def_property_readonly(
          "alpha", [](const PyResult& r) { return r.arrays["alpha"]; },
          "H×W float32, the fraction of the pixel's samples that hit")
      .def_property_readonly(
          "depth", [](const PyResult& r) { return r.arrays["depth"]; },
          "H×W float32, distance from the eye (ray t, unit direction); +inf on a miss")
      .def_property_readonly(
          "normal", [](const PyResult& r) { return r.arrays["normal"]; },
          "H×W×3 float32, world shading normal facing the viewer; 0 on a miss")
      .def_property_readonly(
          "evaluations", [](const PyResult& r) { return r.arrays["evaluations"]; },
          "H×W float32, field evaluations (point and gradient) of all the pixel's rays")
      .def_property_readonly(
          "steps", [](const PyResult& r) { return r.arrays["steps"]; },
          "H×W float32, strategy steps of all the pixel's rays")
      .def_property_readonly(
          "unresolved", [](const PyResult& r) { return r.arrays["unresolved"]; },
          "H×W float32, spans left undecided (tangent contacts)")
      .def_readonly("stats", &PyResult::stats,
                    "the `zeroset render --stats` JSON object, as a dict")
      .def_readonly("warnings", &PyResult::warnings, "what `zeroset render` prints as warnings")
      .def_readonly("width", &PyResult::width)
      .def_readonly("height", &PyResult::height)
      .def("__repr__", [](const PyResult& r) {
        return fmt::format("<zeroset.Result {}x{}>", r.width, r.height);
      });

  m.def("load", &load_scene, py::arg("path_or_toml"),
        "A scene from a file (TOML or .jsurf) when the argument names one, else from TOML text; "
        "errors carry file:line:col (\"<string>\" for text).");
}

}  // namespace zs::python
