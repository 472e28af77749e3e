// app/view/view_session: the explored scene as TOML, its parameters and ranges, and a request's
// view read and checked from its query parameters.
#include "app/view/view_session.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include "app/reference_strategy.h"
#include "app/view/view_camera.h"
#include "core/error.h"
#include "core/file.h"
#include "core/text.h"
#include "roots/root_finder.h"
#include "scene/catalog.h"
#include "scene/jsurf.h"
#include "scene/scene_edit.h"
#include "scene/scene_file.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// The ranges a slider gets for a parameter the catalogue does not bound: SURFER's [0, 1] for a
/// .jsurf file's, the value ± max(1, |value|) for a scene file's own (widened to hold the value).
ViewParam unbounded_param(const std::string& name, double value, bool jsurf) {
  if (jsurf) return {name, value, std::min(0.0, value), std::max(1.0, value)};
  const double reach = std::max(1.0, std::abs(value));
  return {name, value, value - reach, value + reach};
}

std::vector<ViewParam> scene_params(const SceneDesc& desc, bool jsurf) {
  std::vector<ViewParam> out;
  auto add = [&](ViewParam p) {
    for (const ViewParam& q : out)
      if (q.name == p.name) return;
    out.push_back(std::move(p));
  };
  for (const ObjectDesc& o : desc.objects) {
    if (o.mesh) continue;
    if (!o.surface.empty()) {
      const CatalogEntry entry = load_catalog_entry(o.surface, o.loc);
      for (const auto& [name, p] : entry.params) {
        const auto it = o.params.find(name);
        add({name, it != o.params.end() ? it->second.value : p.default_value, p.min, p.max});
      }
    } else {
      for (const auto& [name, v] : o.params) add(unbounded_param(name, v.value, jsurf));
    }
  }
  return out;
}

double parse_number(const std::string& key, const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw ViewRequestError(fmt::format("'{}' must be a finite number, got '{}'", key, text));
  return value;
}

std::vector<double> parse_numbers(const std::string& key, const std::string& text, size_t count) {
  std::vector<double> out;
  size_t start = 0;
  while (out.size() < count + 1 && start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    out.push_back(parse_number(key, text.substr(start, comma - start)));
    start = comma + 1;
  }
  if (out.size() != count)
    throw ViewRequestError(fmt::format("'{}' takes {} comma-separated numbers, got '{}'", key,
                                       count, text));
  return out;
}

double in_range(const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw ViewRequestError(fmt::format("'{}' must be in [{}, {}], got {}", key, lo, hi, value));
  return value;
}

int whole_in_range(const std::string& key, const std::string& text, int lo, int hi) {
  const double v = in_range(key, parse_number(key, text), lo, hi);
  if (v != std::floor(v)) throw ViewRequestError(fmt::format("'{}' must be a whole number", key));
  return static_cast<int>(v);
}

glm::dvec3 vec3_of(const std::string& key, const std::string& text) {
  const std::vector<double> v = parse_numbers(key, text, 3);
  return {v[0], v[1], v[2]};
}

bool flag_of(const std::string& key, const std::string& text) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw ViewRequestError(fmt::format("'{}' must be 0 or 1, got '{}'", key, text));
}

const ViewParam* find_param(const ViewScene& scene, const std::string& name) {
  for (const ViewParam& p : scene.params)
    if (p.name == name) return &p;
  return nullptr;
}

/// A catalogue id as a scene: one object naming the entry (its camera, material and bounds);
/// with `strategy`, traced by that one.
std::string catalogue_scene_text(const std::string& id, const std::string& strategy = "") {
  std::string text = fmt::format(
      "# The catalogue surface \"{}\" (surfaces/{}.toml), as `zeroset view` saved it.\n", id, id);
  if (!strategy.empty()) text += fmt::format("[render]\nstrategy = \"{}\"\n", strategy);
  return text + fmt::format("[[object]]\nsurface = \"{}\"\n", id);
}

}  // namespace

