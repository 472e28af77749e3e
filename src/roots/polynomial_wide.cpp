// SturmFinder's first steps lane by lane in vectors: hinted_first_root (the certificate — the
// scaled polynomial's Bernstein signs, the end values against their rounding bounds — the two
// samples around the hint, and Illinois with a mask of the lanes still refining), and solve's
// certificates on [0, 1] for the rays the hint leaves and for shadow rays. This file is compiled
// once per target by hwy/foreach_target.h and the entries below call the best one
// (HWY_DYNAMIC_DISPATCH), as roots/march_wide.cpp does. The comments name the scalar step each
// block mirrors; the two must change together (tests/roots/polynomial_wide_test.cpp).
#include "roots/polynomial_wide.h"

#include <cmath>
#include <limits>

#include "roots/exclusion.h"
#include "roots/fixed_degree.h"
#include "roots/polynomial.h"

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "roots/polynomial_wide.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace {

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

void hinted_chunk(const PolynomialLanes& lanes, size_t l0, HintedLanes& out) {
  const Chunk p(lanes, l0);
  const D& d = p.tag();
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const V h = hn::LoadU(d, &lanes.hint[l0]);
  // The lanes the caller filled.
  const uint8_t active[8] = {static_cast<uint8_t>(lanes.active >> l0)};
  M valid = hn::LoadMaskBits(d, active);
  // if (!(h > 0 && h < 1)) no hint.
  valid = hn::And(valid, hn::And(hn::Gt(h, zero), hn::Lt(h, one)));
  // b = min(1, h + reach), and P(b·u)'s Bernstein form has one certain variation.
  const V reach = hn::Add(h, hn::Set(d, hint_reach));
  const V b = hn::IfThenElse(hn::Lt(reach, one), reach, one);
  valid = hn::And(valid, p.one_certain_variation(b));
  // P(0) and P(b) differ in sign beyond their rounding.
  const V p0 = p.c0(), pb = p(b);
  const M negative = hn::Lt(p0, zero);
  valid = hn::And(valid, hn::Xor(negative, hn::Lt(pb, zero)));
  valid = hn::And(valid, hn::Gt(hn::Abs(p0), p.error_bound(zero)));
  valid = hn::And(valid, hn::Gt(hn::Abs(pb), p.error_bound(b)));
  // The single root lies past s where P(s) has left P(0)'s sign (or vanishes).
  auto past_root = [&](V v) { return hn::Or(hn::Eq(v, zero), hn::Xor(hn::Lt(v, zero), negative)); };
  ChunkResult r;
  r.a = zero, r.ga = p0, r.b = b, r.gb = pb;
  r.iterations = zero;
  r.root = valid;
  r.scalar = hn::FirstN(d, 0);
  const V left = hn::Sub(h, hn::Set(d, hint_half_width));
  const V right = hn::Add(h, hn::Set(d, hint_half_width));
  // The sample at s, where `take`: the bracket's end on its side of the root moves to it.
  auto sample = [&](M take, V s) {
    const V v = p(s);
    const M past = hn::And(take, past_root(v));
    const M before = hn::AndNot(past, take);
    r.b = hn::IfThenElse(past, s, r.b), r.gb = hn::IfThenElse(past, v, r.gb);
    r.a = hn::IfThenElse(before, s, r.a), r.ga = hn::IfThenElse(before, v, r.ga);
  };
  sample(hn::And(valid, hn::Gt(left, zero)), left);
  sample(hn::And(valid, hn::And(hn::Eq(r.b, b), hn::Lt(right, b))), right);
  // if (p_hi == 0) the root is hi, exactly.
  const M exact = hn::And(valid, hn::Eq(r.gb, zero));
  r.a = hn::IfThenElse(exact, r.b, r.a);
  r.ga = hn::IfThenElse(exact, r.gb, r.ga);
  refine(p, hn::AndNot(exact, valid), hn::LoadU(d, &lanes.tolerance[l0]), r);
  r.root = hn::AndNot(r.scalar, r.root);

  store(d, r, active[0], l0, p.lanes(), out);
}

/// Per node of the tree (level, index), which lanes' isolation decides there: none (certain,
/// no sign change) or one (certain, one).
struct Verdicts {
  uint8_t none[lane_isolation_depth + 1][1 << lane_isolation_depth] = {};
  uint8_t one[lane_isolation_depth + 1][1 << lane_isolation_depth] = {};
};

