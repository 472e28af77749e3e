// Every catalog entry renders: a 32×32 image through its own recommended camera (the scene file
// names only the surface) has no NaN or infinite pixel, shows the surface on a plausible part of
// the frame, and shows it where it is — checked on each pixel's ray, written out from
// docs/architecture.md §4, by sampling the entry's own field between the bounds' entry and exit
// (clipped here too): a hit pixel's depth brackets a sign change of f (or a double root) to
// 1e-4 of the bounds' size with none before it, and a miss pixel's ray has no sign change in 600 samples, except
// where the field only just crosses zero (a double crossing closer than a march step: the
// strategies' documented blind spot). Polynomials use Sturm sequences (fast and exact at any
// degree here), the other fields march with bisection. One test walks the whole catalog (each entry traced by its id):
// the renders take milliseconds, but every process of this binary pays ~0.4 s to start, which
// one ctest process per entry would multiply by the size of the catalog.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "render/integrator.h"
#include "scene/catalog.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr int kSize = 32;

/// [t_in, t_out] of o + t·d (t ≥ 0) inside the bounds, clipped here rather than by geom/bounds.
std::optional<std::pair<double, double>> inside_bounds(const Bounds& b, const glm::dvec3& o, const glm::dvec3& d) {
  double t0 = 0, t1 = 1e300;
  if (b.kind == Bounds::Kind::sphere) {
    const double p = glm::dot(o, d), disc = p * p - (glm::dot(o, o) - b.radius * b.radius);
    if (disc <= 0) return std::nullopt;
    t0 = std::max(t0, -p - std::sqrt(disc));
    t1 = -p + std::sqrt(disc);
  } else {
    for (int a = 0; a < 3; ++a) {
      double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
  }
  if (!(t0 < t1)) return std::nullopt;
  return std::pair{t0, t1};
}

/// Hit pixels bracket a root with no sign change before it; miss pixels have no sign change,
/// beyond a few near-tangent rays.
void check_pixels_against_the_field(const Scene& scene, const RenderResult& result, bool polynomial) {
  ASSERT_EQ(scene.objects.size(), 1u);
  const ImplicitObject& object = *scene.objects[0];
  ASSERT_EQ(object.world_from_object(), glm::dmat4(1.0)) << "catalogue scenes are unplaced";
  const CameraDesc& c = scene.desc.camera;
  const glm::dvec3 w = glm::normalize(c.eye - c.target), u = glm::normalize(glm::cross(c.up, w));
  const glm::dvec3 v = glm::cross(w, u);
  const double tan_half = std::tan(c.fov * M_PI / 360);
  const double size = object.bounds().diagonal(), delta = 1e-4 * size;
  constexpr int samples = 600;
  int not_a_root = 0, root_before = 0, missed = 0;
  std::string first;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      const double fx = (2 * (i + 0.5) / kSize - 1) * tan_half, fy = (1 - 2 * (j + 0.5) / kSize) * tan_half;
      const glm::dvec3 d = glm::normalize(fx * u + fy * v - w);
      auto f = [&](double t) {
        const glm::dvec3 p = c.eye + t * d;
        return object.field().eval(p.x, p.y, p.z);
      };
      auto crosses = [](double a, double b) { return std::isfinite(a) && std::isfinite(b) && (a == 0 || b == 0 || (a < 0) != (b < 0)); };
      const double depth = result.film.depth(i, j);
      const auto span = inside_bounds(object.bounds(), c.eye, d);
      const std::string where = std::to_string(i) + "," + std::to_string(j);
      if (std::isfinite(depth)) {
        ASSERT_TRUE(span) << "a hit outside the bounds at " << where;
        // A sign change within ±δ, or a double root (Sturm counts those: the Roman surface's
        // double lines, Hunt's cusps): |f| at the depth far below its value δ away.
        const double before = f(depth - delta), after = f(depth + delta), at = f(depth);
        const bool double_root = std::abs(at) <= 1e-3 * std::max(std::abs(before), std::abs(after));
        if (!crosses(before, after) && !double_root) {
          if (!not_a_root++ && first.empty()) first = "no root at the depth of " + where;
        }
        // Before the hit: no sign change at the samples' spacing (a pair closer than that may
        // hide, which a march would miss too).
        const double t0 = span->first, t1 = depth - delta;
        for (int k = 0; k < samples && t1 > t0; ++k)
          if (crosses(f(t0 + (t1 - t0) * k / samples), f(t0 + (t1 - t0) * (k + 1) / samples))) {
            if (!root_before++ && first.empty()) first = "a root before the hit of " + where;
            break;
          }
        continue;
      }
      if (!span) continue;
      // A miss: look for a sign change; count it only if the field really crosses, i.e. keeps
      // |f| above a tenth of its sample range on one side for at least two samples (a grazing
      // double crossing closer than a march step is a documented blind spot, not a miss).
      const double t0 = span->first, t1 = span->second;
      double previous = f(t0);
      for (int k = 1; k <= samples; ++k) {
        const double g = f(t0 + (t1 - t0) * k / samples);
        if (crosses(previous, g)) {
          const double h = (t1 - t0) / samples;
          const double t = t0 + (t1 - t0) * k / samples;
          // Both sides hold their sign over two steps: a real crossing.
          const bool clear = !crosses(f(t - 2 * h), previous) && !crosses(g, f(t + h)) &&
                             !crosses(f(t - 2 * h), f(t - 3 * h)) && !crosses(f(t + h), f(t + 2 * h));
          if (clear || polynomial) {
            if (!missed++ && first.empty()) first = "a missed root on the ray of " + where;
          }
          break;
        }
        previous = g;
      }
    }
  EXPECT_EQ(not_a_root, 0) << first;
  EXPECT_EQ(root_before, 0) << first;
  EXPECT_LE(missed, kSize * kSize / 100) << first;
}

