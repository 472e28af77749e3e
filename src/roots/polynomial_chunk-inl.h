// roots/polynomial_chunk-inl.h: one vector of a PolynomialLanes' lanes (Chunk) — Horner's rule
// and the rounding bounds, the Bernstein form and its verdicts, de Casteljau's halving, the
// certificates on [0, 1] and the interior samples — and Illinois in lanes (refine) with what a
// chunk ends with (ChunkResult, store): what roots/polynomial_wide.cpp's hinted root,
// certificates and isolation are built of. Each operation is the scalar one per lane, in its
// order (roots/polynomial_wide.h). Included once per target by that file's foreach_target pass
// (and by it alone), hence Highway's toggled include guard instead of #pragma once.
#if defined(ZS_ROOTS_POLYNOMIAL_CHUNK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef ZS_ROOTS_POLYNOMIAL_CHUNK_INL_H_
#undef ZS_ROOTS_POLYNOMIAL_CHUNK_INL_H_
#else
#define ZS_ROOTS_POLYNOMIAL_CHUNK_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "roots/exclusion.h"
#include "roots/fixed_degree.h"
#include "roots/polynomial.h"
#include "roots/polynomial_wide.h"

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace polynomial_chunk {
namespace {  // its one includer's, as they were there

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::CappedTag<double, PolynomialLanes::lanes>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

constexpr int cap = RayPolynomial::max_degree + 1;

/// A Bernstein form's verdict per lane: every coefficient beyond the clearance and no sign
/// change (`none`: no root), or exactly one (`one`: one simple root).
struct Verdict {
  M none, one;
};

/// One vector of lanes [l0, l0 + Lanes(d)) of a PolynomialLanes.
class Chunk {
 public:
  Chunk(const PolynomialLanes& p, size_t l0) : n_(p.degree) {
    for (int k = 0; k <= n_; ++k) c_[k] = hn::LoadU(d_, &p.c[k][l0]);
    // Zeros past n_, what GCC cannot see set being set: only those (a `= {}` of all of c_ ran
    // as a rep stos before the loads, a sixth of any_chunk's own time on a cubic's shadows).
    for (int k = n_ + 1; k < cap; ++k) c_[k] = hn::Zero(d_);
  }

  /// RayPolynomial::operator(): Horner's rule.
  V operator()(V s) const {
    V r = c_[n_];
    for (int k = n_ - 1; k >= 0; --k) r = hn::Add(hn::Mul(r, s), c_[k]);
    return r;
  }

  /// operator() and error_bound at the points s[0..size), the same operations for each, the
  /// chains of the points interleaved.
  template <int B>
  HWY_INLINE void values_and_bounds(const double* s, int size, V* v, V* bound) const {
    V x[B], ax[B], m[B];
    for (int i = 0; i < B; ++i) {
      x[i] = hn::Set(d_, s[i < size ? i : 0]);
      ax[i] = hn::Abs(x[i]);
      v[i] = c_[n_];
      m[i] = hn::Abs(c_[n_]);
    }
    for (int k = n_ - 1; k >= 0; --k) {
      const V a = hn::Abs(c_[k]);
      for (int i = 0; i < B; ++i) {
        v[i] = hn::Add(hn::Mul(v[i], x[i]), c_[k]);
        m[i] = hn::Add(hn::Mul(m[i], ax[i]), a);
      }
    }
    for (int i = 0; i < B; ++i) bound[i] = scaled_bound(m[i]);
  }

  /// RayPolynomial::error_bound.
  V error_bound(V s) const {
    const V as = hn::Abs(s);
    V m = hn::Abs(c_[n_]);
    for (int k = n_ - 1; k >= 0; --k) m = hn::Add(hn::Mul(m, as), hn::Abs(c_[k]));
    return scaled_bound(m);
  }

  /// error_bound from m = Σ|c_k|·|s|^k (by Horner's rule).
  V scaled_bound(V m) const {
    constexpr double u = std::numeric_limits<double>::epsilon() / 2;
    const double n = 2.0 * n_ + 1;
    const double gamma = n * u / (1 - n * u);
    return hn::Add(hn::Mul(hn::Set(d_, 2 * gamma), m),
                   hn::Set(d_, std::numeric_limits<double>::min()));
  }

  /// certain_bernstein_variations(P(b·u)) == 1: the coefficients scaled by b^k, converted as
  /// bernstein_form does, every one beyond the clearance (b_0 beyond 0) and one sign change.
  M one_certain_variation(V b) const {
    V scaled[cap];
    scaled[0] = c_[0];
    V power = hn::Set(d_, 1.0);
    for (int k = 1; k <= n_; ++k) {
      power = hn::Mul(power, b);
      scaled[k] = hn::Mul(c_[k], power);
    }
    return certain_variations(scaled).one;
  }

  /// certain_variations(bernstein_form(P)) of the coefficients c[0..n] per lane, as 0 and 1.
  Verdict certain_variations(const V* c) const {
    V bern[cap];
    const V clear = bernstein(c, bern);
    return judge(bern, clear, true);
  }

  /// bernstein_form's coefficients bern[0..n] of c[0..n] per lane; returns their clearance
  /// (BernsteinForm::clear: Σ|c_k| in k's order).
  V bernstein(const V* c, V* bern) const {
    V sum = hn::Zero(d_);
    for (int i = 0; i <= n_; ++i) {
      const double* w = bernstein_weights(n_, i);
      V s = hn::Zero(d_);
      for (int j = 0; j <= i; ++j) s = hn::Add(s, hn::Mul(hn::Set(d_, w[j]), c[j]));
      bern[i] = s;
      sum = hn::Add(sum, hn::Abs(c[i]));
    }
    // bernstein_clearance(factor, sum)
    return hn::Add(hn::Mul(hn::Set(d_, bernstein_clearance_factor(n_)), sum),
                   hn::Set(d_, std::numeric_limits<double>::min()));
  }

  /// A leaf of the isolation judged as isolate (roots/exclusion) judges it: every coefficient
  /// of bern[0..n] beyond `clear` (b_0, on a leaf starting at 0, beyond 0) and no sign change
  /// (`none`) or exactly one (`one`). The changes are tracked in masks (any, two or more): a
  /// mask operation takes a cycle where adding to a vector of counts took four a coefficient,
  /// the chain most of isolate's own time went to.
  Verdict judge(const V* bern, V clear, bool at_zero) const {
    const V zero = hn::Zero(d_);
    M certain = hn::Gt(hn::Abs(bern[0]), at_zero ? zero : clear);
    M negative = hn::Lt(bern[0], zero);
    M any = hn::FirstN(d_, 0), two = any;
    for (int i = 1; i <= n_; ++i) {
      certain = hn::And(certain, hn::Gt(hn::Abs(bern[i]), clear));
      const M next = hn::Lt(bern[i], zero);
      const M flip = hn::Xor(next, negative);
      negative = next;
      two = hn::Or(two, hn::And(flip, any));
      any = hn::Or(any, flip);
    }
    return Verdict{hn::AndNot(any, certain), hn::And(certain, hn::AndNot(two, any))};
  }

  /// exclusion's halve: de Casteljau at ½ of b[0..n], the left half into `left`, the right
  /// half into `right`; per degree (roots/fixed_degree), as exclusion's kernels are, so the
  /// triangle stays in registers (the generic loop's stores and reloads were most of the
  /// isolation's time).
  void halve(const V* b, V* left, V* right) const {
    with_every_degree(n_, [&](auto n) { halve_kernel<n()>(b, left, right); });
  }

  /// halve for degree N (N > 0: fixed, the loops unrolled) or n_ (N = 0), the same operations
  /// in the same order either way.
  template <int N>
  HWY_INLINE void halve_kernel(const V* b, V* left, V* right) const {
    constexpr int size = N > 0 ? N + 1 : cap;
    const int n = N > 0 ? N : n_;
    const V half = hn::Set(d_, 0.5);
    V w[size] = {};  // zeros past n: what GCC cannot see set is set
    for (int i = 0; i <= n; ++i) w[i] = b[i];
    left[0] = w[0];
#pragma GCC unroll 16
    for (int level = 1; level <= n; ++level) {
#pragma GCC unroll 16
      for (int i = 0; i <= n - level; ++i) w[i] = hn::Mul(half, hn::Add(w[i], w[i + 1]));
      left[level] = w[0];
    }
    for (int i = 0; i <= n; ++i) right[i] = w[i];
  }

  /// SturmFinder::solve's certificates on [0, 1]: `none` when the Bernstein coefficients
  /// certainly share a sign; `crossing` when P(0) and P(1) certainly differ in sign (a root,
  /// for a shadow ray), and `one` when moreover the coefficients certainly change sign once (the
  /// only root, for a camera ray). P(1) in `p_end`.
  /// The Bernstein form goes to `bern` and its clearance to `clear`, and the verdict on [0, 1]
  /// as a leaf of the isolation (certain, at most one change) to `decided`.
  void certificates(M& none, M& crossing, M& one, V& p_end, V* bern, V& clear,
                    M& decided) const {
    const V zero = hn::Zero(d_), unit = hn::Set(d_, 1.0);
    clear = bernstein(c_, bern);
    const Verdict verdict = judge(bern, clear, true);
    decided = hn::Or(verdict.none, verdict.one);
    none = verdict.none;
    p_end = (*this)(unit);
    crossing = hn::AndNot(none, hn::Xor(hn::Lt(c_[0], zero), hn::Lt(p_end, zero)));
    crossing = hn::AndNot(hn::Eq(p_end, zero), crossing);
    crossing = hn::And(crossing, hn::Gt(hn::Abs(c_[0]), error_bound(zero)));
    crossing = hn::And(crossing, hn::Gt(hn::Abs(p_end), error_bound(unit)));
    one = hn::And(crossing, verdict.one);
  }

  /// interior_sign_change for the lanes of `open`: the lanes where it finds a root, with the
  /// samples each lane tried in `tried` (added to it). The same points in the same order; a
  /// lane stops at its first sign change.
  /// The samples are evaluated a block at a time, their Horner chains side by side (one after
  /// another, each waited on its own chain's latency), and judged in order.
  unsigned interior_sign_changes(unsigned open, int* tried) const {
    const V zero = hn::Zero(d_);
    const uint8_t open_bits[8] = {static_cast<uint8_t>(open)};
    const M negative = hn::Lt(c_[0], zero);
    M searching = hn::And(hn::LoadMaskBits(d_, open_bits), hn::Gt(hn::Abs(c_[0]), error_bound(zero)));
    M found = hn::FirstN(d_, 0);
    V count = zero;
    constexpr int block = 4;
    for (int first = 0; first < interior_sample_count; first += block) {
      if (hn::AllFalse(d_, searching)) break;
      const int size = std::min(block, interior_sample_count - first);
      V v[block], bound[block];
      values_and_bounds<block>(&interior_samples[static_cast<size_t>(first)], size, v, bound);
      for (int i = 0; i < size; ++i) {
        count = hn::Add(count, hn::IfThenElseZero(searching, hn::Set(d_, 1.0)));
        const M change = hn::And(searching, hn::And(hn::Xor(hn::Lt(v[i], zero), negative),
                                                    hn::Gt(hn::Abs(v[i]), bound[i])));
        found = hn::Or(found, change);
        searching = hn::AndNot(change, searching);
      }
    }
    alignas(64) double counts[8];
    hn::Store(count, d_, counts);
    for (size_t l = 0; l < lanes(); ++l) tried[l] += static_cast<int>(counts[l]);
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d_, found, bits);
    return bits[0];
  }

  size_t lanes() const { return hn::Lanes(d_); }
  int degree() const { return n_; }
  const D& tag() const { return d_; }
  V c0() const { return c_[0]; }

 private:
  D d_;
  int n_;
  V c_[cap];  // set in full by the constructor
};

/// refine_detail::same_sign, per lane.
M same_sign(V g, V reference) {
  const D d;
  return hn::Not(hn::Xor(hn::Lt(g, hn::Zero(d)), hn::Lt(reference, hn::Zero(d))));
}

/// What a chunk's lanes end with.
struct ChunkResult {
  V a, b, ga, gb;
  V iterations;
  M root, scalar;  ///< `root`: a, b, ga, gb are the bracket; `scalar`: hand the lane back
};

/// illinois (roots/refine.h) on the lanes of `live`, each from its own bracket, with
/// options {tolerance, sign_change_refine_budget}.
void refine(const Chunk& p, M live, V tolerance, ChunkResult& r) {
  const D& d = p.tag();
  const V zero = hn::Zero(d);
  // settle_before_interpolating: an exact end is the root; a non-finite end the scalar path's.
  const M exact_a = hn::And(live, hn::Eq(r.ga, zero));
  r.b = hn::IfThenElse(exact_a, r.a, r.b);
  r.gb = hn::IfThenElse(exact_a, r.ga, r.gb);
  const M exact_b = hn::AndNot(exact_a, hn::And(live, hn::Eq(r.gb, zero)));
  r.a = hn::IfThenElse(exact_b, r.b, r.a);
  r.ga = hn::IfThenElse(exact_b, r.gb, r.ga);
  live = hn::AndNot(hn::Or(exact_a, exact_b), live);
  const M nonfinite = hn::And(live, hn::Not(hn::And(hn::IsFinite(r.ga), hn::IsFinite(r.gb))));
  r.scalar = hn::Or(r.scalar, nonfinite);
  live = hn::AndNot(nonfinite, live);
  // stop_width: max(tolerance, resolution(a, b)).
  const V resolution = hn::Mul(hn::Set(d, 2 * std::numeric_limits<double>::epsilon()),
                               hn::Max(hn::Abs(r.a), hn::Abs(r.b)));
  const V tol = hn::IfThenElse(hn::Lt(tolerance, resolution), resolution, tolerance);
  // x/2 is x·½ exactly (both the correctly rounded half), and a vector multiply costs a
  // fraction of a vector division: the halvings below multiply.
  const V half = hn::Set(d, 0.5);
  const V margin = hn::Mul(tol, half);
  V fa = r.ga, fb = r.gb;
  M moved_a = hn::FirstN(d, 0), moved_b = hn::FirstN(d, 0);
  for (long iterations = 0;; ++iterations) {
    live = hn::And(live, hn::Gt(hn::Sub(r.b, r.a), tol));
    if (hn::AllFalse(d, live)) break;
    if (iterations == sign_change_refine_budget) {
      r.scalar = hn::Or(r.scalar, live);  // the scalar path counts the budget used up
      break;
    }
    const V width = hn::Sub(r.b, r.a);
    V c = hn::Add(r.a, hn::Mul(width, hn::Div(fa, hn::Sub(fa, fb))));
    const V midpoint = hn::Add(r.a, hn::Mul(width, half));
    c = hn::IfThenElse(hn::IsFinite(c), c, midpoint);
    // std::clamp(c, a + margin, b − margin).
    const V low = hn::Add(r.a, margin), high = hn::Sub(r.b, margin);
    c = hn::IfThenElse(hn::Lt(c, low), low, hn::IfThenElse(hn::Lt(high, c), high, c));
    const M inside = hn::And(hn::Gt(c, r.a), hn::Lt(c, r.b));
    c = hn::IfThenElse(inside, c, midpoint);
    const M stuck = hn::And(live, hn::Not(hn::And(hn::Gt(c, r.a), hn::Lt(c, r.b))));
    live = hn::AndNot(stuck, live);  // the scalar loop's break: the bracket stands
    const V gc = p(c);
    r.iterations = hn::Add(r.iterations, hn::IfThenElseZero(live, hn::Set(d, 1.0)));
    const M hit = hn::And(live, hn::Eq(gc, zero));
    r.a = hn::IfThenElse(hit, c, r.a);
    r.b = hn::IfThenElse(hit, c, r.b);
    r.ga = hn::IfThenElse(hit, gc, r.ga);
    r.gb = hn::IfThenElse(hit, gc, r.gb);
    live = hn::AndNot(hit, live);
    const M bad = hn::And(live, hn::Not(hn::IsFinite(gc)));
    r.scalar = hn::Or(r.scalar, bad);
    live = hn::AndNot(bad, live);
    const M keep_b = hn::And(live, same_sign(gc, r.ga));  // a moves
    const M keep_a = hn::AndNot(keep_b, live);            // b moves
    r.a = hn::IfThenElse(keep_b, c, r.a);
    r.ga = hn::IfThenElse(keep_b, gc, r.ga);
    fa = hn::IfThenElse(keep_b, gc, fa);
    fb = hn::IfThenElse(hn::And(keep_b, moved_a), hn::Mul(fb, half), fb);
    r.b = hn::IfThenElse(keep_a, c, r.b);
    r.gb = hn::IfThenElse(keep_a, gc, r.gb);
    fb = hn::IfThenElse(keep_a, gc, fb);
    fa = hn::IfThenElse(hn::And(keep_a, moved_b), hn::Mul(fa, half), fa);
    moved_a = hn::Or(keep_b, hn::AndNot(keep_a, moved_a));
    moved_b = hn::Or(keep_a, hn::AndNot(keep_b, moved_b));
  }
}

/// A chunk's brackets and outcomes into `out`, for the lanes of `active`.
void store(const D& d, const ChunkResult& r, unsigned active, size_t l0, size_t lanes,
           HintedLanes& out) {
  constexpr size_t n = PolynomialLanes::lanes;
  alignas(64) double a[n], b[n], ga[n], gb[n], iterations[n];
  hn::StoreU(r.a, d, a);
  hn::StoreU(r.b, d, b);
  hn::StoreU(r.ga, d, ga);
  hn::StoreU(r.gb, d, gb);
  hn::StoreU(r.iterations, d, iterations);
  uint8_t root[8] = {}, scalar[8] = {};
  hn::StoreMaskBits(d, r.root, root);
  hn::StoreMaskBits(d, r.scalar, scalar);
  for (size_t l = 0; l < lanes; ++l) {
    if (!((active >> l) & 1u)) continue;
    const size_t lane = l0 + l;
    out.outcome[lane] = (scalar[0] >> l) & 1u ? HintedOutcome::scalar
                        : (root[0] >> l) & 1u ? HintedOutcome::root
                                              : HintedOutcome::uncertified;
    out.bracket[lane] = Bracket<double>{a[l], b[l], ga[l], gb[l]};
    out.refine_iterations[lane] = static_cast<long>(iterations[l]);
  }
}

}  // namespace
}  // namespace polynomial_chunk
}  // namespace HWY_NAMESPACE
}  // namespace zs
HWY_AFTER_NAMESPACE();

#endif  // ZS_ROOTS_POLYNOMIAL_CHUNK_INL_H_
