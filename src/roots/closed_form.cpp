// Closed-form roots of polynomials of degree ≤ 4 — the stable quadratic, the trigonometric /
// Cardano cubic and Ferrari's quartic — polished by Newton steps on the polynomial itself, which
// is what makes them usable in double (POV-Ray polishes the same way, in its polysolve).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "roots/polynomial.h"

namespace zs {
namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

/// A discriminant `disc` computed from terms of magnitude `scale` is zero within its rounding.
bool noise_zero(double disc, double scale) { return std::abs(disc) <= 64 * eps * scale; }

/// Real roots of a·x² + b·x + c (a ≠ 0) by the cancellation-free q form; a discriminant that is
/// negative within its rounding is a double root.
void quadratic(double a, double b, double c, std::vector<double>& out) {
  double disc = b * b - 4 * a * c;
  if (disc < 0) {
    if (!noise_zero(disc, b * b + std::abs(4 * a * c))) return;
    disc = 0;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0) {  // b = 0 and disc = 0, so c = 0: a double root at 0
    out.push_back(0);
    return;
  }
  out.push_back(q / a);
  out.push_back(c / q);
}

/// Real roots of x³ + a·x² + b·x + c.
void cubic(double a, double b, double c, std::vector<double>& out) {
  // x = y − a/3: y³ + p·y + q.
  const double shift = a / 3;
  const double p = b - a * shift;
  const double q = c - b * shift + 2 * shift * shift * shift;
  const double half_q = q / 2, third_p = p / 3;
  const double disc = half_q * half_q + third_p * third_p * third_p;
  const double scale = half_q * half_q + std::abs(third_p * third_p * third_p);
  if (scale == 0) {  // p = q = 0: a triple root
    out.push_back(-shift);
    return;
  }
  if (noise_zero(disc, scale * 1e4)) {
    // A double root: y = 3q/p (simple) and −3q/(2p) (double); p ≠ 0 here unless q = 0 too.
    if (p == 0) {
      out.push_back(-shift);
      return;
    }
    out.push_back(3 * q / p - shift);
    out.push_back(-1.5 * q / p - shift);
    return;
  }
  if (disc > 0) {
    // One real root (Cardano), in the form without cancellation: u = ∛(−q/2 − sign(q)·√disc).
    const double u = std::cbrt(-half_q - std::copysign(std::sqrt(disc), half_q));
    out.push_back((u == 0 ? 0 : u - third_p / u) - shift);
    return;
  }
  // Three real roots: y = 2√(−p/3)·cos(φ/3 − 2πk/3), cos φ = (3q/2p)·√(−3/p).
  const double r = 2 * std::sqrt(-third_p);
  const double cos_phi = std::clamp(half_q / (third_p * std::sqrt(-third_p)), -1.0, 1.0);
  const double phi = std::acos(cos_phi) / 3;
  for (int k = 0; k < 3; ++k) out.push_back(r * std::cos(phi - 2 * std::numbers::pi * k / 3) - shift);
}

/// Real roots of x⁴ + a·x³ + b·x² + c·x + d (Ferrari: depress, resolvent cubic, two quadratics).
void quartic(double a, double b, double c, double d, std::vector<double>& out) {
  // x = y − a/4: y⁴ + p·y² + q·y + r.
  const double s = a / 4;
  const double s2 = s * s;
  const double p = b - 6 * s2;
  const double q = c - 2 * b * s + 8 * s2 * s;
  const double r = d - c * s + b * s2 - 3 * s2 * s2;
  const size_t first = out.size();
  const double q_scale = std::abs(c) + 2 * std::abs(b * s) + 8 * std::abs(s2 * s);
  if (std::abs(q) <= 64 * eps * q_scale) {
    // Biquadratic: z = y², z² + p·z + r = 0.
    std::vector<double> z;
    quadratic(1, p, r, z);
    for (double zi : z) {
      if (zi < 0 && std::abs(zi) <= 64 * eps * (std::abs(p) + std::sqrt(std::abs(r)))) zi = 0;
      if (zi < 0) continue;
      const double y = std::sqrt(zi);
      out.push_back(y);
      out.push_back(-y);
    }
  } else {
    // (y² + p/2 + m)² = 2m·(y − q/(4m))² for a root m > 0 of
    // m³ + p·m² + (p²/4 − r)·m − q²/8 = 0 (there is one: the cubic is −q²/8 < 0 at m = 0).
    std::vector<double> ms;
    cubic(p, p * p / 4 - r, -q * q / 8, ms);
    double m = 0;
    for (double mi : ms) m = std::max(m, mi);
    if (!(m > 0)) return;
    const double w = std::sqrt(2 * m);
    const double k = q / (2 * w);
    quadratic(1, -w, p / 2 + m + k, out);
    quadratic(1, w, p / 2 + m - k, out);
  }
  for (size_t i = first; i < out.size(); ++i) out[i] -= s;
}

}  // namespace

std::vector<double> closed_form_roots(const RayPolynomial& poly, int polish) {
  std::vector<double> roots;
  const int n = poly.degree;
  const auto& c = poly.c;
  switch (n) {
    case 0:
      break;
    case 1:
      roots.push_back(-c[0] / c[1]);
      break;
    case 2:
      quadratic(c[2], c[1], c[0], roots);
      break;
    case 3:
      cubic(c[2] / c[3], c[1] / c[3], c[0] / c[3], roots);
      break;
    case 4:
      quartic(c[3] / c[4], c[2] / c[4], c[1] / c[4], c[0] / c[4], roots);
      break;
    default:
      return roots;  // not served: the registry limits closed-form to degree 4
  }
  for (double& x : roots) {
    for (int it = 0; it < polish; ++it) {
      const double f = poly(x), df = poly.derivative(x);
      if (f == 0 || df == 0) break;
      const double next = x - f / df;
      if (!std::isfinite(next) || std::abs(poly(next)) > std::abs(f)) break;  // no better
      x = next;
    }
  }
  return roots;
}

std::optional<Root> ClosedFormFinder::first_root(const RayQuery& q, EvalStats& stats) const {
  auto poly = restrict_to_ray(q, stats);
  if (!poly) return std::nullopt;
  const RayPolynomial& p = *poly;
  if (p.c[0] == 0) return Root{p.t0, 0};
  if (p.degree > 4) return std::nullopt;
  const std::vector<double> roots = closed_form_roots(p, polish_);
  stats.refine_iterations += static_cast<uint64_t>(polish_) * roots.size();
  double best = std::numeric_limits<double>::infinity();
  for (double s : roots)
    if (s >= 0 && s <= 1 && s < best) best = s;
  if (!(best <= 1)) return std::nullopt;
  ++stats.brackets;
  // An error estimate from one Newton step's size (|P| plus its rounding, over |P′|), capped:
  // at a double root P′ vanishes and the estimate says nothing.
  const double slope = std::abs(p.derivative(best));
  double e = (std::abs(p(best)) + p.error_bound(best)) / std::max(slope, 1e-300);
  e = std::min(e, 1e-6);
  const double s0 = std::max(0.0, best - e);
  return Root{p.t_of(s0), (std::min(1.0, best + e) - s0) * p.span};
}

bool ClosedFormFinder::any_root(const RayQuery& q, EvalStats& stats) const {
  return first_root(q, stats).has_value();
}

}  // namespace zs
