// roots/coherent: SURFER's ray-coherent restriction (jsurf's
// TransformedPolynomialRowSubstitutor; docs/architecture.md §7) for a family of rays that depend affinely on two image
// coordinates — a camera's primary rays. Once per image the field is restricted to (n+1)² rays
// of the family and each coefficient is interpolated as a polynomial in (u, v); once per image
// row the v-dependence is summed out; once per pixel a ray's univariate polynomial costs
// (n+1)² multiply-adds and a Taylor shift instead of a whole Jet evaluation of the tape.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "core/stats.h"
#include "expr/expr.h"
#include "roots/pencil_sum.h"
#include "roots/restrict.h"

namespace zs {

/// Rays x(u, v, τ) = origin(u, v) + τ·direction(u, v), origin and direction affine in (u, v).
/// A pinhole camera has a fixed origin; an orthographic one a fixed direction.
struct AffineRays {
  glm::dvec3 o0{0}, ou{0}, ov{0};  ///< origin = o0 + u·ou + v·ov
  glm::dvec3 d0{0}, du{0}, dv{0};  ///< direction = d0 + u·du + v·dv (not unit)

  glm::dvec3 origin(double u, double v) const { return o0 + u * ou + v * ov; }
  glm::dvec3 direction(double u, double v) const { return d0 + u * du + v * dv; }
};

/// The restriction of a polynomial field f of degree n to every ray of an AffineRays family
/// with (u, v) in [u0, u1] × [v0, v1]: g(σ) = f(origin + (τc + σ)·direction) = Σ q_k(u, v) σ^k.
/// Each q_k has degree ≤ n in u and in v, so its tensor Chebyshev interpolant at (n+1)² nodes
/// is q_k itself up to rounding (times the Lebesgue constants, ≈ 2–3 per variable for n ≤ 16).
/// Immutable after construction; shared by all threads.
class CoherentRestriction {
 public:
  static constexpr int cap = RayPolynomial::max_degree + 1;

  /// The lanes of k a row keeps per term (roots/pencil_sum), for every degree.
  static constexpr int row_lanes = pencil_lanes(RayPolynomial::max_degree);

  /// Coefficients of q_k(·, v) in the Chebyshev basis of u, for one v (one image row), the k
  /// of one T_i side by side so that a pixel sums them in vector lanes.
  struct Row {
    double v = 0;
    /// c[i·pencil_lanes(n) + k] (zero for k > n).
    alignas(64) std::array<double, cap * row_lanes> c;
  };

  /// Restricts `field` (a polynomial of degree 1…max_degree) to the (n+1)² node rays; τc is the
  /// expansion point (choose it inside the object, so σ stays small over its bounds). `valid()`
  /// is false when a node's coefficients were not finite.
  CoherentRestriction(const expr::Tape& field, const AffineRays& rays, double u0, double u1,
                      double v0, double v1, double tau_c, EvalStats& stats);

  bool valid() const { return valid_; }
  int degree() const { return n_; }
  double tau_c() const { return tau_c_; }
  const AffineRays& rays() const { return rays_; }
  /// The coefficient of T_i(û)·T_j(v̂) in q_k (0 ≤ k, i, j ≤ degree), for restrictions that
  /// evaluate the fit their own way (roots/pencil).
  double chebyshev(int k, int i, int j) const {
    const int m = n_ + 1;
    return t_[static_cast<size_t>((k * m + i) * m + j)];
  }

  /// The row at v: (n+1)³ multiply-adds, (n+1)² of them side by side in vector lanes.
  void row(double v, Row& out) const;
  /// The coefficients of g(σ) = Σ q[k] σ^k for the ray (u, row.v): (n+1)² multiply-adds, all
  /// k at once in vector lanes (q holds pencil_lanes(n) values).
  void coefficients(const Row& row, double u, double* q) const;
  /// The ray (u, row.v) on τ ∈ [τ0, τ0 + τ_span] as the solvers' polynomial in s ∈ [0, 1]
  /// (p.t0 = 0, p.span = t_span: the caller's t = τ·|direction|): the coefficients, a Taylor
  /// shift to τ0 and a rescaling, then the same trimming as restrict_to_ray. False when a
  /// coefficient is not finite.
  bool restrict(const Row& row, double u, double tau0, double tau_span, double t_span,
                RayPolynomial& p) const;
  /// restrict for up to pencil_max_lines rays of one row, in vector lanes (roots/pencil_sum's
  /// row_lines): ok[l] and *p[l] as restrict(row, u[l], tau0[l], tau_span[l], t_span[l], *p[l])
  /// leaves them, the same bits.
  void restrict_many(const Row& row, int count, const double* u, const double* tau0,
                     const double* tau_span, const double* t_span, RayPolynomial* const* p,
                     bool* ok) const;

