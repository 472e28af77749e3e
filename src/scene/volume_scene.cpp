#include "scene/volume_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "core/text.h"
#include "scene/object_reader.h"
#include "scene/transform_reader.h"

// As the other readers: read every known key (type and range errors at the value), reject
// unknown keys, then check the combinations.

namespace zs {
namespace {

/// Steps finer than this fraction of the diagonal would take millions of samples per ray.
constexpr double min_step_fraction = 1e-5;

TransferPointDesc read_transfer_point(const TomlDocument& doc, const toml::node& node) {
  TableReader reader(doc, read_table(doc, node, "each transfer point"), "a transfer point");
  TransferPointDesc point;
  point.loc = reader.loc();
  const auto density = reader.number("density");
  const auto opacity = reader.number("opacity");
  const auto color = reader.vec3("color");
  reader.reject_unknown();
  if (!density) fail(point.loc, "a transfer point needs density = <number>");
  if (!opacity)
    fail(point.loc, "a transfer point needs opacity = <number> (extinction per unit length, ≥ 0)");
  if (opacity->value < 0)
    fail(opacity->loc, fmt::format("opacity must not be negative, got {}", opacity->value));
  point.density = density->value;
  point.opacity = opacity->value;
  if (color) {
    for (int i = 0; i < 3; ++i)
      if (color->value[i] < 0 || color->value[i] > kMaxSceneQuantity)
        fail(color->component_locs[static_cast<size_t>(i)],
             color->value[i] < 0
                 ? fmt::format("color components must not be negative, got {}", color->value[i])
                 : fmt::format("color components must be at most {:.0e}, got {}",
                               kMaxSceneQuantity, color->value[i]));
    point.color = color->value;
  }
  return point;
}

std::vector<TransferPointDesc> read_transfer(const TomlDocument& doc, const toml::node& node) {
  const auto* array = node.as_array();
  if (array == nullptr || array->empty())
    fail(doc.loc(node), "transfer must be a non-empty array of points "
                        "[{ density = d, color = [r, g, b], opacity = μ }, …]");
  std::vector<TransferPointDesc> points;
  for (const toml::node& element : *array) {
    points.push_back(read_transfer_point(doc, element));
    if (points.size() > 1 && !(points.back().density > points[points.size() - 2].density))
      fail(points.back().loc,
           fmt::format("transfer densities must increase: {} follows {}", points.back().density,
                       points[points.size() - 2].density));
  }
  return points;
}

Bounds to_bounds(const BoundsDesc& d) {
  return d.kind == BoundsDesc::Kind::sphere ? Bounds::sphere(d.radius) : Bounds::box(d.lo, d.hi);
}

}  // namespace

double default_volume_step(const BoundsDesc& bounds, const glm::dmat4& world_from_object) {
  const Bounds b = to_bounds(bounds);
  return glm::length(glm::dmat3(world_from_object) * (b.hi - b.lo)) / 256;
}

VolumeDesc read_volume(const TomlDocument& doc, const toml::table& table, size_t index) {
  TableReader reader(doc, table, "[[volume]]");
  VolumeDesc volume;
  volume.loc = reader.loc();
  const auto name = reader.string("name");
  volume.name = name ? name->value : fmt::format("volume {}", index + 1);
  const std::string display = name ? fmt::format("volume '{}'", name->value) : volume.name;

  const toml::node* density = reader.get("density");
  if (density != nullptr) {
    volume.density.value = read_string(doc, *density, "'density'").value;
    volume.density.loc = doc.string_contents_loc(*density);
  }
  if (auto grid = reader.string("grid")) {
    grid->value = scene_relative_file(*grid, doc.path());
    volume.grid = *grid;
  }
  if (const toml::table* params = reader.table("params")) {
    for (const auto& [key, value] : entries_in_file_order(doc, *params))
      volume.params[std::string(key->str())] =
          read_number(doc, *value, fmt::format("parameter '{}'", key->str()));
  }
  if (const toml::node* bounds = reader.get("bounds")) volume.bounds = read_bounds(doc, *bounds);
  const toml::node* transfer = reader.get("transfer");
  if (transfer != nullptr) volume.transfer = read_transfer(doc, *transfer);
  volume.step = reader.number("step");
  if (const toml::node* jitter = reader.get("jitter")) {
    if (!jitter->is_boolean())
      fail(doc.loc(*jitter), fmt::format("expected true or false for 'jitter', got {}", type_name(*jitter)));
    volume.jitter = jitter->as_boolean()->get();
  }
  if (auto shading = reader.string("shading")) {
    if (shading->value != "emission" && shading->value != "lit")
      fail(shading->loc, fmt::format("unknown shading '{}'{}: use \"emission\" or \"lit\"",
                                     shading->value,
                                     did_you_mean(shading->value, {"emission", "lit"})));
    volume.lit = shading->value == "lit";
  }
  if (const toml::node* transform = reader.get("transform"))
    volume.world_from_object = read_transform(doc, *transform);
  reader.reject_unknown();

  if (density != nullptr && volume.grid)
    fail(reader.key_loc("grid"),
         fmt::format("{} has both a density expression and a grid: give one of them", display));
  if (density == nullptr && !volume.grid)
    fail(volume.loc, fmt::format("{} needs density = \"<expression of x, y, z>\" or grid = "
                                 "\"file.inr\"",
                                 display));
  if (volume.grid && !volume.params.empty())
    fail(reader.key_loc("params"),
         fmt::format("{} is a grid; 'params' applies to density expressions only", display));
  if (volume.bounds.kind == BoundsDesc::Kind::none)
    fail(volume.loc, fmt::format("{} has no bounds: add bounds = {{ box = [[-2,-2,-2],[2,2,2]] }} "
                                 "or {{ sphere = 2 }}",
                                 display));
  if (volume.grid && volume.bounds.kind != BoundsDesc::Kind::box)
    fail(volume.bounds.loc,
         fmt::format("{} is a grid: its bounds must be a box (the grid is stretched over it)",
                     display));
  if (transfer == nullptr)
    fail(volume.loc, fmt::format("{} has no transfer function: add transfer = [{{ density = 0, "
                                 "opacity = 0 }}, {{ density = 1, color = [1, 1, 1], opacity = 2 "
                                 "}}]",
                                 display));
  if (volume.step) {
    const double diagonal = default_volume_step(volume.bounds, volume.world_from_object) * 256;
    if (!(volume.step->value > 0))
      fail(volume.step->loc, fmt::format("step must be positive, got {}", volume.step->value));
    if (volume.step->value < diagonal * min_step_fraction)
      fail(volume.step->loc,
           fmt::format("step {} is below {:.3g} (bounds diagonal × {}): that is more than {} "
                       "samples per ray",
                       volume.step->value, diagonal * min_step_fraction, min_step_fraction,
                       1 / min_step_fraction));
  }
  return volume;
}

std::vector<Volume> build_volumes(const std::vector<VolumeDesc>& descs,
                                  std::vector<std::string>& warnings) {
  std::vector<Volume> volumes;
  std::map<std::string, std::shared_ptr<const VoxelGrid>> grids;
  for (const VolumeDesc& d : descs) {
    std::vector<TransferPoint> points;
    for (const TransferPointDesc& p : d.transfer) points.push_back({p.density, p.color, p.opacity});
    const Bounds bounds = to_bounds(d.bounds);
    const double step =
        d.step ? d.step->value : default_volume_step(d.bounds, d.world_from_object);
    if (d.grid) {
      auto& grid = grids[d.grid->value];
      if (!grid) grid = std::make_shared<const VoxelGrid>(read_inr(d.grid->value));
      // The grid fills the box; say so when that changes its proportions by more than 1%.
      const glm::dvec3 physical =
          glm::dvec3(grid->nx, grid->ny, grid->nz) * grid->spacing;
      const glm::dvec3 box = bounds.hi - bounds.lo;
      const glm::dvec3 ratio = box / physical;
      const double spread = std::max({ratio.x, ratio.y, ratio.z}) / std::min({ratio.x, ratio.y, ratio.z});
      if (spread > 1.01)
        warnings.push_back(fmt::format(
            "volume '{}': the grid's voxels span {:.4g} × {:.4g} × {:.4g}; its box {:.4g} × {:.4g} "
            "× {:.4g} stretches it unevenly (by {:.3g}×)",
            d.name, physical.x, physical.y, physical.z, box.x, box.y, box.z, spread));
      volumes.emplace_back(d.name, grid, bounds, TransferFunction(points), step,
                           d.world_from_object);
      volumes.back().lit = d.lit;
      volumes.back().jitter = d.jitter;
      continue;
    }
    expr::Params params;
    for (const auto& [name, value] : d.params) params[name] = value.value;
    volumes.emplace_back(d.name, expr::compile(d.density.value, d.density.loc, params), bounds,
                         TransferFunction(points), step, d.world_from_object);
    volumes.back().lit = d.lit;
    volumes.back().jitter = d.jitter;
  }
  return volumes;
}

}  // namespace zs
