// RenderOptions::cancel (zeroset view's superseded frames): a flag that stays false changes no
// byte and no count; a flag already set skips every tile and says so; a flag set from another
// thread mid-render stops it before the last tile.
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr const char* kScene = R"toml(
[render]
width = 48
height = 32
samples = 2
tile_size = 8
[camera]
eye = [1, 2, 5]
[[object]]
equation = "(x^2 + y^2 + z^2 + 1 - 0.09)^2 - 4*(x^2 + z^2)"
bounds = { box = [[-1.5, -0.5, -1.5], [1.5, 0.5, 1.5]] }
)toml";

TEST(Cancel, AFlagThatStaysFalseChangesNothing) {
  const Scene scene = build_scene(parse_scene_text(kScene, "cancel.toml"));
  const std::atomic<bool> never{false};
  const RenderResult plain = render(scene, RenderOptions{.threads = 2});
  const RenderResult watched = render(scene, RenderOptions{.threads = 2, .cancel = &never});
  EXPECT_FALSE(watched.stats.cancelled);
  EXPECT_EQ(watched.stats.primary_rays, 48u * 32u * 2u);
  EXPECT_EQ(watched.stats.primary_rays, plain.stats.primary_rays);
  EXPECT_EQ(watched.stats.eval.evals, plain.stats.eval.evals);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 48; ++x)
      ASSERT_EQ(std::memcmp(&plain.film.rgba(x, y), &watched.film.rgba(x, y), sizeof(float) * 4), 0)
          << x << "," << y;
}

TEST(Cancel, AFlagAlreadySetSkipsEveryTile) {
  const Scene scene = build_scene(parse_scene_text(kScene, "cancel.toml"));
  const std::atomic<bool> now{true};
  const RenderResult r = render(scene, RenderOptions{.threads = 2, .cancel = &now});
  EXPECT_TRUE(r.stats.cancelled);
  EXPECT_EQ(r.stats.primary_rays, 0u);
}

TEST(Cancel, AFlagSetMidRenderStopsBeforeTheLastTile) {
  SceneDesc desc = parse_scene_text(kScene, "cancel.toml");
  desc.render.width = desc.render.height = 1024;  // 4096 tiles of 16 samples a pixel
  desc.render.samples = 16;
  const Scene scene = build_scene(desc);
  std::atomic<bool> flag{false};
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    flag = true;
  });
  const RenderResult r = render(scene, RenderOptions{.threads = 2, .cancel = &flag});
  canceller.join();
  EXPECT_TRUE(r.stats.cancelled);
  EXPECT_LT(r.stats.primary_rays, 1024u * 1024u * 16u);
}

}  // namespace
}  // namespace zs