/// What isolate's depth-first search does for `lane` on the levels built so far: 0, no root in
/// the node; 1, the first root in node (level, index) → `leaf`; 2, deeper than `built`, the
/// first node undecided there → `leaf` (no root before it).
/// Halvings counted as isolate counts them.
int visit(const Verdicts& v, int lane, int level, int index, int built, int& halvings,
          int (&leaf)[2]) {
  const unsigned bit = 1u << lane;
  if (v.none[level][index] & bit) return 0;
  if (v.one[level][index] & bit) {
    leaf[0] = level, leaf[1] = index;
    return 1;
  }
  if (level == built) {
    leaf[0] = level, leaf[1] = index;
    return 2;
  }
  ++halvings;
  if (const int r = visit(v, lane, level + 1, 2 * index, built, halvings, leaf)) return r;
  return visit(v, lane, level + 1, 2 * index + 1, built, halvings, leaf);
}

/// visit from node (level, index) on, in the search's order, for a lane whose search already
/// found no root in every node before it: where the previous depth's search stopped, so that a
/// deeper level resumes the search instead of walking the decided nodes again. (level, index)
/// moves along; the result is visit's from the root.
int resume(const Verdicts& v, int lane, int& level, int& index, int built, int& halvings,
           int (&leaf)[2]) {
  for (;;) {
    if (const int r = visit(v, lane, level, index, built, halvings, leaf)) return r;
    while (index & 1) index >>= 1, --level;  // the subtree is done: up past the right halves
    if (level == 0) return 0;
    ++index;  // and on to the right half
  }
}

/// The start of the dyadic node `index` of `level`: index·2^−level, exact.
double dyadic(int index, int level) { return static_cast<double>(index) / (1 << level); }

/// What the isolation in lanes leaves for a chunk: lanes without a root (`none`), lanes whose
/// first root lies in the leaf [lo, hi] (`one`, with P's values there), and per lane its
/// halvings.
struct Isolated {
  unsigned none = 0, one = 0;
  /// Set by isolate: lo and hi in every lane (0 where no leaf holds one root), p_lo and p_hi
  /// with `values` when some lane's does. Its callers read them only when isolate ran and set
  /// `one` (zeroing them for every chunk, isolate or not, cost any_chunk 3 % of its time).
  alignas(64) double lo[8], hi[8], p_lo[8], p_hi[8];
  /// Set by isolate in every lane: where the first leaf not certainly without a root starts
  /// (the one holding a root, or the first undecided at lane_isolation_depth; 0 for the rest).
  double from[8];
  int halvings[8] = {};
};

