#include "roots/pencil.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace zs {
namespace {

/// A query belongs to the pencil when its direction is within this angle (radians, as a sine)
/// of the pencil's line through its origin. Shadow rays toward the light miss it by rounding
/// (~1e-16 relative); the guard only turns away rays meant for another light or no light.
constexpr double line_tolerance = 1e-9;

/// The highest i + j of the fit kept for q_k.
int limit(LinePencil::Kind kind, int n, int k) { return kind == LinePencil::Kind::point ? n : n - k; }

}  // namespace

LinePencil::LinePencil(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi,
                       double sphere_radius, Kind kind, const glm::dvec3& at, EvalStats& stats)
    : n_(field.degree()), kind_(kind) {
  if (n_ < 1 || n_ > RayPolynomial::max_degree) return;
  const bool sphere = sphere_radius > 0;
  centre_ = sphere ? glm::dvec3(0) : 0.5 * (lo + hi);
  const double radius = sphere ? sphere_radius : 0.5 * glm::length(hi - lo);
  if (!(radius > 0) || !std::isfinite(radius)) return;
  glm::dvec3 e = kind == Kind::point ? centre_ - at : at;
  const double length = glm::length(e);
  if (!(length > 0) || !std::isfinite(length)) return;
  normal_ = e / length;
  if (kind == Kind::point) {
    point_ = at;
    e_length_ = length;
  } else {
    e = radius * normal_;  // σ then runs over about [−1, 1] across the bounds
    e_length_ = radius;
  }
  // a, b: completed from the coordinate axis least aligned with ê.
  const glm::dvec3 n = glm::abs(normal_);
  const glm::dvec3 axis = n.x <= n.y && n.x <= n.z ? glm::dvec3(1, 0, 0)
                          : n.y <= n.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  a_ = glm::normalize(glm::cross(normal_, axis));
  b_ = glm::cross(normal_, a_);

  // The rectangle of Π crossed by the pencil's lines through the bounds.
  double u_lo = 0, u_hi = 0, v_lo = 0, v_hi = 0;
  if (sphere) {
    // A direction projects the ball onto its disc; a point outside it, by its tangent cone,
    // onto the disc of radius r·D/√(D² − r²).
    double w = radius;
    if (kind == Kind::point) {
      if (!(length > radius)) return;
      w = radius * length / std::sqrt((length - radius) * (length + radius));
    }
    u_lo = v_lo = -w;
    u_hi = v_hi = w;
  } else {
    u_lo = v_lo = std::numeric_limits<double>::infinity();
    u_hi = v_hi = -std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 x(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
      glm::dvec3 r = x - centre_;
      if (kind == Kind::point) {
        // Central projection from L: the box is convex, so its lines cross Π inside the hull
        // of the corners' images — when every corner lies in front of L.
        const double h = glm::dot(x - at, normal_);
        if (!(h > 0)) return;
        r = (x - at) * (length / h);
      }
      const double u = glm::dot(r, a_), v = glm::dot(r, b_);
      u_lo = std::min(u_lo, u);
      u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v);
      v_hi = std::max(v_hi, v);
    }
  }
  const double spread = 0.5 * std::max(u_hi - u_lo, v_hi - v_lo) / radius;
  if (!(std::pow(spread, n_) <= max_amplification)) return;
  // A margin so that rounding never puts a line through the bounds outside the fit; a flat
  // box seen edge-on still gets a rectangle.
  const double margin = 1e-3 * radius;
  u_lo -= margin;
  u_hi += margin;
  v_lo -= margin;
  v_hi += margin;
  AffineRays rays;
  rays.o0 = centre_;
  rays.ou = a_;
  rays.ov = b_;
  rays.d0 = e;
  if (kind == Kind::point) {
    rays.du = a_;
    rays.dv = b_;
  }
  const CoherentRestriction fit(field, rays, u_lo, u_hi, v_lo, v_hi, 0.0, stats);
  if (!fit.valid()) return;
  u0_ = u_lo;
  u_scale_ = 2 / (u_hi - u_lo);
  v0_ = v_lo;
  v_scale_ = 2 / (v_hi - v_lo);
  for (int k = 0; k <= n_; ++k) {
    const int top = limit(kind_, n_, k);
    for (int i = 0; i <= top; ++i)
      for (int j = 0; j <= top - i; ++j) t_.push_back(fit.chebyshev(k, i, j));
  }
  valid_ = true;
}

bool LinePencil::restrict(const RayQuery& q, RayPolynomial& p) const {
  const double span = q.t1 - q.t0;
  if (!valid_ || !(span > 0)) return false;
  const glm::dvec3& d = q.direction;
  const double dn = glm::dot(d, normal_);
  double u, v, sigma0;  // where the line crosses Π, and σ at the query's t = 0
  if (kind_ == Kind::point) {
    // The line through L and the origin: it holds the origin exactly, whatever the rounding of
    // the query's direction.
    const glm::dvec3 r = q.origin - point_;
    const glm::dvec3 off = glm::cross(d, r);
    if (!(glm::dot(off, off) <= line_tolerance * line_tolerance * glm::dot(d, d) * glm::dot(r, r)))
      return false;
    // Everything else from the origin's offset from the centre, never from r: a light D away
    // rounds r by ε·D, which would move the origin along its line by that much.
    const glm::dvec3 oc = q.origin - centre_;
    const double along = glm::dot(oc, normal_);  // h − |e|, h = (o − L)·ê
    const double h = e_length_ + along;
    if (!(h > 0)) return false;
    const double scale = e_length_ / h;  // m − L = (o − L)·|e|/h, and e ⟂ a, b
    u = glm::dot(oc, a_) * scale;
    v = glm::dot(oc, b_) * scale;
    sigma0 = along / e_length_;
  } else {
    const glm::dvec3 off = glm::cross(d, normal_);
    if (!(glm::dot(off, off) <= line_tolerance * line_tolerance * glm::dot(d, d))) return false;
    const glm::dvec3 r = q.origin - centre_;
    u = glm::dot(r, a_);
    v = glm::dot(r, b_);
    sigma0 = glm::dot(r, normal_) / e_length_;
  }
  const double uh = (u - u0_) * u_scale_ - 1, vh = (v - v0_) * v_scale_ - 1;
  if (!(std::abs(uh) <= 1 && std::abs(vh) <= 1)) return false;
  constexpr int cap = RayPolynomial::max_degree + 1;
  double tu[cap], tv[cap];
  chebyshev_values(uh, n_, tu);
  chebyshev_values(vh, n_, tv);
  double* c = p.c.data();
  const double* t = t_.data();
  for (int k = 0; k <= n_; ++k) {
    const int top = limit(kind_, n_, k);
    double s = 0;
    for (int i = 0; i <= top; ++i) {
      double row = 0;
      for (int j = 0; j <= top - i; ++j) row += *t++ * tv[j];
      s += row * tu[i];
    }
    c[k] = s;
  }
  // σ = σ0 + t·(d·ê)/|e| along the query; the solvers want s ∈ [0, 1] over [t0, t1].
  const double rate = dn / e_length_;
  if (!shift_and_scale(c, n_, sigma0 + q.t0 * rate, span * rate)) return false;
  p.t0 = q.t0;
  p.span = span;
  trim_restriction(p, n_);
  return true;
}

}  // namespace zs