void expect_renders_well(const std::string& id) {
  const CatalogEntry entry = load_catalog_entry(id, SourceLoc{"test"});
  const char* strategy = entry.degree ? "sturm" : "march-bisect";
  const std::string text = fmt::format(
      "[render]\nwidth = {0}\nheight = {0}\nsamples = 1\nstrategy = \"{1}\"\n"
      "[[object]]\nsurface = \"{2}\"\n",
      kSize, strategy, entry.id);
  const Scene scene = build_scene(parse_scene_text(text, "catalog_render.toml"));
  ASSERT_TRUE(entry.camera.has_value());
  EXPECT_EQ(scene.desc.camera.eye, entry.camera->eye) << "the entry's camera frames the scene";

  const RenderResult result = render(scene);
  ASSERT_EQ(result.film.width(), kSize);
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i)
      for (float c : result.film.rgba(i, j))
        if (!std::isfinite(c)) {
          ADD_FAILURE() << "pixel (" << i << ", " << j << ") is " << c;
          return;
        }
  check_pixels_against_the_field(scene, result, entry.degree.has_value());
  const double pixels = kSize * kSize;
  const double hit_fraction = static_cast<double>(result.stats.hits) / pixels;
  EXPECT_EQ(result.stats.primary_rays, static_cast<uint64_t>(pixels));
  EXPECT_GE(hit_fraction, 0.05) << "the surface is (nearly) out of the picture";
  EXPECT_LE(hit_fraction, 0.95) << "the camera is inside or too close to the surface";
}

TEST(CatalogRender, EveryEntryShowsItsSurfaceWhereItsFieldIsZero) {
  const auto ids = catalog_ids();
  ASSERT_FALSE(ids.empty()) << "no entries in " << catalog_dir();
  for (const std::string& id : ids) {
    SCOPED_TRACE("surface '" + id + "'");
    expect_renders_well(id);
  }
}

}  // namespace
}  // namespace zs