 private:
  int n_ = 0;
  bool valid_ = false;
  double u0_, u_scale_, v0_, v_scale_;  ///< û = (u − u0)·u_scale − 1 ∈ [−1, 1]
  double tau_c_ = 0;
  AffineRays rays_;
  std::vector<double> t_;  ///< t_[(k·(n+1) + i)·(n+1) + j]: coefficient of T_i(û)·T_j(v̂) in q_k
  /// The same by j, then i, the k side by side: by_j_[(j·(n+1) + i)·pencil_lanes(n) + k] (zero
  /// for k > n), so that a row is one lane_sums over j.
  std::vector<double> by_j_;
};

/// T_0(x) … T_n(x) into t[0..n] by the three-term recurrence (stable for |x| ≤ 1). Inline, so
/// that a caller with a fixed degree gets the loop unrolled.
inline void chebyshev_values(double x, int n, double* t) {
  t[0] = 1;
  if (n >= 1) t[1] = x;
  for (int i = 2; i <= n; ++i) t[i] = 2 * x * t[i - 1] - t[i - 2];
}

/// Rewrites g(σ) = Σ c[k] σ^k (k ≤ n) in place as the coefficients of g(shift + span·s) in s:
/// a Taylor shift by repeated synthetic division (Horner), then a rescaling. False when a
/// coefficient is not finite. Inline, as chebyshev_values.
inline bool shift_and_scale(double* c, int n, double shift, double span) {
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k) c[k] += shift * c[k + 1];
  double scale = 1;
  bool finite = true;
  for (int k = 0; k <= n; ++k) {
    c[k] *= scale;
    finite &= std::isfinite(c[k]);
    scale *= span;
  }
  return finite;
}

/// p.c and p.degree as shift_and_scale of c[0..n], then trim_restriction(p, n), would leave
/// them (the same bits; false, p unchanged, when a coefficient is not finite), with the degree
/// fixed at compile time for n ≤ 8 (roots/fixed_degree) and the coefficients in registers
/// throughout rather than in the caller's memory.
bool shifted_restriction(const double* c, int n, double shift, double span, RayPolynomial& p);

/// Lane l of pencil_lines' or row_lines' output (c, degrees) as shifted_restriction would leave
/// it in p.c and p.degree; false, p unchanged, when one of its coefficients was not finite.
inline bool lane_restriction(const double* c, const double* degrees, int l, RayPolynomial& p) {
  const int degree = static_cast<int>(degrees[l]);
  if (degree < 0) return false;
  for (int k = 0; k <= RayPolynomial::max_degree; ++k)
    p.c[static_cast<size_t>(k)] = k <= degree ? c[k * pencil_max_lines + l] : 0.0;
  p.degree = degree;
  return true;
}

/// A part [near, far] of a ray's line, in a distance u along it (CandidateSpans).
struct DistanceSpan {
  double near = 0, far = 0;
};

/// Parts of a ray outside which it has no root of an object: spans of a distance u along the
/// ray's line, disjoint, with the ray's world t (a query's t + t_offset) = t_at_zero +
/// t_per_unit·u. A camera's spans measure u from the eye along the ray (t = u); a light's from
/// the light back along it (t = D − u/|direction| for a light at world t = D).
struct CandidateSpans {
  std::span<const DistanceSpan> spans;
  double t_at_zero = 0, t_per_unit = 1;
};

/// Something that can hand a polynomial strategy its restriction without a Jet evaluation —
/// for the ray a query describes, in the query's own frame (t measured from query.origin) —
/// or tell any strategy where on the ray its roots can be.
class PolynomialSource {
 public:
  virtual ~PolynomialSource() = default;
  /// Where on the query's ray the object can have roots (render/brick_spans: the occupied
  /// bricks a camera ray or a shadow ray toward a point light can meet); nullopt when the
  /// source does not know.
  virtual std::optional<CandidateSpans> candidate_spans(const RayQuery& /*query*/) const {
    return std::nullopt;
  }
  /// The restriction of the query's field to [query.t0, query.t1], or false to fall back to
  /// the Jet evaluation.
  virtual bool restrict(const RayQuery& query, RayPolynomial& p) const = 0;
  /// Sources that give the same non-null key restrict together: restrict_many of the first of
  /// a run of them takes the whole run. Null, the default: one query at a time.
  virtual const void* restrict_key() const { return nullptr; }
  /// ok[i] = sources[i]->restrict(*queries[i], *out[i]) for a run of up to max_restrict_many
  /// sources of this one's restrict_key (sources[0] == this), with the same bits; a source may
  /// do them together (a pencil's lines, a camera row's pixels: in vector lanes). A source's
  /// restrict reads nothing that found writes, so a caller may restrict a packet's rays before
  /// it searches any of them.
  virtual void restrict_many(const PolynomialSource* const* sources, const RayQuery* const* queries,
                             int count, RayPolynomial* const* out, bool* ok) const {
    for (int i = 0; i < count; ++i) ok[i] = sources[i]->restrict(*queries[i], *out[i]);
  }
  static constexpr int max_restrict_many = 8;
  /// The first root the strategy found on the query this source restricted (none: a miss), so
  /// that a source serving neighbouring rays in turn can hint where the next one lies.
  virtual void found(const RayQuery& /*query*/, const std::optional<Root>& /*root*/) const {}
};

}  // namespace zs
