// app/info_command: `zeroset info` (what a scene holds, object by object) and `zeroset
// strategies` (the registry as a table).
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.h"
#include "scene/scene.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

std::string counted(size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

/// "4 objects: 2 implicit, 2 meshes" (every [[object]], whatever it is), then the volumes.
std::string scene_contents(const Scene& scene) {
  const size_t implicit = scene.objects.size(), meshes = scene.meshes.size();
  std::string out = counted(implicit + meshes, "object", "objects");
  std::vector<std::string> kinds;
  if (implicit > 0) kinds.push_back(counted(implicit, "implicit", "implicit"));
  if (meshes > 0) kinds.push_back(counted(meshes, "mesh", "meshes"));
  for (size_t i = 0; i < kinds.size(); ++i) out += (i == 0 ? ": " : ", ") + kinds[i];
  if (!scene.volumes.empty()) out += ", " + counted(scene.volumes.size(), "volume", "volumes");
  return out;
}

}  // namespace

int run_info(const InfoArgs& args) {
  const Scene scene = build_scene(read_any_scene_file(args.scene));
  const RenderDesc& r = scene.desc.render;
  fmt::print("scene {}: {}x{}, {} per pixel, {}, {}\n", args.scene, r.width, r.height,
             counted(r.samples, "sample", "samples"),
             counted(scene.lights.size(), "light", "lights"), scene_contents(scene));
  for (const auto& object : scene.objects) {
    const expr::Tape& f = object->field();
    fmt::print("\nobject '{}'\n", object->name());
    fmt::print("  equation:   {} = 0\n", f.to_string());
    if (f.is_polynomial()) fmt::print("  polynomial: yes, degree {}\n", f.degree());
    else fmt::print("  polynomial: no\n");
    fmt::print("  tape:       {} instructions\n", f.size());
    fmt::print("  bounds:     {}\n", object->bounds().to_string());
    fmt::print("  strategy:   {}\n", object->strategy_label());
    if (const BrickGrid* b = object->bricks())
      fmt::print("  bricks:     {} of {}³ may hold the surface (interval culling)\n",
                 b->occupied_count(), b->resolution());
    fmt::print("  materials:  {} outside, {} inside\n",
               scene.materials[object->front_material].name,
               scene.materials[object->back_material].name);
  }
  for (const auto& m : scene.meshes) {
    const MeshLoadStats& st = m.mesh->stats;
    fmt::print("\nmesh '{}'\n", m.name);
    fmt::print("  triangles:  {} ({} vertices; {} polygons read, {} degenerate dropped)\n",
               st.triangles, m.mesh->vertex_count(), st.loaded_polygons, st.degenerate_dropped);
    fmt::print("  normals:    {}, {} shading\n", st.normals_generated ? "generated (angle-weighted)" : "from the file",
               m.flat ? "flat" : "smooth");
    fmt::print("  uvs:        {}\n", m.mesh->uvs.empty() ? "none" : "yes");
    fmt::print("  materials:  {} front, {} back\n", scene.materials[m.front_material].name,
               scene.materials[m.back_material].name);
  }
  for (const Volume& v : scene.volumes) {
    fmt::print("\nvolume '{}'\n", v.name());
    if (const VoxelGrid* g = v.grid())
      fmt::print("  grid:       {} × {} × {} voxels of {} × {} × {}\n", g->nx, g->ny, g->nz,
                 g->spacing.x, g->spacing.y, g->spacing.z);
    else
      fmt::print("  density:    {}\n", v.expression().to_string());
    fmt::print("  bounds:     {}\n", v.bounds().to_string());
    fmt::print("  step:       {:.6g} ({}), {} transfer points, max opacity {:g}\n", v.step(),
               v.lit ? "lit" : "emission", v.transfer().points().size(), v.transfer().max_opacity());
  }
  if (const auto& s = scene.desc.camera.stereo)
    fmt::print("\nstereo: separation {:g}, convergence {:g}, {}\n", s->separation, s->convergence,
               s->anaglyph ? "red-cyan anaglyph" : "side-by-side pair");
  return 0;
}

int run_strategies() {
  fmt::print("| strategy | serves | what | options (default) |\n|---|---|---|---|\n");
  for (const StrategyInfo& info : strategies()) {
    std::string serves = info.polynomial_only ? "polynomials" : "any f";
    if (info.max_degree > 0) serves += fmt::format(" of degree ≤ {}", info.max_degree);
    std::string options;
    for (const OptionSpec& o : info.options) {
      if (!options.empty()) options += "; ";
      options += fmt::format("`{}` ({}{}): {}", o.name, fmt::format("{:g}", o.default_value),
                             o.scale == OptionScale::bounds ? " × bounds diagonal" : "", o.help);
    }
    fmt::print("| `{}` | {} | {} | {} |\n", info.name, serves, info.summary, options);
  }
  return 0;
}

}  // namespace zs
