#include "app/stress_reference.h"

#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "math/dual.h"
#include "math/transform.h"

namespace zs {
namespace {

using LD = long double;

struct V3 {
  LD x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(LD s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
LD dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalize(V3 a) { return (1 / std::sqrt(dot(a, a))) * a; }
V3 of(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
glm::dvec3 to_d(V3 v) {
  return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
}
/// m·(v, w) for a 4×4 double matrix, in long double.
V3 apply(const glm::dmat4& m, V3 v, LD w) {
  V3 r;
  r.x = m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z + m[3][0] * w;
  r.y = m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z + m[3][1] * w;
  r.z = m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z + m[3][2] * w;
  return r;
}

struct Ray {
  V3 o, d;  ///< d unit
};

/// The camera ray through (px, py) by docs/architecture.md §4, in long double.
Ray camera_ray(const CameraDesc& c, int width, int height, LD px, LD py) {
  const V3 w = normalize(of(c.eye) - of(c.target));
  const V3 u = normalize(cross(of(c.up), w));
  const V3 v = cross(w, u);
  const LD half = c.orthographic ? 0.5L * c.height : std::tan(0.5L * c.fov * 3.14159265358979323846264338327950288L / 180);
  const LD aspect = static_cast<LD>(width) / height;
  const LD fx = (2 * px / width - 1) * half * aspect;
  const LD fy = (1 - 2 * py / height) * half;
  if (c.orthographic) return {of(c.eye) + fx * u + fy * v, {-w.x, -w.y, -w.z}};
  return {of(c.eye), normalize(fx * u + fy * v - w)};
}

/// [t0, t1] of the ray inside the bounds, t0 ≥ 0.
std::optional<std::pair<LD, LD>> clip(const Bounds& b, V3 o, V3 d) {
  LD t0 = 0, t1 = std::numeric_limits<LD>::infinity();
  if (b.kind == Bounds::Kind::box) {
    const LD oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; ++a) {
      if (dd[a] == 0) {
        if (oo[a] < b.lo[a] || oo[a] > b.hi[a]) return std::nullopt;
        continue;
      }
      LD n = (b.lo[a] - oo[a]) / dd[a], f = (b.hi[a] - oo[a]) / dd[a];
      if (n > f) std::swap(n, f);
      t0 = std::max(t0, n);
      t1 = std::min(t1, f);
    }
  } else {
    const LD a = dot(d, d), h = dot(o, d);
    const V3 perp = o - (h / a) * d;
    const LD disc = a * (static_cast<LD>(b.radius) * b.radius - dot(perp, perp));
    if (disc < 0) return std::nullopt;
    const LD s = std::sqrt(disc);
    t0 = std::max(t0, (-h - s) / a);
    t1 = std::min(t1, (-h + s) / a);
  }
  if (!(t0 <= t1)) return std::nullopt;
  return std::pair{t0, t1};
}

/// One object's answer for one ray, in object space.
struct ObjectHit {
  std::optional<LD> t;     ///< first root
  bool grazing = false;    ///< a near-touch before t (or anywhere, without a root)
};

class RayField {
 public:
  RayField(const expr::Tape& f, V3 o, V3 d) : f_(f), o_(o), d_(d) {}
  LD g(LD t) const {
    const V3 p = o_ + t * d_;
    return f_.eval<LD>(p.x, p.y, p.z);
  }
  /// g′(t) in double (its sign is what matters).
  double slope(LD t) const {
    using D = Dual<double, 1>;
    const glm::dvec3 p = to_d(o_ + t * d_), d = to_d(d_);
    const D r = f_.eval<D>(D(p.x, {d.x}), D(p.y, {d.y}), D(p.z, {d.z}));
    return r.d[0];
  }
  glm::dvec3 gradient(LD t) const {
    using D = Dual<double, 3>;
    const glm::dvec3 p = to_d(o_ + t * d_);
    const D r = f_.eval<D>(D::variable(p.x, 0), D::variable(p.y, 1), D::variable(p.z, 2));
    return {r.d[0], r.d[1], r.d[2]};
  }

 private:
  const expr::Tape& f_;
  V3 o_, d_;
};

bool finite(LD v) { return std::isfinite(v); }
bool opposite(LD a, LD b) { return (a < 0) != (b < 0); }

/// Bisection of a sign change of g on [a, b]; nothing when it closes on a pole (|g| grows
/// instead of vanishing: 1/x across 0).
std::optional<LD> bisect(const RayField& rf, LD a, LD b, LD ga, LD gb) {
  if (ga == 0) return a;
  if (gb == 0) return b;
  const LD bound = std::max(std::abs(ga), std::abs(gb));
  for (int i = 0; i < 200 && b - a > 0; ++i) {
    const LD m = 0.5L * (a + b);
    if (!(m > a && m < b)) break;
    const LD gm = rf.g(m);
    if (!finite(gm)) return std::nullopt;
    if (gm == 0) return m;
    if (opposite(ga, gm)) b = m, gb = gm;
    else a = m, ga = gm;
  }
  if (std::min(std::abs(ga), std::abs(gb)) > bound) return std::nullopt;  // a pole
  return a;
}

/// The point between `inside` (g finite there) and `outside` (not) nearest the edge of f's
/// domain, on the finite side: bisection on finiteness.
LD domain_edge(const RayField& rf, LD inside, LD outside) {
  for (int i = 0; i < 200; ++i) {
    const LD m = 0.5L * (inside + outside);
    if (m == inside || m == outside) break;
    if (finite(rf.g(m))) inside = m;
    else outside = m;
  }
  return inside;
}

/// Golden-section search for the minimum of |g| on [a, b].
LD golden_min(const RayField& rf, LD a, LD b) {
  const LD r = 0.6180339887498948482L;
  LD c = b - r * (b - a), d = a + r * (b - a);
  LD fc = std::abs(rf.g(c)), fd = std::abs(rf.g(d));
  for (int i = 0; i < 60; ++i) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - r * (b - a), fc = std::abs(rf.g(c));
    else a = c, c = d, fc = fd, d = a + r * (b - a), fd = std::abs(rf.g(d));
  }
  return fc < fd ? c : d;
}

/// First root of f along o + t·d (object space) in [t0, t1]; `footprint(t)` is the pixel's
/// width at t in object units.
template <class Footprint>
ObjectHit first_root(const expr::Tape& f, V3 o, V3 d, LD t0, LD t1, const Footprint& footprint) {
  ObjectHit hit;
  const RayField rf(f, o, d);
  const int n = reference_samples;
  const LD dt = (t1 - t0) / n;
  LD t_prev = t0, g_prev = rf.g(t0);
  double s_prev = finite(g_prev) ? rf.slope(t0) : 0;
  if (g_prev == 0) {
    hit.t = t0;
    return hit;
  }
  for (int i = 1; i <= n && dt > 0; ++i) {
    const LD t = i == n ? t1 : t0 + i * dt;
    const LD g = rf.g(t);
    const double s = finite(g) ? rf.slope(t) : 0;
    if (finite(g) != finite(g_prev)) {
      // Into or out of f's domain (log, sqrt of negatives): a root may lie between the domain's
      // edge and the finite sample. Sample the edge itself.
      const LD edge = finite(g_prev) ? domain_edge(rf, t_prev, t) : domain_edge(rf, t, t_prev);
      const LD ge = rf.g(edge);
      if (finite(ge)) {
        const LD a = finite(g_prev) ? t_prev : edge, b = finite(g_prev) ? edge : t;
        const LD ga = finite(g_prev) ? g_prev : ge, gb = finite(g_prev) ? ge : g;
        if (ga == 0 || gb == 0 || opposite(ga, gb))
          if (auto r = bisect(rf, a, b, ga, gb)) {
            hit.t = *r;
            return hit;
          }
      }
    } else if (finite(g) && finite(g_prev)) {
      if (g == 0 || opposite(g_prev, g)) {
        if (auto r = bisect(rf, t_prev, t, g_prev, g)) {
          hit.t = *r;
          return hit;
        }
      } else if (g_prev * s_prev < 0 && g * s > 0) {
        // |g| falls and then rises inside the step: a dip that may cross zero twice, or touch.
        const LD tm = golden_min(rf, t_prev, t);
        const LD gm = rf.g(tm);
        if (finite(gm) && (gm == 0 || opposite(g_prev, gm))) {
          if (auto r = bisect(rf, t_prev, tm, g_prev, gm)) {
            hit.t = *r;
            return hit;
          }
        }
        const double grad = glm::length(rf.gradient(tm));
        const double distance = grad > 0 ? static_cast<double>(std::abs(gm)) / grad : 0;
        if (finite(gm) && distance < 0.5 * footprint(tm)) hit.grazing = true;
      }
    }
    t_prev = t, g_prev = g, s_prev = s;
  }
  return hit;
}

struct Placed {
  const ImplicitObject* object;
  glm::dmat4 world_from_object, object_from_world;
  glm::dmat3 normal_to_world;
};

}  // namespace

ReferenceRender reference_render(const Scene& scene) {
  const int w = scene.desc.render.width, h = scene.desc.render.height;
  ReferenceRender out;
  out.film = Film(w, h);
  out.view_cosines.assign(out.film.pixel_count(), 0.0f);
  std::vector<Placed> placed;
  for (const auto& o : scene.objects) {
    glm::dmat4 m(1.0);
    for (const auto& d : scene.desc.objects)
      if (d.name == o->name() && !d.mesh) m = d.world_from_object;
    placed.push_back({o.get(), m, glm::inverse(m), normal_matrix(m)});
  }
  const CameraDesc& cam = scene.desc.camera;
  const double spread = cam.orthographic ? 0 : 2 * std::tan(0.5 * cam.fov * M_PI / 180) / h;
  const double ortho_pixel = cam.orthographic ? cam.height / h : 0;
  std::vector<int> grazing(out.film.pixel_count(), 0), singular(out.film.pixel_count(), 0);

  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        const Ray ray = camera_ray(cam, w, h, x + 0.5L, y + 0.5L);
        LD best = std::numeric_limits<LD>::infinity();
        const Placed* best_object = nullptr;
        V3 best_o, best_d;
        bool graze = false;
        for (const Placed& p : placed) {
          const V3 lo = apply(p.object_from_world, ray.o, 1), ld = apply(p.object_from_world, ray.d, 0);
          const auto span = clip(p.object->bounds(), lo, ld);
          if (!span) continue;
          const double stretch = std::sqrt(static_cast<double>(dot(ld, ld)));  // object units per world unit
          auto footprint = [&](LD t) { return (spread * static_cast<double>(t) + ortho_pixel) * stretch; };
          const ObjectHit hit = first_root(p.object->field(), lo, ld, span->first, std::min(span->second, best), footprint);
          graze = graze || hit.grazing;
          if (hit.t && *hit.t < best) best = *hit.t, best_object = &p, best_o = lo, best_d = ld;
        }
        out.film.depth(x, y) = static_cast<float>(best);
        out.film.rgba(x, y) = {0, 0, 0, best_object ? 1.0f : 0.0f};
        if (best_object) {
          const RayField rf(best_object->object->field(), best_o, best_d);
          const glm::dvec3 g = rf.gradient(best);
          const double len = glm::length(g);
          glm::dvec3 n = -to_d(ray.d);
          if (len > 0 && std::isfinite(len)) n = glm::normalize(best_object->normal_to_world * (g / len));
          else singular[i] = 1, graze = true;
          if (!std::isfinite(n.x + n.y + n.z)) n = -to_d(ray.d), graze = true;
          // Turned to the viewer, as the renderer's film normal is (render/phong.h
          // ShadedSample::normal): where the inside is seen (the ray runs along ∇f), −∇f.
          if (glm::dot(n, to_d(ray.d)) > 0) n = -n;
          out.film.normal(x, y) = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
          out.view_cosines[i] = static_cast<float>(glm::dot(n, to_d(ray.d)));
        }
        grazing[i] = graze;
        out.film.unresolved(x, y) = graze ? 1.0f : 0.0f;
      }
  });
  for (size_t i = 0; i < grazing.size(); ++i) out.grazing_pixels += grazing[i], out.singular_hits += singular[i];
  return out;
}

}  // namespace zs
