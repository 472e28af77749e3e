// The extremes suite's acceptance criteria (issue 5), on the cases of app/stress_cases measured
// against their long-double reference (app/stress_reference):
// - no NaN or Inf pixel in any case, with any strategy, in float or double;
// - in double the exact strategies have no hit mismatch (tangent pixels apart) for offsets up to
//   1e6 and scales 1e-4 … 1e4;
// - fields that overflow or are undefined warn per object with a count;
// - singular points get a defined, unit normal;
// - shadows: a ball over a plane under a point light, every pixel classified analytically (its
//   camera ray written out from §4, not render/camera's; lit,
//   in the ball's shadow, or too close to the shadow's edge to say): no acne, no leaks, at every
//   scale and far from the origin.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/stress_cases.h"
#include "app/stress_run.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

const std::vector<StressCase>& cases() {
  static const std::vector<StressCase> all = stress_cases();
  return all;
}

const StressCase& by_id(const std::string& id) {
  const StressCase* c = find_stress_case(cases(), id);
  if (!c) throw std::runtime_error("no stress case " + id);
  return *c;
}

TEST(Extremes, NoNanOrInfPixelInAnyCase) {
  // Small images: the property is per pixel, and every strategy meets every case.
  constexpr int size = 17;
  for (const StressCase& c : cases()) {
    const StressReference reference = make_stress_reference(c, size);
    if (c.mesh_only) {
      const StressCell cell = run_stress_cell(c, reference, size, "", "");
      EXPECT_TRUE(cell.error.empty()) << c.id << ": " << cell.error;
      EXPECT_EQ(cell.nonfinite_pixels, 0) << c.id;
      continue;
    }
    for (const char* precision : {"float", "double"})
      for (const std::string& s : strategy_names()) {
        const StressCell cell = run_stress_cell(c, reference, size, s, precision);
        EXPECT_EQ(cell.nonfinite_pixels, 0) << c.id << " " << s << " " << precision;
      }
  }
}

TEST(Extremes, ExactStrategiesMatchTheReferenceInDouble) {
  constexpr int size = 49;  // the table's size
  std::vector<std::string> ids;
  for (int e = 2; e <= 6; ++e) ids.push_back(fmt::format("offset-1e{}", e));
  for (int e = -4; e <= 4; e += 2) ids.push_back(fmt::format("scale-1e{}", e));
  for (const std::string& id : ids) {
    const StressCase& c = by_id(id);
    const StressReference reference = make_stress_reference(c, size);
    ASSERT_GT(reference.hits, 300) << id << ": the reference sees the torus and the ball";
    for (const char* s : {"sturm", "descartes", "closed-form", "interval"}) {
      const StressCell cell = run_stress_cell(c, reference, size, s, "double");
      ASSERT_TRUE(cell.error.empty()) << id << " " << s << ": " << cell.error;
      EXPECT_EQ(cell.false_hits, 0) << id << " " << s;
      EXPECT_EQ(cell.false_misses, 0) << id << " " << s;
      EXPECT_GT(cell.tangent_pixels, 0) << id << " " << s << ": silhouettes are set apart, and counted";
      EXPECT_EQ(cell.nonfinite_pixels, 0) << id << " " << s;
    }
  }
}

TEST(Extremes, SphereTracingHitsOnlyTheSurfaceInTinyScenes) {
  // Sphere tracing's hit test compared |g| with a bounds-scaled (length) epsilon: for the torus
  // at scale 1e-6, |g| ~ 1e-24 made every sample a hit (13% of the pixels false hits).
  constexpr int size = 49;
  for (const char* id : {"scale-1e-6", "scale-1e-4", "scale-1e-2"}) {
    const StressCase& c = by_id(id);
    const StressReference reference = make_stress_reference(c, size);
    for (const char* s : {"sphere-trace", "relaxed-sphere-trace"}) {
      const StressCell cell = run_stress_cell(c, reference, size, s, "double");
      EXPECT_EQ(cell.mismatches(), 0) << id << " " << s;
    }
  }
}

TEST(Extremes, UndefinedFieldsWarnPerObjectWithACount) {
  constexpr int size = 25;
  for (const char* id : {"log-negative", "sqrt-negative", "overflow-x40"}) {
    const StressCase& c = by_id(id);
    const StressReference reference = make_stress_reference(c, size);
    for (const char* s : {"march-bisect", "interval"}) {
      const StressCell cell = run_stress_cell(c, reference, size, s, "double");
      EXPECT_GT(cell.nonfinite_evals, 0u) << id << " " << s;
      bool warned = false;
      for (const auto& w : cell.warnings)
        warned = warned || w.find(fmt::format("{} evaluations of f returned NaN or infinity", cell.nonfinite_evals)) !=
                               std::string::npos;
      EXPECT_TRUE(warned) << id << " " << s;
      EXPECT_EQ(cell.nonfinite_pixels, 0) << id << " " << s;
      // Interval arithmetic is certified where f is defined and finite: it agrees with the
      // reference up to the edge of f's domain, and through the overflow.
      if (std::string(s) == "interval") {
        EXPECT_EQ(cell.mismatches(), 0) << id;
      }
    }
  }
}

