// bench/surfaces: the fixed set of surfaces every benchmark program uses, and the deterministic
// point and ray sets they are measured on. Changing anything here changes every figure in
// bench/README.md and bench/HISTORY.md: do it on purpose, and re-measure.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "expr/expr.h"
#include "geom/bounds.h"
#include "roots/root_finder.h"

namespace zs::bench {

struct Surface {
  const char* name;
  const char* equation;
  expr::Params params;
  Bounds bounds;
};

/// Sphere, torus, Kummer quartic, Barth sextic, Chmutov octic, and a distance field (rounded box
/// smoothly united with a sphere). Polynomials of degree 2, 4, 4, 6, 8, then a non-polynomial.
inline const std::vector<Surface>& surfaces() {
  static const std::vector<Surface> all = {
      {"sphere", "x^2 + y^2 + z^2 - 1", {}, Bounds::sphere(1.2)},
      {"torus", "(x^2 + y^2 + z^2 + R^2 - r^2)^2 - 4*R^2*(x^2 + z^2)", {{"R", 1.0}, {"r", 0.3}},
       Bounds::box({-1.35, -0.35, -1.35}, {1.35, 0.35, 1.35})},
      // As in examples/kummer.toml.
      {"kummer",
       "(x^2 + y^2 + z^2 - mu^2)^2 - (3*mu^2 - 1)/(3 - mu^2) * (1 - z - sqrt(2)*x) * "
       "(1 - z + sqrt(2)*x) * (1 + z + sqrt(2)*y) * (1 + z - sqrt(2)*y)",
       {{"mu", 1.14}},
       Bounds::sphere(2.4)},
      // 65 nodes; unbounded, so clipped by a sphere.
      {"barth6",
       "4*(phi^2*x^2 - y^2)*(phi^2*y^2 - z^2)*(phi^2*z^2 - x^2) - (1 + 2*phi)*(x^2 + y^2 + z^2 - 1)^2",
       {},
       Bounds::sphere(2.0)},
      // T8(x) + T8(y) + T8(z) + 1 = 0 with T8 the Chebyshev polynomial: lies inside [-1, 1]^3.
      {"chmutov8",
       "128*(x^8 + y^8 + z^8) - 256*(x^6 + y^6 + z^6) + 160*(x^4 + y^4 + z^4) - "
       "32*(x^2 + y^2 + z^2) + 4",
       {},
       Bounds::box(glm::dvec3(-1.05), glm::dvec3(1.05))},
      // Exact rounded-box distance, smin'ed with a sphere distance: Lipschitz 1 everywhere.
      {"sdf",
       "smin(length(max(abs(x) - 0.6, 0), max(abs(y) - 0.4, 0), max(abs(z) - 0.3, 0)) + "
       "min(max(abs(x) - 0.6, max(abs(y) - 0.4, abs(z) - 0.3)), 0) - 0.1, "
       "length(x - 0.55, y - 0.35, z) - 0.4, 0.25)",
       {},
       Bounds::box(glm::dvec3(-1.1), glm::dvec3(1.1))},
  };
  return all;
}

inline expr::Tape compile_surface(const Surface& s) {
  return expr::compile(s.equation, SourceLoc{std::string("bench:") + s.name, 1, 1}, s.params);
}

/// SplitMix64: a tiny, fixed generator, so every run and machine sees the same points.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  glm::dvec3 in_box(const glm::dvec3& lo, const glm::dvec3& hi) {
    const double x = uniform(lo.x, hi.x), y = uniform(lo.y, hi.y), z = uniform(lo.z, hi.z);
    return {x, y, z};
  }
  glm::dvec3 unit_vector() {
    for (;;) {
      const glm::dvec3 v = in_box(glm::dvec3(-1), glm::dvec3(1));
      const double n = glm::length(v);
      if (n > 0.05 && n <= 1) return v / n;
    }
  }

 private:
  uint64_t state_;
};

/// `n` points uniformly inside `bounds` (rejection-sampled for a sphere).
inline std::vector<glm::dvec3> points_in(const Bounds& bounds, size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<glm::dvec3> out;
  out.reserve(n);
  while (out.size() < n) {
    const glm::dvec3 p = rng.in_box(bounds.lo, bounds.hi);
    if (bounds.contains(p)) out.push_back(p);
  }
  return out;
}

/// Rays from one eye, outside the bounds at 2.5 bounds radii from their centre, towards points
/// uniformly inside the bounds: like a camera whose 40°-ish view just frames the object. Every
/// ray crosses the bounds; each is clipped to them and moved to its entry point, as
/// ImplicitObject does before calling a root finder. `field` must outlive the queries.
inline std::vector<RayQuery> camera_rays(const Bounds& bounds, const expr::Tape& field, size_t n,
                                         uint64_t seed, int image_width = 256) {
  const glm::dvec3 centre = 0.5 * (bounds.lo + bounds.hi);
  const double radius = 0.5 * bounds.diagonal();
  const double distance = 2.5 * radius;
  const glm::dvec3 eye = centre + distance * glm::normalize(glm::dvec3(0.55, 0.4, 0.73));
  // A pixel's angular size when the bounding sphere spans the image width.
  const double spread = 2 * (radius / distance) / image_width;
  std::vector<RayQuery> out;
  out.reserve(n);
  for (const glm::dvec3& target : points_in(bounds, n, seed)) {
    const glm::dvec3 d = glm::normalize(target - eye);
    const auto span = bounds.clip(eye, d, 0, std::numeric_limits<double>::infinity());
    if (!span) continue;  // cannot happen: the target is inside
    RayQuery q;
    q.field = &field;
    q.origin = eye + span->first * d;
    q.direction = d;
    q.t0 = 0;
    q.t1 = span->second - span->first;
    q.spread = spread;
    q.t_offset = span->first;
    out.push_back(q);
  }
  return out;
}

}  // namespace zs::bench