ViewScene load_view_scene(const std::string& input) {
  ViewScene scene;
  scene.label = input;
  std::error_code ec;
  const bool file = fs::is_regular_file(input, ec);
  const bool looks_like_id = input.find_first_of("/.") == std::string::npos;
  if (!file && looks_like_id) {
    load_catalog_entry(input, SourceLoc{"view"});  // an unknown id: "did you mean"
    scene.path = (fs::current_path() / (input + ".toml")).string();
    scene.stem = input;
    scene.text = catalogue_scene_text(input);
    // A polynomial entry opens with the default exact strategy, sturm, as `zeroset gallery`
    // draws it and the error heat map's reference is; the others keep the scene default
    // (march-bisect), where interval, exact too, is far from live (docs/view.md).
    if (default_reference(parse_scene_text(scene.text, scene.path)) == "sturm")
      scene.text = catalogue_scene_text(input, "sturm");
  } else if (is_jsurf_path(input)) {
    const JsurfScene jsurf = read_jsurf(input);
    for (const JsurfWarning& w : jsurf.warnings) fmt::print(stderr, "{}\n", w.to_string());
    scene.path = input;
    scene.stem = fs::path(input).stem().string();
    scene.text = scene_to_toml(jsurf.scene, input);
  } else {
    scene.path = input;
    scene.stem = fs::path(input).stem().string();
    scene.text = read_file(input);
  }
  scene.desc = parse_scene_text(scene.text, scene.path);
  scene.params = scene_params(scene.desc, is_jsurf_path(input));
  return scene;
}

ViewRequest read_view_request(const ViewScene& scene, const ViewQuery& query) {
  ViewRequest r;
  r.camera = scene.desc.camera;
  r.width = std::min(scene.desc.render.width, 512);
  r.height = std::min(scene.desc.render.height, 512);
  r.shadows = scene.desc.render.shadows;
  std::optional<glm::dvec2> pan;
  std::optional<std::pair<glm::dvec2, glm::dvec2>> turn;
  std::optional<double> zoom;
  for (const auto& [key, value] : query) {
    if (key == "eye") r.camera.eye = vec3_of(key, value);
    else if (key == "target") r.camera.target = vec3_of(key, value);
    else if (key == "up") r.camera.up = vec3_of(key, value);
    else if (key == "turn") {
      const std::vector<double> v = parse_numbers(key, value, 4);
      for (double x : v) in_range(key, x, -100, 100);
      turn = {{v[0], v[1]}, {v[2], v[3]}};
    } else if (key == "pan") {
      const std::vector<double> v = parse_numbers(key, value, 2);
      for (double x : v) in_range(key, x, -100, 100);
      pan = glm::dvec2(v[0], v[1]);
    } else if (key == "zoom") zoom = in_range(key, parse_number(key, value), 0.01, 100);
    else if (key == "width") r.width = whole_in_range(key, value, 1, kMaxViewSide);
    else if (key == "height") r.height = whole_in_range(key, value, 1, kMaxViewSide);
    else if (key == "samples") r.samples = whole_in_range(key, value, 1, kMaxViewSamples);
    else if (key == "shadows") r.shadows = flag_of(key, value);
    else if (key == "coarse") r.coarse = flag_of(key, value);
    else if (key == "strategy") {
      if (!find_strategy(value)) {
        std::vector<std::string> names;
        for (const StrategyInfo& s : strategies()) names.push_back(s.name);
        throw ViewRequestError(fmt::format("unknown strategy '{}'{}", value, did_you_mean(value, names)));
      }
      r.strategy = value;
    } else if (key == "heat") {
      if (value == "none") r.heat = Heat::none;
      else if (value == "evals") r.heat = Heat::evals;
      else if (value == "error") r.heat = Heat::error;
      else throw ViewRequestError(fmt::format("'heat' must be none, evals or error, got '{}'", value));
    } else if (key.rfind("p.", 0) == 0) {
      const std::string name = key.substr(2);
      const ViewParam* p = find_param(scene, name);
      if (!p) throw ViewRequestError(fmt::format("the scene has no parameter '{}'", name));
      r.params[name] = in_range(key, parse_number(key, value), p->min, p->max);
    } else if (key != "token") {
      throw ViewRequestError(fmt::format("unknown request parameter '{}'", key));
    }
  }
  if (r.width * static_cast<long>(r.height) > 4096L * 4096L)
    throw ViewRequestError("the frame has too many pixels");
  // The gestures apply to the camera given, in this order: a turn, a pan, a zoom.
  if (std::string why = camera_problem(r.camera); !why.empty()) throw ViewRequestError(why);
  if (turn) r.camera = turned(r.camera, turn->first, turn->second);
  if (pan) r.camera = panned(r.camera, *pan);
  if (zoom) r.camera = zoomed(r.camera, *zoom);
  if (std::string why = camera_problem(r.camera); !why.empty()) throw ViewRequestError(why);
  return r;
}