TEST(Extremes, MeshesMatchTheSurfaceTheyTessellate) {
  // A million triangles, NaN/inf and degenerate junk, a radius of 1e6, an offset of 1e6: every
  // pixel outside the silhouettes agrees with the analytic surface. The grid plane's centre
  // column of rays runs exactly along a grid line: without Embree's robust mode those rays
  // slipped between the two triangles of each edge.
  constexpr int size = 49;
  for (const char* id : {"mesh-1e6-triangles", "mesh-degenerate-nan", "mesh-huge-radius", "mesh-offset-1e6"}) {
    const StressCase& c = by_id(id);
    const StressReference reference = make_stress_reference(c, size);
    ASSERT_GT(reference.hits, 300) << id;
    const StressCell cell = run_stress_cell(c, reference, size, "", "");
    ASSERT_TRUE(cell.error.empty()) << id << ": " << cell.error;
    EXPECT_EQ(cell.false_hits, 0) << id;
    EXPECT_EQ(cell.false_misses, 0) << id;
  }
}

TEST(Extremes, APoleIsNoSurface) {
  // 1/x − y changes sign across x = 0; every bracketing strategy used to converge onto the pole
  // and call it a hit (7.5% of the pixels). The reference knows a pole from a zero.
  constexpr int size = 49;
  const StressCase& c = by_id("pole-1/x");
  const StressReference reference = make_stress_reference(c, size);
  ASSERT_GT(reference.hits, 300);
  for (const char* s : {"march-bisect", "march-illinois", "adaptive-march", "interval"}) {
    const StressCell cell = run_stress_cell(c, reference, size, s, "double");
    EXPECT_EQ(cell.false_hits, 0) << s;
    EXPECT_EQ(cell.false_misses, 0) << s;
  }
}

TEST(Extremes, SingularPointsHaveADefinedUnitNormal) {
  constexpr int size = 49;  // odd: the centre pixel's ray meets the singular point
  for (const char* id : {"cone-apex", "whitney-umbrella", "cayley-node", "kummer-node"}) {
    const StressCase& c = by_id(id);
    const StressReference reference = make_stress_reference(c, size);
    for (const char* s : {"sturm", "march-bisect", "interval"}) {
      const StressCell cell = run_stress_cell(c, reference, size, s, "double");
      const Film& film = cell.result.film;
      EXPECT_EQ(cell.nonfinite_pixels, 0) << id << " " << s;
      for (int y = size / 2 - 1; y <= size / 2 + 1; ++y)
        for (int x = size / 2 - 1; x <= size / 2 + 1; ++x) {
          if (!std::isfinite(film.depth(x, y))) continue;
          const auto& n = film.normal(x, y);
          EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5) << id << " " << s << " " << x << "," << y;
        }
    }
  }
}

// ---- shadows ----

/// A plane y = 0 (|x|, |z| ≤ 4) and a ball of radius 0.5 centred 1 above it, a point light 3
/// above the plane and to the side, so the shadow falls towards the camera; every length × s, everything translated by c on each axis.
std::string shadow_scene(double s, double c, const std::string& strategy, const std::string& precision) {
  auto v = [c](double x, double y, double z) { return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", c + x, c + y, c + z); };
  return fmt::format(
      "[render]\nwidth = 49\nheight = 49\nsamples = 1\nstrategy = \"{3}\"\nprecision = \"{4}\"\n"
      "[camera]\neye = {0}\ntarget = {1}\nfov = 50\n"
      "[[light]]\nposition = {2}\n"
      "[material.matte]\ndiffuse = [0.8, 0.8, 0.8]\nambient = [0.1, 0.1, 0.1]\nspecular = [0, 0, 0]\n"
      "[[object]]\nname = \"plane\"\nequation = \"y\"\nmaterial = \"matte\"\n"
      "bounds = {{ box = [[{5:.17g}, {6:.17g}, {5:.17g}], [{7:.17g}, {8:.17g}, {7:.17g}]] }}\n"
      "transform = [{{ translate = {9} }}]\n"
      "[[object]]\nname = \"ball\"\nequation = \"x^2 + (y - {10:.17g})^2 + z^2 - {11:.17g}^2\"\nmaterial = \"matte\"\n"
      "bounds = {{ box = [[{12:.17g}, {13:.17g}, {12:.17g}], [{14:.17g}, {15:.17g}, {14:.17g}]] }}\n"
      "transform = [{{ translate = {9} }}]\n",
      v(2.6 * s, 3.9 * s, 5.3 * s), v(0, 0.2 * s, 0), v(-1.5 * s, 3 * s, -1 * s), strategy, precision, -4 * s, -0.5 * s, 4 * s,
      0.5 * s, v(0, 0, 0), s, 0.5 * s, -0.6 * s, 0.4 * s, 0.6 * s, 1.6 * s);
}

/// Distance from the point q to the segment a–b.
double segment_distance(const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double t = std::clamp(glm::dot(q - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(q - (a + t * ab));
}

struct ShadowCount {
  long lit = 0, shadowed = 0, acne = 0, leaks = 0;
};

/// The primary ray through the centre of pixel (x, y) of shadow_scene at unit scale and no
/// offset (the camera ray is scale- and translation-invariant), written out from
/// docs/architecture.md §4 rather than taken from render/camera, so a camera bug shows.
void shadow_scene_ray(int x, int y, glm::dvec3& o, glm::dvec3& d) {
  o = glm::dvec3(2.6, 3.9, 5.3);
  const glm::dvec3 w = glm::normalize(o - glm::dvec3(0, 0.2, 0));
  const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), w));
  const glm::dvec3 v = glm::cross(w, u);
  const double tan_half = std::tan(25 * M_PI / 180);  // fov 50, a square 49 × 49 image
  const double fx = (2 * (x + 0.5) / 49 - 1) * tan_half, fy = (1 - 2 * (y + 0.5) / 49) * tan_half;
  d = glm::normalize(fx * u + fy * v - w);
}

