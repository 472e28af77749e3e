// zs_bench_traversal: what Embree costs a scene without meshes — the same scene rendered with
// Traversal::automatic (accel/object_list: no device, no BVH, no callback per ray) and with
// Traversal::embree (implicit objects as Embree user geometry), alternately in one process so
// both see the same machine load. Prints, per traversal, the medians over --repeat of the
// pixel loop's CPU and wall seconds and of the setup (scene build, Embree device), the rays
// traced, Mrays/s (rays / wall), and how many pixels of the two images differ.
//
//   zs_bench_traversal [SCENE.toml] [--repeat N] [--threads T] [--size N] [--strategy NAME]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "render/integrator.h"
#include "roots/root_finder.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Runs {
  std::vector<double> cpu, wall, setup;
  uint64_t rays = 0;
  zs::Film film;
};

}  // namespace

int main(int argc, char** argv) {
  std::string path = ZS_SOURCE_DIR "/bench/scenes/kummer.toml", strategy;
  int repeat = 5, threads = 2, size = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--threads") threads = std::atoi(next().c_str());
    else if (a == "--size") size = std::atoi(next().c_str());
    else if (a == "--strategy") strategy = next();
    else path = a;
  }
  zs::SceneOverrides overrides;
  if (size > 0) overrides.width = overrides.height = size;
  if (!strategy.empty()) overrides.strategy = strategy;
  const zs::Scene scene = zs::build_scene(zs::read_scene_file(path), overrides);
  const zs::SceneDesc& desc = scene.desc;
  zs::RenderOptions options;
  options.threads = threads;
  options.planes = zs::FilmPlanes::colour_only();
  Runs runs[2];
  const zs::Traversal traversals[2] = {zs::Traversal::automatic, zs::Traversal::embree};
  for (int r = 0; r < repeat; ++r)
    for (int k = 0; k < 2; ++k) {
      options.traversal = traversals[k];
      zs::RenderResult result = zs::render(scene, options);
      runs[k].cpu.push_back(result.stats.cpu_seconds);
      runs[k].wall.push_back(result.stats.seconds);
      runs[k].setup.push_back(result.stats.setup_seconds);
      runs[k].rays = result.stats.primary_rays + result.stats.shadow_rays + result.stats.reflection_rays;
      runs[k].film = std::move(result.film);
    }
  int differ = 0;
  for (int y = 0; y < runs[0].film.height(); ++y)
    for (int x = 0; x < runs[0].film.width(); ++x)
      if (runs[0].film.rgba(x, y) != runs[1].film.rgba(x, y)) ++differ;
  fmt::print("{} at {}x{}, {} threads, medians of {}\n", path, desc.render.width,
             scene.desc.render.height, threads, repeat);
  fmt::print("{:<10} {:>9} {:>9} {:>10} {:>11} {:>9}\n", "traversal", "cpu s", "wall s",
             "setup ms", "rays", "Mrays/s");
  const char* names[2] = {"direct", "embree"};
  for (int k = 0; k < 2; ++k)
    fmt::print("{:<10} {:>9.4f} {:>9.4f} {:>10.3f} {:>11} {:>9.2f}\n", names[k],
               median(runs[k].cpu), median(runs[k].wall), 1e3 * median(runs[k].setup),
               runs[k].rays, static_cast<double>(runs[k].rays) / median(runs[k].wall) * 1e-6);
  fmt::print("cpu ratio embree/direct {:.3f}; pixels that differ: {}\n",
             median(runs[1].cpu) / median(runs[0].cpu), differ);
  return 0;
}
