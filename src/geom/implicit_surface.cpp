// geom/implicit_surface: the second phase of an implicit object's hit (geom/implicit) — the
// surface at the closest root: ∇f, the normal in the world, the position and its error bound,
// for one hit (surface_at) or a packet's hits on one object in one vector pass (surfaces_at).
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "expr/batch_gradient.h"
#include "geom/implicit.h"
#include "math/dual.h"
#include "math/interval.h"
#include "math/transform.h"

namespace zs {

glm::dvec3 ImplicitObject::object_gradient(const glm::dvec3& p, EvalStats& stats,
                                           double& value) const {
  using D = Dual<double, 3>;
  const D f = field_.eval<D>(D::variable(p.x, 0), D::variable(p.y, 1), D::variable(p.z, 2));
  ++stats.gradient_evals;
  value = f.v;
  return {f.d[0], f.d[1], f.d[2]};
}

SurfacePoint ImplicitObject::surface_at(const glm::dvec3& o, const glm::dvec3& d,
                                        const Root& root, EvalStats& stats) const {
  const glm::dvec3 lo = to_object_.point(o);
  const glm::dvec3 ld = to_object_.vector(d);
  const glm::dvec3 p = lo + root.t * ld;
  double value = 0;
  const glm::dvec3 g = object_gradient(p, stats, value);
  return surface_from(o, d, root, ld, p, g, value, stats);
}

double ImplicitObject::float_band(const glm::dvec3& p, double length) const {
  // A float strategy sees f through float rounding: its zero set is a band as wide as that
  // rounding, which a point interval evaluated in float bounds (outward rounding). Rays
  // spawned from the hit must start beyond it, or they find the same surface at once.
  using I = Interval<float>;
  const I f = field_.eval<I>(I::enclosing(p.x, p.x), I::enclosing(p.y, p.y), I::enclosing(p.z, p.z));
  return std::isfinite(f.width()) ? 2 * static_cast<double>(f.width()) / length : 0;
}

SurfacePoint ImplicitObject::surface_from(const glm::dvec3& o, const glm::dvec3& d,
                                          const Root& root, const glm::dvec3& ld,
                                          const glm::dvec3& p, glm::dvec3 g, double value,
                                          EvalStats& stats) const {
  SurfacePoint s;
  double length = glm::length(g);
  if (!(length > 0) || !std::isfinite(length)) {
    // A singular point (node, cusp, apex): ∇f = 0 there. Central differences over a small
    // stencil see the cone of directions around it and give the direction f grows fastest on
    // average; if even that vanishes the surface faces the viewer.
    s.singular = true;
    const double h = 1e-4 * bounds_.diagonal();
    for (int axis = 0; axis < 3; ++axis) {
      glm::dvec3 e(0);
      e[axis] = h;
      const glm::dvec3 a = p + e, b = p - e;
      g[axis] = field_.eval<double>(a.x, a.y, a.z) - field_.eval<double>(b.x, b.y, b.z);
    }
    stats.evals += 6;
    length = glm::length(g);
    if (!(length > 0) || !std::isfinite(length)) g = -ld, length = glm::length(ld);
  }

  glm::dvec3 n = normal_to_world_ * (g / length);
  n = glm::normalize(n);
  if (!is_finite(n)) n = -glm::normalize(d);
  s.normal = n;
  s.position = o + root.t * d;
  s.object_position = p;
  s.object_normal = g / length;
  // The true hit lies within t_err along the ray; the double arithmetic of o + t·d adds a few
  // ulps of the largest magnitude involved. A root found in float can also sit on the wrong side
  // of the surface by more than its bracket: f in double, over |∇f|, is that first-order
  // distance (in object units; the transform stretches it by at most its Frobenius norm).
  const double magnitude = std::max({std::abs(s.position.x), std::abs(s.position.y),
                                     std::abs(s.position.z), glm::length(o)});
  double off_surface = std::isfinite(value) && !s.singular ? std::abs(value) / length : 0;
  if (precision == Precision::single && !s.singular) off_surface += float_band(p, length);
  s.position_error = root.t_err * glm::length(d) + off_surface * stretch_ +
                     8 * std::numeric_limits<double>::epsilon() * magnitude;
  return s;
}

void ImplicitObject::surfaces_at(int n, const glm::dvec3* o, const glm::dvec3* d,
                                 const Root* roots, EvalStats& stats, SurfacePoint* out) const {
  // Eight hits at a time share one vector evaluation of f and ∇f (expr/batch_gradient, each lane
  // the bits of object_gradient); a group of 1 stays scalar, 2–4 use 4 lanes, 5–8 use 8. Unused
  // lanes repeat the first point, so they cost nothing unusual (no NaN or subnormal slow path).
  using D = Dual<double, 3>;
  for (int first = 0; first < n; first += 8) {
    const int count = std::min(8, n - first);
    if (count == 1 || field_.empty()) {
      for (int i = first; i < first + count; ++i) out[i] = surface_at(o[i], d[i], roots[i], stats);
      continue;
    }
    glm::dvec3 ld[8], p[8];
    alignas(64) double x[8], y[8], z[8];
    for (int l = 0; l < 8; ++l) {
      const int i = first + (l < count ? l : 0);
      if (l < count) {
        ld[l] = to_object_.vector(d[i]);
        p[l] = to_object_.point(o[i]) + roots[i].t * ld[l];
      }
      const glm::dvec3& q = p[l < count ? l : 0];
      x[l] = q.x, y[l] = q.y, z[l] = q.z;
    }
    D f[8];
    if (count <= 4)
      expr::eval_batch_gradient<4>(field_.program(), x, y, z, f);
    else
      expr::eval_batch_gradient<8>(field_.program(), x, y, z, f);
    stats.gradient_evals += static_cast<uint64_t>(count);
    surfaces_from(count, o + first, d + first, roots + first, ld, p, f, stats, out + first);
  }
}

void ImplicitObject::surfaces_from(int count, const glm::dvec3* o, const glm::dvec3* d,
                                   const Root* roots, const glm::dvec3* ld, const glm::dvec3* p,
                                   const Dual<double, 3>* f, EvalStats& stats,
                                   SurfacePoint* out) const {
  // surface_from's operations in its order (glm's: |g| = sqrt((x² + y²) + z²), g / |g| by
  // coordinate, the matrix by columns, normalize as v · (1 / sqrt(v·v))), each step over all
  // lanes: one lane's chain of divisions and square roots no longer waits on the one before.
  // A lane whose gradient vanished or is not finite goes through surface_from alone.
  double length[8], ux[8], uy[8], uz[8], nx[8], ny[8], nz[8], reach[8], along[8];
  for (int l = 0; l < count; ++l) {
    const double gx = f[l].d[0], gy = f[l].d[1], gz = f[l].d[2];
    length[l] = std::sqrt(gx * gx + gy * gy + gz * gz);
  }
  for (int l = 0; l < count; ++l) {
    ux[l] = f[l].d[0] / length[l];
    uy[l] = f[l].d[1] / length[l];
    uz[l] = f[l].d[2] / length[l];
  }
  const glm::dmat3& m = normal_to_world_;
  for (int l = 0; l < count; ++l) {
    nx[l] = m[0][0] * ux[l] + m[1][0] * uy[l] + m[2][0] * uz[l];
    ny[l] = m[0][1] * ux[l] + m[1][1] * uy[l] + m[2][1] * uz[l];
    nz[l] = m[0][2] * ux[l] + m[1][2] * uy[l] + m[2][2] * uz[l];
  }
  for (int l = 0; l < count; ++l) {
    const double inverse = 1.0 / std::sqrt(nx[l] * nx[l] + ny[l] * ny[l] + nz[l] * nz[l]);
    nx[l] *= inverse, ny[l] *= inverse, nz[l] *= inverse;
  }
  for (int l = 0; l < count; ++l) {
    reach[l] = std::sqrt(o[l].x * o[l].x + o[l].y * o[l].y + o[l].z * o[l].z);  // |o|
    along[l] = std::sqrt(d[l].x * d[l].x + d[l].y * d[l].y + d[l].z * d[l].z);  // |d|
  }
  for (int l = 0; l < count; ++l) {
    if (!(length[l] > 0) || !std::isfinite(length[l])) {
      out[l] = surface_from(o[l], d[l], roots[l], ld[l], p[l], {f[l].d[0], f[l].d[1], f[l].d[2]},
                            f[l].v, stats);
      continue;
    }
    SurfacePoint& s = out[l];
    s.singular = false;
    glm::dvec3 n(nx[l], ny[l], nz[l]);
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) n = -glm::normalize(d[l]);
    s.normal = n;
    s.position = o[l] + roots[l].t * d[l];
    s.object_position = p[l];
    s.object_normal = {ux[l], uy[l], uz[l]};
    const double magnitude = std::max({std::abs(s.position.x), std::abs(s.position.y),
                                       std::abs(s.position.z), reach[l]});
    const double value = f[l].v;
    double off_surface = std::isfinite(value) ? std::abs(value) / length[l] : 0;
    if (precision == Precision::single) off_surface += float_band(p[l], length[l]);
    s.position_error = roots[l].t_err * along[l] + off_surface * stretch_ +
                       8 * std::numeric_limits<double>::epsilon() * magnitude;
  }
}

}  // namespace zs
