// python/compare_binding: zeroset.compare — the runs `zeroset compare` measures (app/compare_run),
// as report.json's figures with each run's per-pixel arrays beside them.
#include <optional>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "app/compare_report.h"
#include "app/compare_run.h"
#include "python/bindings.h"

namespace zs::python {
namespace {

/// A copy of a W×H plane as an H×W array (the comparison's own vectors are small and short-lived).
template <class T>
py::array_t<T> plane(const std::vector<T>& values, int w, int h) {
  py::array_t<T> out({h, w});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict compare_scene(const PyScene& scene, const std::vector<std::string>& strategies,
                       const std::string& reference, std::optional<int> width,
                       std::optional<int> height, std::optional<int> samples,
                       std::optional<int> threads, int repeat, const std::string& sweep,
                       std::optional<std::string> precision, const py::object& tune) {
  check_render_keywords(width, height, samples, threads, precision);
  if (repeat < 1 || repeat > kMaxRepeat)
    fail(SourceLoc{"repeat"}, fmt::format("repeat must be in [1, {}], got {}", kMaxRepeat, repeat));
  CompareArgs args;
  args.scene = scene.source;
  args.strategies = strategies;
  args.reference = reference;
  args.sweep = sweep;
  args.repeat = repeat;
  args.width = width;
  args.height = height;
  args.samples = samples;
  args.threads = threads;
  args.precision = precision;
  args.tuning = tuning_argument(tune);
  check_compare_args(args);  // bad names fail before any render
  CompareOutcome outcome;
  run_interruptible([&](const std::atomic<bool>* cancel) {
    outcome = measure_comparison(args, scene.desc, /*log=*/false, cancel);
  });
  // The figures exactly as report.json has them, then per run its pixels.
  py::dict report = json_value(compare_report_json(outcome.setup, outcome.runs));
  const int w = outcome.setup.width, h = outcome.setup.height;
  py::list runs = report["runs"];
  for (size_t i = 0; i < outcome.runs.size(); ++i) {
    const CompareRun& run = outcome.runs[i];
    if (!run.error.empty()) continue;
    std::vector<uint8_t> agreement(run.metrics.agreement.size());
    for (size_t k = 0; k < agreement.size(); ++k)
      agreement[k] = static_cast<uint8_t>(run.metrics.agreement[k]);
    py::dict arrays = film_arrays(std::make_shared<Film>(std::move(outcome.films[i])));
    py::dict pixels;
    pixels["agreement"] = plane(agreement, w, h);
    pixels["depth_error"] = plane(run.metrics.depth_error, w, h);
    for (const char* name : {"depth", "normal", "evaluations", "steps"})
      pixels[name] = arrays[name];
    runs[i]["pixels"] = pixels;
  }
  py::dict codes;
  codes["both_miss"] = static_cast<int>(PixelAgreement::both_miss);
  codes["both_hit"] = static_cast<int>(PixelAgreement::both_hit);
  codes["false_miss"] = static_cast<int>(PixelAgreement::false_miss);
  codes["false_hit"] = static_cast<int>(PixelAgreement::false_hit);
  codes["tangent"] = static_cast<int>(PixelAgreement::tangent);
  report["agreement_codes"] = codes;
  report["reference_method"] = outcome.setup.reference_method;
  if (outcome.reference.planes() == FilmPlanes::all()) {
    py::dict arrays = film_arrays(std::make_shared<Film>(std::move(outcome.reference)));
    py::dict pixels;
    for (const char* name : {"depth", "normal", "evaluations", "steps"})
      pixels[name] = arrays[name];
    report["reference_pixels"] = pixels;
  }
  return report;
}

}  // namespace

void bind_compare(py::module_& m) {
  m.def("compare", &compare_scene, py::arg("scene"), py::kw_only(), py::arg("strategies"),
        py::arg("reference") = "", py::arg("width") = py::none(), py::arg("height") = py::none(),
        py::arg("samples") = py::none(), py::arg("threads") = py::none(), py::arg("repeat") = 3,
        py::arg("sweep") = "", py::arg("precision") = py::none(), py::arg("tune") = py::none(),
        "The comparison `zeroset compare` makes: report.json's figures as a dict (per run: time, "
        "rays, evaluations, hit mismatches, depth and normal error, PSNR), each run with "
        "`pixels`: agreement (codes in agreement_codes), depth_error, depth, normal, evaluations "
        "and steps as H×W arrays; reference_pixels likewise. reference: \"\" (sturm for "
        "polynomials, else interval), a strategy, "
        "or \"long-double\". GIL released; Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace zs::python