/// solve's isolation (certain_first_isolation) for the lanes of `open`, the tree built level by
/// level in lanes while a lane's depth-first search needs the next one. `bern`: the Bernstein
/// form on [0, 1], `clear` its clearance, `root_one` the lanes whose form there has one certain
/// change; with `values`, P at the ends of each lane's leaf.
HWY_NOINLINE void isolate(const Chunk& p, unsigned open, const V* bern, V clear, M root_one,
                          bool values, Isolated& out) {
  const D& d = p.tag();
  for (int l = 0; l < 8; ++l) out.lo[l] = out.hi[l] = out.from[l] = 0;
  const int n = p.degree();
  V level[2][1 << lane_isolation_depth][cap];
  for (int i = 0; i <= n; ++i) level[0][0][i] = bern[i];
  Verdicts v;
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, root_one, bits);
  v.one[0][0] = bits[0];
  // Only the children of a node some open lane's search found undecided are built: no lane's
  // search reaches the others (their verdicts stay 0, and their children unbuilt).
  bool built[2][1 << lane_isolation_depth] = {{true}};
  // Per lane, where its search stopped at the last depth, and its halvings before that node.
  int at_level[8] = {}, at_index[8] = {}, at_halvings[8] = {};
  for (int depth = 1; depth <= lane_isolation_depth && open; ++depth) {
    const auto& parents = level[(depth - 1) & 1];
    auto& nodes = level[depth & 1];
    const bool* parent_built = built[(depth - 1) & 1];
    bool* node_built = built[depth & 1];
    for (int i = 0; i < 1 << (depth - 1); ++i) {
      const bool expand = parent_built[i] && (open & ~(v.none[depth - 1][i] | v.one[depth - 1][i])) != 0;
      node_built[2 * i] = node_built[2 * i + 1] = expand;
      if (expand) p.halve(parents[i], nodes[2 * i], nodes[2 * i + 1]);
    }
    for (int i = 0; i < 1 << depth; ++i) {
      if (!node_built[i]) continue;
      const Verdict verdict = p.judge(nodes[i], clear, i == 0);
      uint8_t no[8] = {}, yes[8] = {};
      hn::StoreMaskBits(d, verdict.none, no);
      hn::StoreMaskBits(d, verdict.one, yes);
      v.none[depth][i] = no[0];
      v.one[depth][i] = yes[0];
    }
    for (size_t l = 0; l < p.lanes(); ++l) {
      if (!((open >> l) & 1u)) continue;
      int h = at_halvings[l], leaf[2] = {0, 0};
      const int r = resume(v, static_cast<int>(l), at_level[l], at_index[l], depth, h, leaf);
      out.halvings[l] = h;  // for a lane left undecided too: the sequence's ray counts them
      if (r == 2) {
        at_level[l] = leaf[0], at_index[l] = leaf[1], at_halvings[l] = h;
        continue;
      }
      open &= ~(1u << l);
      if (r == 0) {
        out.none |= 1u << l;
      } else {
        out.one |= 1u << l;
        out.lo[l] = out.from[l] = dyadic(leaf[1], leaf[0]);
        out.hi[l] = dyadic(leaf[1] + 1, leaf[0]);
      }
    }
  }
  // The lanes still open stopped at an undecided leaf of the last level: no root before it.
  for (size_t l = 0; l < p.lanes(); ++l)
    if ((open >> l) & 1u) out.from[l] = dyadic(at_index[l], at_level[l]);
  if (values && out.one) {
    hn::Store(p(hn::Load(d, out.lo)), d, out.p_lo);
    hn::Store(p(hn::Load(d, out.hi)), d, out.p_hi);
  }
}

void any_chunk(const PolynomialLanes& lanes, size_t l0, AnyLanes& out) {
  const Chunk p(lanes, l0);
  const D& d = p.tag();
  M none, root, one, decided;
  V p_end, bern[cap], clear;
  p.certificates(none, root, one, p_end, bern, clear, decided);
  uint8_t none_bits[8] = {}, root_bits[8] = {};
  hn::StoreMaskBits(d, none, none_bits);
  hn::StoreMaskBits(d, root, root_bits);
  const unsigned active = (lanes.active >> l0) & ((1u << p.lanes()) - 1);
  // solve's sign change inside (0, 1), then its isolation for the rest: no root, or a leaf
  // holding one (a root for a shadow ray).
  int tried[8] = {};
  unsigned open = active & ~(none_bits[0] | root_bits[0]);
  const unsigned inside = open ? p.interior_sign_changes(open, tried) : 0;
  open &= ~inside;
  Isolated isolated;
  if (open) isolate(p, open, bern, clear, hn::AndNot(none, decided), false, isolated);
  for (size_t l = 0; l < p.lanes(); ++l) {
    if (!((active >> l) & 1u)) continue;
    out.from[l0 + l] = open ? isolated.from[l] : 0;
    const unsigned none_here = (none_bits[0] | isolated.none) >> l;
    const unsigned root_here = (root_bits[0] | inside | isolated.one) >> l;
    out.outcome[l0 + l] = none_here & 1u   ? AnyOutcome::none
                          : root_here & 1u ? AnyOutcome::root
                                           : AnyOutcome::undecided;
    out.halvings[l0 + l] = tried[l] + isolated.halvings[l];
  }
}