SceneDesc request_scene(const ViewScene& scene, const ViewRequest& request) {
  SceneDesc desc = scene.desc;
  desc.camera = request.camera;
  desc.render.width = request.width;
  desc.render.height = request.height;
  desc.render.samples = request.samples;
  desc.render.shadows = request.shadows;
  for (ObjectDesc& o : desc.objects) {
    if (o.mesh) continue;
    if (!o.surface.empty()) {
      const CatalogEntry entry = load_catalog_entry(o.surface, o.loc);
      std::map<std::string, Located<double>> overrides;
      for (const auto& [name, v] : o.params)
        if (entry.params.count(name)) overrides[name] = v;
      for (const auto& [name, v] : request.params)
        if (entry.params.count(name)) overrides[name] = {v, SourceLoc{"p." + name}};
      try {
        o.params = resolve_located_params(entry, overrides);
      } catch (const Error& e) {
        throw ViewRequestError(e.message());
      }
    } else {
      for (const auto& [name, v] : request.params)
        if (o.params.count(name)) o.params[name] = {v, SourceLoc{"p." + name}};
    }
  }
  return desc;
}

std::string saved_scene_text(const ViewScene& scene, const ViewRequest& request) {
  SceneEdit edit;
  edit.camera = request.camera;
  edit.width = request.width;
  edit.height = request.height;
  edit.samples = request.samples;
  edit.shadows = request.shadows;
  edit.strategy = request.strategy;
  for (size_t i = 0; i < scene.desc.objects.size(); ++i) {
    const ObjectDesc& o = scene.desc.objects[i];
    if (o.mesh) continue;
    std::optional<CatalogEntry> entry;
    if (!o.surface.empty()) entry = load_catalog_entry(o.surface, o.loc);
    for (const auto& [name, v] : request.params)
      if (entry ? entry->params.count(name) > 0 : o.params.count(name) > 0)
        edit.params[i][name] = v;
  }
  return edit_scene_text(scene.text, scene.path, edit);
}

std::string scene_json(const ViewScene& scene) {
  using nlohmann::json;
  json params = json::array();
  for (const ViewParam& p : scene.params)
    params.push_back({{"name", p.name}, {"value", p.value}, {"min", p.min}, {"max", p.max}});
  json list = json::array();
  for (const StrategyInfo& s : strategies())
    list.push_back({{"name", s.name}, {"summary", s.summary}, {"polynomial_only", s.polynomial_only}});
  const CameraDesc& c = scene.desc.camera;
  std::string strategy = scene.desc.render.strategy.name.value;
  for (const ObjectDesc& o : scene.desc.objects)
    if (!o.mesh && o.strategy) {
      strategy = o.strategy->name.value;
      break;
    }
  const json out = {
      {"label", scene.label},
      {"params", params},
      {"strategies", list},
      {"strategy", strategy},
      {"catalogue", catalog_ids()},
      {"camera", {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
                  {"target", {c.target.x, c.target.y, c.target.z}},
                  {"up", {c.up.x, c.up.y, c.up.z}}}},
      {"width", scene.desc.render.width},
      {"height", scene.desc.render.height},
      {"samples", scene.desc.render.samples},
      {"shadows", scene.desc.render.shadows},
  };
  return out.dump();
}

}  // namespace zs
