// python/module: the Python module `zeroset` (docs/python.md) — its exceptions, the image
// module's place, strategies() and catalogue(); render and compare are bound in their files.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "app/commands.h"
#include "core/error.h"
#include "python/bindings.h"
#include "roots/root_finder.h"
#include "scene/catalog.h"

namespace zs::python {
namespace {

namespace fs = std::filesystem;

/// zeroset.Error and its two kinds, as the command line's exit codes 2 and 1 tell them apart.
/// Leaked on purpose: they live as long as the interpreter, and destroying a Python object
/// after it has finalised crashes.
py::handle error_type, input_error_type, render_error_type;

/// The exception for `e`: InputError (also a ValueError) for bad input, RenderError (also a
/// RuntimeError) otherwise; its text is the command line's report (file:line:col: error: …,
/// with the caret line for an equation), with file, line, column and message as attributes.
void raise_error(const Error& e) {
  const py::handle type = e.kind() == ErrorKind::input ? input_error_type : render_error_type;
  py::object error = type(e.report());
  error.attr("file") = e.loc().file;
  error.attr("line") = e.loc().line;
  error.attr("column") = e.loc().column;
  error.attr("message") = e.message();
  PyErr_SetObject(type.ptr(), error.ptr());
}

void bind_errors(py::module_& m) {
  const py::object type = py::module_::import("builtins").attr("type");
  auto make = [&](const char* name, py::tuple bases, const char* doc) {
    py::dict body;
    body["__module__"] = "zeroset";
    body["__doc__"] = doc;
    py::object t = type(name, bases, body);
    m.attr(name) = t;
    return t.release();
  };
  error_type =
      make("Error", py::make_tuple(py::handle(PyExc_Exception)),
           "A zeroset error; str() is the command line's message (file:line:col: error: …).");
  input_error_type =
      make("InputError", py::make_tuple(error_type, py::handle(PyExc_ValueError)),
           "Bad input (a scene, an equation, an option): the command line's exit code 2.");
  render_error_type =
      make("RenderError", py::make_tuple(error_type, py::handle(PyExc_RuntimeError)),
           "A failure while running (I/O, memory): the command line's exit code 1.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      raise_error(e);
    }
  });
}

/// The executable finds zeroset-oiio.so beside itself; from python, /proc/self/exe is python.
/// Unless ZEROSET_IMAGE_MODULE says otherwise, point it at the module beside this file, the build
/// tree's (this file is in build/<preset>/python/) or the installed one (ZS_INSTALLED_IMAGE_MODULE:
/// lib/zeroset/ relative to the site directory this file is installed in).
void locate_image_module() {
  if (const char* set = std::getenv("ZEROSET_IMAGE_MODULE"); set && *set) return;
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&locate_image_module), &info) || !info.dli_fname) return;
  const fs::path here = fs::path(info.dli_fname).parent_path();
  std::error_code ec;
  for (const fs::path& candidate :
       {here / "zeroset-oiio.so", here.parent_path() / "zeroset-oiio.so",
        here / ZS_INSTALLED_IMAGE_MODULE})
    if (fs::is_regular_file(candidate, ec)) {
      setenv("ZEROSET_IMAGE_MODULE", candidate.c_str(), 0);
      return;
    }
}

py::list strategy_list() {
  py::list out;
  for (const StrategyInfo& s : strategies()) {
    py::list options;
    for (const OptionSpec& o : s.options) {
      py::dict option;
      option["name"] = o.name;
      option["default"] = o.default_value;
      option["min"] = o.min;
      option["max"] = o.max;
      option["integer"] = o.integer;
      // A length's default is a fraction of the object's bounds diagonal.
      option["scale"] = o.scale == OptionScale::bounds ? "bounds" : "absolute";
      option["help"] = o.help;
      options.append(option);
    }
    py::dict d;
    d["name"] = s.name;
    d["summary"] = s.summary;
    d["polynomial_only"] = s.polynomial_only;
    d["max_degree"] = s.max_degree;
    d["options"] = options;
    out.append(d);
  }
  return out;
}

py::list catalogue_list() {
  py::list out;
  for (const std::string& id : catalog_ids()) {
    const CatalogEntry e = load_catalog_entry(id, SourceLoc{"catalogue"});
    py::dict params;
    for (const auto& [name, p] : e.params) {
      py::dict param;
      param["default"] = p.default_value;
      param["min"] = p.min;
      param["max"] = p.max;
      params[py::str(name)] = param;
    }
    py::dict d;
    d["id"] = e.id;
    d["name"] = e.name;
    d["equation"] = e.equation.value;
    d["degree"] = e.degree ? py::object(py::int_(*e.degree)) : py::none();
    d["params"] = params;
    d["clipped"] = e.clipped;
    d["description"] = e.description;
    d["source"] = e.source;
    d["path"] = e.path;
    out.append(d);
  }
  return out;
}

}  // namespace

void check_render_keywords(std::optional<int> width, std::optional<int> height,
                           std::optional<int> samples, std::optional<int> threads,
                           const std::optional<std::string>& precision) {
  const auto check = [](const char* name, std::optional<int> value, int hi) {
    if (value && (*value < 1 || *value > hi))
      fail(SourceLoc{name}, fmt::format("{} must be in [1, {}], got {}", name, hi, *value));
  };
  check("width", width, kMaxImageSide);
  check("height", height, kMaxImageSide);
  check("samples", samples, kMaxSamples);
  check("threads", threads, kMaxThreads);
  if (precision && *precision != "float" && *precision != "double")
    fail(SourceLoc{"precision"}, fmt::format("precision is \"float\" or \"double\", got \"{}\"",
                                             *precision));
}

py::object json_value(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

Tuning tuning_argument(const py::object& tune) {
  std::string flag;
  if (py::isinstance<py::dict>(tune)) {
    for (const auto& [key, value] : tune.cast<py::dict>()) {
      if (!flag.empty()) flag += ',';
      std::string text = py::isinstance<py::bool_>(value) ? (value.cast<bool>() ? "on" : "off")
                                                          : py::str(value).cast<std::string>();
      // --tune separates embree_config's own settings by ':' (its ',' separates the items).
      if (py::str(key).cast<std::string>() == "embree_config")
        for (char& c : text)
          if (c == ',') c = ':';
      flag += py::str(key).cast<std::string>() + "=" + text;
    }
  } else if (!tune.is_none()) {
    flag = tune.cast<std::string>();
  }
  const Tuning tuning = read_tuning(flag);
  apply_process_tuning(tuning);
  return tuning;
}

}  // namespace zs::python

PYBIND11_MODULE(zeroset, m) {
  using namespace zs::python;
  m.doc() =
      "zeroset: ray tracing of implicit surfaces, its renders and strategy comparisons as "
      "NumPy arrays (docs/python.md).";
  m.attr("__version__") = ZS_VERSION;
  bind_errors(m);
  locate_image_module();
  // What the command line does at its start: the catalogue directory from ZS_CATALOG_DIR.
  zs::apply_process_tuning(zs::read_tuning(""));
  m.def("strategies", &strategy_list,
        "Every root-finding strategy, in `zeroset strategies` order: name, summary, "
        "polynomial_only, max_degree and its options (name, default, min, max, integer, scale, "
        "help).");
  m.def("catalogue", &catalogue_list,
        "Every catalogue surface (surfaces/*.toml): id, name, equation, degree (None if not a "
        "polynomial), params (default, min, max), clipped, description, source, path.");
  bind_render(m);
  bind_compare(m);
}
