// Camera rays through the coherent restriction (render/coherent_camera) against the same render
// with one Jet restriction per ray (RenderOptions::coherent false): the same hits, depths within the strategy's
// tolerance, and the restriction really taken (no Jet evaluation for primary rays).
#include <cmath>

#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr const char* kScene = R"toml(
[render]
width = 96
height = 80
samples = 2
strategy = "sturm"
[camera]
eye = [3.2, 2.6, 4.3]
fov = 40
[[light]]
position = [6, 8, 7]
[[object]]
name = "kummer"
surface = "kummer"
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.3)^2 - 2.8*(x^2 + z^2)"
bounds = { box = [[-1.3, -0.3, -1.3], [1.3, 0.3, 1.3]] }
transform = [{ rotate = { axis = [1, 0, 0], angle = 30 } }, { scale = [1.1, 0.9, 1] }, { translate = [0.4, -0.5, 0.2] }]
)toml";

RenderResult render_with(bool coherent) {
  const Scene scene = build_scene(parse_scene_text(kScene, "coherent.toml"));
  return render(scene, RenderOptions{.threads = 2, .coherent = coherent});
}

TEST(CoherentRender, SameHitsAsOneJetPerRay) {
  const RenderResult coherent = render_with(true);
  const RenderResult jets = render_with(false);
  const Film& a = coherent.film;
  const Film& b = jets.film;
  int hit_mismatch = 0, hits = 0;
  double worst_depth = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (a.rgba(x, y)[3] != b.rgba(x, y)[3]) ++hit_mismatch;
      if (std::isfinite(a.depth(x, y)) && std::isfinite(b.depth(x, y))) {
        ++hits;
        worst_depth = std::max(worst_depth, static_cast<double>(std::abs(a.depth(x, y) - b.depth(x, y))));
      }
    }
  EXPECT_EQ(hit_mismatch, 0);
  EXPECT_GT(hits, 1000);
  EXPECT_LE(worst_depth, 1e-5);
  EXPECT_EQ(coherent.stats.hits, jets.stats.hits);
  EXPECT_EQ(coherent.stats.shadow_rays, jets.stats.shadow_rays);
  // Primary rays took the coherent restriction: far fewer Jet evaluations.
  EXPECT_GT(coherent.stats.eval.coherent, 0u);
  EXPECT_EQ(jets.stats.eval.coherent, 0u);
  EXPECT_LT(coherent.stats.eval.evals, jets.stats.eval.evals);
}

}  // namespace
}  // namespace zs