void first_chunk(const PolynomialLanes& lanes, size_t l0, FirstLanes& out) {
  const Chunk p(lanes, l0);
  const D& d = p.tag();
  const size_t count = p.lanes();
  const V zero = hn::Zero(d), unit = hn::Set(d, 1.0);
  M none, crossing, one, decided;
  V p_end, clear, bern[cap];
  p.certificates(none, crossing, one, p_end, bern, clear, decided);
  const unsigned active = (lanes.active >> l0) & ((1u << count) - 1);
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, hn::Or(none, one), bits);
  Isolated isolated;
  const unsigned open = active & ~bits[0];
  if (open) isolate(p, open, bern, clear, hn::AndNot(none, decided), true, isolated);
  // The one root: Illinois from [0, 1] and P(0), P(1); or, for an isolated leaf with a sign
  // change between its ends (neither 0), from the leaf.
  ChunkResult r;
  r.a = zero, r.ga = p.c0(), r.b = unit, r.gb = p_end;
  M from_leaf = hn::FirstN(d, 0);
  if (isolated.one) {
    const uint8_t leaf_bits[8] = {static_cast<uint8_t>(isolated.one)};
    const V a = hn::Load(d, isolated.lo), b = hn::Load(d, isolated.hi);
    const V ga = hn::Load(d, isolated.p_lo), gb = hn::Load(d, isolated.p_hi);
    from_leaf = hn::And(hn::LoadMaskBits(d, leaf_bits), hn::Xor(hn::Lt(ga, zero), hn::Lt(gb, zero)));
    from_leaf = hn::AndNot(hn::Or(hn::Eq(ga, zero), hn::Eq(gb, zero)), from_leaf);
    r.a = hn::IfThenElse(from_leaf, a, r.a), r.ga = hn::IfThenElse(from_leaf, ga, r.ga);
    r.b = hn::IfThenElse(from_leaf, b, r.b), r.gb = hn::IfThenElse(from_leaf, gb, r.gb);
  }
  r.iterations = zero;
  r.root = hn::Or(one, from_leaf);
  r.scalar = hn::FirstN(d, 0);
  refine(p, r.root, hn::LoadU(d, &lanes.tolerance[l0]), r);
  r.root = hn::AndNot(r.scalar, r.root);
  store(d, r, active, l0, count, out.refined);
  hn::StoreMaskBits(d, none, bits);
  for (size_t l = 0; l < count; ++l) {
    if (!((active >> l) & 1u)) continue;
    out.halvings[l0 + l] = isolated.halvings[l];
    out.from[l0 + l] = open ? isolated.from[l] : 0;
    if (((bits[0] | isolated.none) >> l) & 1u) out.none |= 1u << (l0 + l);
  }
}

/// chunk(p, l0, out) for each vector of lanes [l0, l0 + Lanes) holding an active lane.
template <class Out>
void for_each_chunk(const PolynomialLanes& p, Out& out,
                    void (*chunk)(const PolynomialLanes&, size_t, Out&)) {
  const D d;
  for (size_t l0 = 0; l0 < PolynomialLanes::lanes; l0 += hn::Lanes(d))
    if ((p.active >> l0) & ((1u << hn::Lanes(d)) - 1)) chunk(p, l0, out);
}

}  // namespace

void CertainFirstRoots(const PolynomialLanes& p, FirstLanes& out) {
  for_each_chunk(p, out, first_chunk);
}

void CertainAnyRoots(const PolynomialLanes& p, AnyLanes& out) {
  for_each_chunk(p, out, any_chunk);
}

void HintedFirstRoots(const PolynomialLanes& p, HintedLanes& out) {
  for_each_chunk(p, out, hinted_chunk);
}

}  // namespace HWY_NAMESPACE
}  // namespace zs
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs {

HWY_EXPORT(HintedFirstRoots);
HWY_EXPORT(CertainAnyRoots);
HWY_EXPORT(CertainFirstRoots);

void certain_first_roots(const PolynomialLanes& p, FirstLanes& out) {
  out.none = 0;
  for (int l = 0; l < PolynomialLanes::lanes; ++l) {
    out.refined.outcome[l] = HintedOutcome::uncertified;
    out.halvings[l] = 0;
    out.from[l] = 0;
  }
  if (p.active == 0 || p.degree < 1) return;
  HWY_DYNAMIC_DISPATCH(CertainFirstRoots)(p, out);
}

void certain_any_roots(const PolynomialLanes& p, AnyLanes& out) {
  for (int l = 0; l < PolynomialLanes::lanes; ++l) {
    out.outcome[l] = AnyOutcome::undecided;
    out.halvings[l] = 0;
    out.from[l] = 0;
  }
  if (p.active == 0 || p.degree < 1) return;
  HWY_DYNAMIC_DISPATCH(CertainAnyRoots)(p, out);
}

void hinted_first_roots(const PolynomialLanes& p, HintedLanes& out) {
  for (int l = 0; l < PolynomialLanes::lanes; ++l) out.outcome[l] = HintedOutcome::uncertified;
  if (p.active == 0 || p.degree < 1) return;
  HWY_DYNAMIC_DISPATCH(HintedFirstRoots)(p, out);
}

}  // namespace zs
#endif  // HWY_ONCE
