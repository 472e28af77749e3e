// The Stanford bunny from Debian's libcgal-demo (fetched by scripts/fetch-data) renders: framed
// by its own bounding box, with finite colours and unit normals everywhere it is hit, and
// shadows on itself; and it is the bunny where it should be, the right way up: every pixel's
// hit and depth are those of a brute-force intersection of the pixel's ray (docs/architecture.md
// §4, written out) with the file's triangles in double (Möller–Trumbore), no Embree.
#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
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

  // The same pixels by brute force. Each triangle goes to the pixels its projection's box
  // (widened by a pixel) covers, then each pixel's ray is tested against its triangles.
  const glm::dvec3 w = glm::normalize(eye - centre), u = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), w));
  const glm::dvec3 v = glm::cross(w, u);
  const double t = std::tan(20 * M_PI / 180);
  auto pixel_of = [&](const glm::dvec3& p) {
    const glm::dvec3 q = p - eye;
    const double z = -glm::dot(q, w);
    return glm::dvec2((glm::dot(q, u) / z / t + 1) * 32, (1 - glm::dot(q, v) / z / t) * 32);
  };
  std::vector<std::vector<uint32_t>> bins(64 * 64);
  for (uint32_t k = 0; k < mesh.triangle_count(); ++k) {
    glm::dvec2 first(1e9), last(-1e9);  // the projection's box
    for (int c = 0; c < 3; ++c) {
      const glm::dvec2 q = pixel_of(glm::dvec3(mesh.positions[mesh.indices[3 * k + c]]));
      first = glm::min(first, q);
      last = glm::max(last, q);
    }
    for (int y = std::max(0, static_cast<int>(first.y) - 1); y <= std::min(63, static_cast<int>(last.y) + 1); ++y)
      for (int x = std::max(0, static_cast<int>(first.x) - 1); x <= std::min(63, static_cast<int>(last.x) + 1); ++x)
        bins[y * 64 + x].push_back(k);
  }
  auto nearest = [&](int x, int y) {
    const double fx = (2 * (x + 0.5) / 64 - 1) * t, fy = (1 - 2 * (y + 0.5) / 64) * t;
    const glm::dvec3 d = glm::normalize(fx * u + fy * v - w);
    double best = INFINITY, closest_edge = INFINITY;
    for (uint32_t k : bins[y * 64 + x]) {
      const glm::dvec3 a(mesh.positions[mesh.indices[3 * k]]), b(mesh.positions[mesh.indices[3 * k + 1]]),
          c(mesh.positions[mesh.indices[3 * k + 2]]);
      const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
      const double det = glm::dot(e1, pv);
      if (std::abs(det) < 1e-300) continue;
      const glm::dvec3 tv = eye - a, qv = glm::cross(tv, e1);
      const double bu = glm::dot(tv, pv) / det, bv = glm::dot(d, qv) / det, tt = glm::dot(e2, qv) / det;
      if (bu < 0 || bv < 0 || bu + bv > 1 || tt <= 0 || tt >= best) continue;
      best = tt;
      closest_edge = std::min({bu, bv, 1 - bu - bv});
    }
    return std::pair{best, closest_edge};
  };
  int mismatches = 0, depth_errors = 0, compared = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const auto [depth, edge] = nearest(x, y);
      const bool hit = std::isfinite(depth), rendered = std::isfinite(r.film.depth(x, y));
      if (hit != rendered) {
        // A ray through a gap between triangles that share no vertex, or along an edge, may go
        // either way in float: allow those that pass within 1e-3 of an edge in barycentrics.
        if (!(hit && edge < 1e-3)) ++mismatches;
        continue;
      }
      if (!hit) continue;
      ++compared;
      if (std::abs(r.film.depth(x, y) - depth) > 1e-4 * size) ++depth_errors;
    }
  EXPECT_GT(compared, 64 * 64 / 10);
  EXPECT_LE(mismatches, 2) << "pixels where Embree and the brute force disagree on a hit";
  EXPECT_EQ(depth_errors, 0);
  // Right way up: the image's top-most hit row is where the mesh's highest vertex (an ear's
  // tip, in plain view from the front and above) projects.
  glm::dvec3 top(0, -INFINITY, 0);
  for (const auto& p : mesh.positions)
    if (p.y > top.y) top = glm::dvec3(p);
  int first_row = 64;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (std::isfinite(r.film.depth(x, y))) first_row = std::min(first_row, y);
  EXPECT_NEAR(first_row, pixel_of(top).y, 1.5);
  EXPECT_LT(first_row, 32);
}

}  // namespace
}  // namespace zs
