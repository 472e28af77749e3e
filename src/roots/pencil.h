// roots/pencil: the restriction of a polynomial field to a pencil of lines — every line through
// one point (a point light's shadow rays) or every line of one direction (a directional light's)
// — fitted once per object and light, so that a shadow ray's univariate polynomial costs a
// bivariate Chebyshev sum and a Taylor shift instead of a Jet evaluation of the tape.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "core/stats.h"
#include "expr/expr.h"
#include "roots/coherent.h"
#include "roots/restrict.h"

namespace zs {

/// Each line of the pencil is named by the point m = c + u·a + v·b where it crosses the plane Π
/// through the bounds' centre c perpendicular to ê (a, b, ê orthonormal), and parametrised as
/// x(σ) = m + σ·d(u, v) with d = e + (u·a + v·b) for a point light at L (e = c − L: the line
/// through L and m) and d = e = r·ê for a direction (r the bounds' radius). Since x is affine
/// in (u, v) for each σ, g(σ) = f(x(σ)) = Σ q_k(u, v) σ^k with q_k of total degree ≤ n (≤ n − k
/// for a direction): the tensor Chebyshev fit of roots/coherent over the rectangle of Π the
/// bounds project to, truncated to i + j ≤ n (n − k), holds q_k exactly up to rounding. The
/// expansion point m lies on Π, inside the projected bounds, so σ stays within about a bounds
/// radius of it over the object and the shift to a ray's own span is as well conditioned as the
/// camera's coherent restriction.
/// Immutable after construction; shared by all threads.
class LinePencil final : public PolynomialSource {
 public:
  enum class Kind { point, direction };

  /// The fit's rounding grows like spread^n, spread the half-width of the projected bounds in
  /// bounds radii (≈ 1 for a direction or a far light, r·D/√(D² − r²) for a ball seen from D):
  /// its nodes lie farther out from the object where f is larger. Above this bound (a point
  /// light near or inside the bounds) the pencil is invalid and the rays keep their Jet
  /// evaluation. Measured (tests/roots/pencil_test): at spread^n ≤ 4 the coefficients agree
  /// with the Jet's to ≤ 1e-11 of their magnitude on a degree-8 Chmutov surface, ≤ 5e-13 on
  /// degrees ≤ 6; at spread^n ≈ 70 (Chmutov, D = 1.2 r) 4e-10.
  static constexpr double max_amplification = 4;

  /// The pencil of lines through `at` (Kind::point) or parallel to `at` (Kind::direction),
  /// in the field's own coordinates, over the box [lo, hi] — or, with sphere_radius > 0, the
  /// origin-centred sphere of that radius (an object's Bounds). (n+1)² Jet evaluations, counted in
  /// `stats`. `valid()` is false when the field is not a polynomial of degree 1…max_degree,
  /// the bounds are degenerate, a point lies too close to them (max_amplification) or a node's
  /// coefficients were not finite.
  LinePencil(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi,
             double sphere_radius, Kind kind, const glm::dvec3& at, EvalStats& stats);

  bool valid() const { return valid_; }
  int degree() const { return n_; }

  /// The restriction of the query's field to [query.t0, query.t1] for a query on a line of the
  /// pencil (through the point, or along the direction, to 1e-9 of its length); false — the
  /// caller falls back to the Jet evaluation — for any other line, an empty span, a crossing of
  /// Π outside the fitted rectangle or a coefficient that is not finite.
  bool restrict(const RayQuery& query, RayPolynomial& p) const override;

 private:
  int n_ = 0;
  bool valid_ = false;
  Kind kind_ = Kind::point;
  glm::dvec3 point_{0};   ///< L, for Kind::point
  glm::dvec3 centre_{0};  ///< c
  glm::dvec3 normal_{0};  ///< ê
  glm::dvec3 a_{0}, b_{0};
  double e_length_ = 1;   ///< |e| = d·ê for every line
  double u0_ = 0, u_scale_ = 1, v0_ = 0, v_scale_ = 1;  ///< û = (u − u0)·u_scale − 1
  /// Per k, per i, the coefficients of T_i(û)·T_j(v̂) for j = 0 … limit(k) − i, packed.
  std::vector<double> t_;
};

}  // namespace zs
