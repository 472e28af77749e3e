#include "app/frames.h"

#include <filesystem>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "math/transform.h"
#include "scene/catalog.h"

namespace zs {

ParamSweep parse_param_sweep(const std::string& text) {
  const SourceLoc where{"--param"};
  ParamSweep sweep;
  const size_t eq = text.find('=');
  const size_t c1 = text.find(':', eq == std::string::npos ? 0 : eq);
  const size_t c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (eq == std::string::npos || eq == 0 || c1 == std::string::npos || c2 == std::string::npos)
    fail(where, fmt::format("expected NAME=FROM:TO:COUNT, e.g. a=0:1:30, got '{}'", text));
  sweep.name = text.substr(0, eq);
  try {
    size_t used = 0;
    const std::string from = text.substr(eq + 1, c1 - eq - 1), to = text.substr(c1 + 1, c2 - c1 - 1),
                      count = text.substr(c2 + 1);
    sweep.from = std::stod(from, &used);
    if (used != from.size()) throw std::invalid_argument(from);
    sweep.to = std::stod(to, &used);
    if (used != to.size()) throw std::invalid_argument(to);
    sweep.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument(count);
  } catch (const std::exception&) {
    fail(where, fmt::format("expected numbers in NAME=FROM:TO:COUNT, got '{}'", text));
  }
  if (sweep.count < 1 || sweep.count > 100000)
    fail(where, fmt::format("the frame count must be between 1 and 100000, got {}", sweep.count));
  return sweep;
}

bool set_parameter(SceneDesc& scene, const std::string& name, const Located<double>& value) {
  bool used = false;
  for (ObjectDesc& o : scene.objects) {
    if (!o.surface.empty()) {
      // Catalogue surfaces: re-resolve from the entry, so derived values follow the new value and
      // the entry's range applies.
      const CatalogEntry entry = load_catalog_entry(o.surface, o.loc);
      if (!entry.params.count(name)) continue;
      std::map<std::string, Located<double>> overrides;
      for (const auto& [param, v] : o.params)
        if (entry.params.count(param)) overrides[param] = v;
      overrides[name] = value;
      o.params = resolve_located_params(entry, overrides);
      used = true;
    } else if (o.params.count(name)) {
      o.params[name] = value;
      used = true;
    }
  }
  return used;
}

std::vector<SceneDesc> sweep_frames(const SceneDesc& scene, const ParamSweep& sweep) {
  std::vector<SceneDesc> frames;
  bool used = false;
  for (int k = 0; k < sweep.count; ++k) {
    const double value = sweep.count == 1 ? sweep.from
                                          : sweep.from + (sweep.to - sweep.from) * k / (sweep.count - 1);
    SceneDesc frame = scene;
    used = set_parameter(frame, sweep.name, {value, SourceLoc{"--param"}}) || used;
    frames.push_back(std::move(frame));
  }
  if (!used)
    fail(SourceLoc{"--param"}, fmt::format("no object of the scene has a parameter '{}'", sweep.name));
  return frames;
}

std::vector<SceneDesc> orbit_frames(const SceneDesc& scene, int count) {
  std::vector<SceneDesc> frames;
  const CameraDesc& camera = scene.camera;
  for (int k = 0; k < count; ++k) {
    SceneDesc frame = scene;
    const glm::dmat4 turn = translation(camera.target) *
                            rotation(camera.up, 360.0 * k / count) * translation(-camera.target);
    frame.camera.eye = glm::dvec3(turn * glm::dvec4(camera.eye, 1.0));
    frames.push_back(std::move(frame));
  }
  return frames;
}

std::string frame_path(const std::string& output, int frame) {
  const std::filesystem::path p(output);
  return (p.parent_path() / fmt::format("{}_{:04d}{}", p.stem().string(), frame + 1,
                                        p.extension().string()))
      .string();
}

}  // namespace zs
