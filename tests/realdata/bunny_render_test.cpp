// The Stanford bunny from Debian's libcgal-demo (fetched by scripts/fetch-data) renders: framed
// by its own bounding box, it covers a plausible share of the image, with finite colours and
// unit normals everywhere it is hit, and shadows on itself.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geom/mesh.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

fs::path bunny_path() {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path data = env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data";
  return data / "cgal" / "meshes" / "bunny00.off";
}

TEST(RealData, BunnyRenders) {
  const fs::path bunny = bunny_path();
  if (!fs::exists(bunny)) ZS_SKIP_OR_FAIL(bunny.string() + " is absent: run scripts/fetch-data");
  const TriangleMesh mesh = load_mesh(bunny.string());
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : mesh.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double size = glm::length(hi - lo);
  const glm::dvec3 eye = centre + glm::dvec3(0, 0.2, 1.6) * size;
  const std::string text = fmt::format(R"toml(
[render]
width = 64
height = 64
samples = 1
[camera]
eye = [{}, {}, {}]
target = [{}, {}, {}]
fov = 40
[[object]]
mesh = "{}"
)toml", eye.x, eye.y, eye.z, centre.x, centre.y, centre.z, bunny.string());
  const RenderResult r = render(build_scene(parse_scene_text(text, "bunny.toml")));
  long hits = 0, bad = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const auto& c = r.film.rgba(x, y);
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) ++bad;
      if (!std::isfinite(r.film.depth(x, y))) continue;
      ++hits;
      const auto& n = r.film.normal(x, y);
      if (std::abs(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1) > 1e-3) ++bad;
    }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(hits, 64 * 64 / 10);
  EXPECT_LT(hits, 64 * 64 * 9 / 10);
  EXPECT_GT(r.stats.shadow_rays, 0u);
}

}  // namespace
}  // namespace zs