/// Classifies each pixel from the analytic scene and checks what the render shows there.
ShadowCount check_shadows(const RenderResult& r) {
  ShadowCount count;
  const glm::dvec3 centre(0, 1, 0), light(-1.5, 3, -1);
  const double radius = 0.5;
  const double pixel = 2 * std::tan(25 * M_PI / 180) / 49;  // footprint per unit distance
  for (int y = 0; y < 49; ++y)
    for (int x = 0; x < 49; ++x) {
      glm::dvec3 o, d;
      shadow_scene_ray(x, y, o, d);
      // The ball first (analytic), then the plane.
      const glm::dvec3 oc = o - centre;
      const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - radius * radius);
      glm::dvec3 p, n;
      double t;
      if (disc > 0) {
        t = -b - std::sqrt(disc);
        p = o + t * d;
        n = (p - centre) / radius;
        if (std::sqrt(disc) < 3 * pixel * t) continue;  // the ball's silhouette
      } else {
        if (d.y >= 0) continue;
        t = -o.y / d.y;
        p = o + t * d;
        n = glm::dvec3(0, 1, 0);
        if (std::abs(p.x) > 3.9 || std::abs(p.z) > 3.9) continue;
      }
      const glm::dvec3 to_light = glm::normalize(light - p);
      const double cosine = glm::dot(n, to_light);
      const double band = 1.5 * pixel * t + 1e-3;  // pixels this close to the edge are not classified
      if (cosine < 0.1) continue;                // the terminator
      bool shadowed = false;
      if (n.y > 0.99) {  // on the plane: the segment to the light passes the ball or not
        const double clearance = segment_distance(centre, p, light) - radius;
        if (std::abs(clearance) < band) continue;
        shadowed = clearance < 0;
      }
      const float g = r.film.rgba(x, y)[1];
      const double expected_lit = 0.1 + 0.8 * cosine;
      const bool looks_lit = g > 0.1 + 0.4 * cosine;
      if (shadowed) {
        ++count.shadowed;
        if (looks_lit) ++count.leaks;
      } else {
        ++count.lit;
        if (!looks_lit) ++count.acne;
        else EXPECT_NEAR(g, expected_lit, 0.02) << x << "," << y;
      }
    }
  return count;
}

TEST(Extremes, ShadowsHaveNoAcneAndNoLeaks) {
  struct Placement {
    double scale, offset;
  };
  for (const Placement& place : {Placement{1e-6, 0}, Placement{1e-4, 0}, Placement{1e-2, 0}, Placement{1, 0},
                                 Placement{1e2, 0}, Placement{1e4, 0}, Placement{1e6, 0}, Placement{1, 1e3},
                                 Placement{1, 1e6}})
    for (const char* strategy : {"sturm", "descartes", "closed-form", "interval", "march-bisect"})
      for (const char* precision : {"double", "float"}) {
        const std::string label = fmt::format("scale {} offset {} {} {}", place.scale, place.offset, strategy, precision);
        const Scene scene = build_scene(parse_scene_text(shadow_scene(place.scale, place.offset, strategy, precision), label));
        const RenderResult r = render(scene);
        const ShadowCount count = check_shadows(r);
        EXPECT_GT(count.lit, 400) << label;
        EXPECT_GT(count.shadowed, 40) << label;
        EXPECT_EQ(count.acne, 0) << label << ": lit pixels rendered dark";
        EXPECT_EQ(count.leaks, 0) << label << ": shadowed pixels rendered lit";
      }
}

}  // namespace
}  // namespace zs
