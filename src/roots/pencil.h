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
#include "roots/pencil_sum.h"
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

  /// The fit's rounding grows like spread^n, spread the half-width of the fitted rectangle in
  /// bounds radii (≈ 1 for a direction or a far light, r·D/√(D² − r²) for a ball seen from D):
  /// its nodes lie farther out from the object where f is larger. Measured
  /// (tests/roots/pencil_test): at spread^n ≤ 4 the coefficients agree with the Jet's to ≤ 1e-11
  /// of their magnitude on a degree-8 Chmutov surface, ≤ 5e-13 on degrees ≤ 6; at spread^n ≈ 70
  /// (Chmutov, D = 1.2 r, one fit) 4e-10. A pencil whose projected bounds are wider splits them
  /// into a grid of tiles, each fitted on its own and expanded about the point of its central
  /// line nearest the centre, so that every tile's half-width stays within this bound, shrunk
  /// (tile_shrink, tiles_per_side).
  static constexpr double max_amplification = 4;
  /// At most this many tiles along each side of the projected bounds ((n+1)² Jet evaluations
  /// per tile, ≤ 1296 for an octic): a light nearer still keeps the Jet (for a ball: an octic
  /// or sextic nearer than about 1.06 radii, a quartic 1.03).
  static constexpr int max_tiles_per_side = 4;

  /// A tile's half-width bound, as a fraction of a single fit's (max_amplification^(1/n)
  /// radii): a tile off the centre has its node rays farther from the object than a centred fit
  /// of the same width. Measured (tests/roots/pencil_test, Chmutov octic): tiles 0.9 radii wide
  /// at D = 1.2 r 4e-11, 0.6 radii 9e-13.
  static constexpr double tile_shrink = 0.65;

  /// The tiles along each side of a pencil whose projected bounds are `spread` radii wide (half
  /// width) for a field of degree n: 1 when spread^n ≤ max_amplification, as ever; else the
  /// fewest t ≥ 2 with spread / t ≤ tile_shrink·max_amplification^(1/n); 0 when
  /// max_tiles_per_side do not reach that.
  static int tiles_per_side(double spread, int n);

  /// The pencil of lines through `at` (Kind::point) or parallel to `at` (Kind::direction),
  /// in the field's own coordinates, over the box [lo, hi] — or, with sphere_radius > 0, the
  /// origin-centred sphere of that radius (an object's Bounds). (n+1)² Jet evaluations per tile,
  /// counted in `stats`. `valid()` is false when the field is not a polynomial of degree
  /// 1…max_degree, the bounds are degenerate, a point lies inside or too close to them
  /// (max_tiles_per_side) or a node's coefficients were not finite.
  LinePencil(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi,
             double sphere_radius, Kind kind, const glm::dvec3& at, EvalStats& stats);

  bool valid() const { return valid_; }
  int degree() const { return n_; }
  /// Tiles along each side of the fitted rectangle (1: one fit; 0 when invalid); tiles()² fits.
  int tiles() const { return valid_ ? tiles_ : 0; }

  /// The restriction of the query's field to [query.t0, query.t1] for a query on a line of the
  /// pencil (through the point, or along the direction, to 1e-9 of its length); false — the
  /// caller falls back to the Jet evaluation — for any other line, an empty span, a crossing of
  /// Π outside the fitted rectangle or a coefficient that is not finite. A line takes the fit of
  /// the tile its crossing of Π falls in: the same line always the same tile.
  bool restrict(const RayQuery& query, RayPolynomial& p) const override;
  /// restrict's polynomials, the lines of each tile in vector lanes (roots/pencil_sum's
  /// pencil_lines): the same bits.
  const void* restrict_key() const override { return this; }
  void restrict_many(const PolynomialSource* const* sources, const RayQuery* const* queries,
                     int count, RayPolynomial* const* out, bool* ok) const override;

  /// Where a query's line meets the fit: its tile, (û, v̂) there, and the shift and span of σ
  /// − σc over the query's [t0, t1]. Left uninitialised: locate sets every field when it
  /// returns true, and nothing reads a Line it refused.
  struct Line {
    int tile;
    double uh, vh, shift, span;
  };
  /// The query's Line, or false for what restrict refuses before its sums: restrict's path,
  /// and the reference for locate_many.
  bool locate(const RayQuery& query, Line& line) const;
  /// locate for up to max_restrict_many queries at once, one a vector lane (roots/pencil_sum's
  /// pencil_locate), as restrict_many takes them: bit i of lines.ok is locate's verdict on
  /// queries[i], and lane i holds its Line's bits where served (zeros where refused, and in
  /// the lanes past count).
  void locate_many(const RayQuery* const* queries, int count, PencilLocated& lines) const;

 private:
  int n_ = 0;
  bool valid_ = false;
  Kind kind_ = Kind::point;
  glm::dvec3 point_{0};   ///< L, for Kind::point
  glm::dvec3 centre_{0};  ///< c
  glm::dvec3 normal_{0};  ///< ê
  glm::dvec3 a_{0}, b_{0};
  double e_length_ = 1;   ///< |e| = d·ê for every line
  /// One fit over a sub-rectangle of the projected bounds, expanded about σ = sigma_c on its
  /// lines (the point of its central line nearest the bounds' centre).
  struct Tile {
    double u0 = 0, u_scale = 1, v0 = 0, v_scale = 1;  ///< û = (u − u0)·u_scale − 1
    double sigma_c = 0;
    /// Per i, per j ≤ n − i, the coefficients of T_i(û)·T_j(v̂) in q_0 … q_n side by side
    /// (zero where i + j > limit(k), and in the lanes past n: pencil_lanes(n), roots/pencil_sum).
    std::vector<double> t;
  };
  int tiles_ = 0;                                   ///< per side
  /// A line crossing Π at (u, v) takes tile (⌊(u − grid_u0)·grid_u_scale⌋, ⌊(v − grid_v0)·grid_v_scale⌋).
  double grid_u0_ = 0, grid_u_scale_ = 1, grid_v0_ = 0, grid_v_scale_ = 1;
  std::vector<Tile> tile_;                          ///< [iv·tiles + iu]
  /// What locate reads, copied for pencil_locate (set with valid_).
  PencilFrame frame_;
};

}  // namespace zs
