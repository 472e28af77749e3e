// The same scene gives the same bytes and the same counts for any thread count.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr const char* kScene = R"toml(
[render]
width = 53
height = 37
samples = 4
tile_size = 8
[camera]
eye = [1, 2, 5]
fov = 45
[[light]]
position = [3, 4, 5]
[[light]]
direction = [1, -1, -0.5]
color = [0.4, 0.5, 0.6]
[material.red]
diffuse = [0.8, 0.2, 0.1]
back = "blue"
[material.blue]
diffuse = [0.1, 0.2, 0.8]
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 1 - 0.09)^2 - 4*(x^2 + z^2)"
bounds = { box = [[-1.5, -0.5, -1.5], [1.5, 0.5, 1.5]] }
material = "red"
[[object]]
name = "ball"
equation = "(x - 1)^2 + (y - 0.6)^2 + z^2 - 0.25"
bounds = { box = [[0.4, 0, -0.6], [1.6, 1.2, 0.6]] }
)toml";

TEST(Determinism, OneAndFourThreadsGiveIdenticalBytes) {
  const Scene scene = build_scene(parse_scene_text(kScene, "determinism.toml"));
  const RenderResult one = render(scene, RenderOptions{.threads = 1});
  const RenderResult four = render(scene, RenderOptions{.threads = 4});
  const Film& a = one.film;
  const Film& b = four.film;
  ASSERT_EQ(a.width(), b.width());
  int differing = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      if (std::memcmp(&a.rgba(x, y), &b.rgba(x, y), sizeof(float) * 4) != 0 ||
          std::memcmp(&a.normal(x, y), &b.normal(x, y), sizeof(float) * 3) != 0 ||
          std::bit_cast<uint32_t>(a.depth(x, y)) != std::bit_cast<uint32_t>(b.depth(x, y)))
        ++differing;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(one.stats.eval.evals, four.stats.eval.evals);
  EXPECT_EQ(one.stats.shadow_rays, four.stats.shadow_rays);
  EXPECT_EQ(one.stats.hits, four.stats.hits);
  EXPECT_GT(one.stats.hits, 0u);
  EXPECT_GT(one.stats.misses, 0u);
}

/// Every counter of the render, volumes' included, is the same for any thread count: the
/// workers' sums of integer counts and maxima do not depend on which worker traced which tile,
/// and the step-doubling differences (a floating-point sum) are added in tile order, so their
/// sum has the same bits too. A fog ball over the scene gives every tile volume samples.
TEST(Determinism, EveryCounterIsTheSameForAnyThreadCount) {
  const std::string fog = R"toml(
[[volume]]
density = "3*exp(-2*(x^2 + y^2 + z^2))"
bounds = { sphere = 2 }
step = 0.05
transfer = [{ density = 0, color = [0.2, 0.4, 0.9], opacity = 0 },
            { density = 3, color = [1.0, 0.6, 0.2], opacity = 1.5 }]
)toml";
  // Small tiles, 1200 of them, and each thread count twice: the workers' shares of the tiles
  // vary from run to run, and a sum in the workers' order differs from the tile order's in
  // its last bits only for some shares.
  std::string text = std::string(kScene) + fog;
  text.replace(text.find("tile_size = 8"), 13, "tile_size = 4");
  text.replace(text.find("width = 53"), 10, "width = 160");
  text.replace(text.find("height = 37"), 11, "height = 120");
  text.replace(text.find("samples = 4"), 11, "samples = 1");
  const Scene scene = build_scene(parse_scene_text(text, "determinism.toml"));
  const RenderStats one = render(scene, RenderOptions{.threads = 1}).stats;
  ASSERT_GT(one.volumes.samples, 0u);
  ASSERT_GT(one.volumes.doubling_sum, 0.0);
  for (int threads : {2, 3, 4, 2, 3, 4}) {
    SCOPED_TRACE(threads);
    const RenderStats s = render(scene, RenderOptions{.threads = threads}).stats;
    EXPECT_EQ(s.primary_rays, one.primary_rays);
    EXPECT_EQ(s.shadow_rays, one.shadow_rays);
    EXPECT_EQ(s.reflection_rays, one.reflection_rays);
    EXPECT_EQ(s.hits, one.hits);
    EXPECT_EQ(s.misses, one.misses);
    EXPECT_EQ(s.camera_packets, one.camera_packets);
    EXPECT_EQ(s.shadow_packets, one.shadow_packets);
    EXPECT_EQ(s.singular_normals, one.singular_normals);
    EXPECT_EQ(s.clamped_radiance, one.clamped_radiance);
    ASSERT_EQ(s.per_object.size(), one.per_object.size());
    for (size_t i = 0; i < s.per_object.size(); ++i)
      EXPECT_EQ(to_string(s.per_object[i]), to_string(one.per_object[i])) << i;
    EXPECT_EQ(to_string(s.eval), to_string(one.eval));
    EXPECT_EQ(s.volumes.rays, one.volumes.rays);
    EXPECT_EQ(s.volumes.samples, one.volumes.samples);
    EXPECT_EQ(s.volumes.shadow_samples, one.volumes.shadow_samples);
    EXPECT_EQ(std::bit_cast<uint64_t>(s.volumes.doubling_sum),
              std::bit_cast<uint64_t>(one.volumes.doubling_sum));
    EXPECT_EQ(s.volumes.doubling_max, one.volumes.doubling_max);
  }
}

}  // namespace
}  // namespace zs
