// python/bindings: the pieces of the Python module `zeroset` (docs/python.md), the top layer on
// every module: each file binds one part and module.cpp puts them together.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "app/tuning.h"
#include "image/film.h"
#include "scene/scene_desc.h"

namespace zs::python {

namespace py = pybind11;

/// A scene read by zeroset.load: its description and the name its messages use (the file's
/// path, or "<string>" for TOML text).
struct PyScene {
  SceneDesc desc;
  std::string source;
};

/// The tuning switches of a `tune` argument (None, "key=value,…" as --tune, or a dict), laid
/// over the ZS_* environment variables as the command line does; catalog_dir applies at once.
Tuning tuning_argument(const py::object& tune);

/// The checks main.cpp's flags make (app/commands.h's ranges), as input errors at the keyword:
/// width and height in [1, kMaxImageSide], samples in [1, kMaxSamples], threads in [1,
/// kMaxThreads], precision "float" or "double".
void check_render_keywords(std::optional<int> width, std::optional<int> height,
                           std::optional<int> samples, std::optional<int> threads,
                           const std::optional<std::string>& precision);

/// `json.loads(text)`: the figures the command line prints, as Python objects.
py::object json_value(const std::string& text);

/// NumPy views of a film's planes that keep it alive without a copy: `shape` and `strides` (in
/// bytes) over `data`, a pointer into a plane of `owner`.
py::array film_array(const std::shared_ptr<const Film>& owner, const float* data,
                     std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides);

/// The arrays of a film as a dict: rgb (H×W×3), alpha, depth, normal (H×W×3), evaluations, steps
/// and unresolved (H×W), every one a view of the film's own planes (no copy).
py::dict film_arrays(std::shared_ptr<const Film> film);

/// Runs `work` on a thread of its own with the GIL released. The calling thread checks for
/// signals every 50 ms (PyErr_CheckSignals, with the GIL); on one (Ctrl-C) it sets the flag
/// `work` was given, waits for `work` to return and raises the signal's exception
/// (KeyboardInterrupt). An exception `work` throws is rethrown here.
void run_interruptible(const std::function<void(const std::atomic<bool>*)>& work);

void bind_render(py::module_& m);
void bind_compare(py::module_& m);

}  // namespace zs::python
