// SturmFinder's first steps lane by lane in vectors: hinted_first_root (the certificate — the
// scaled polynomial's Bernstein signs, the end values against their rounding bounds — the two
// samples around the hint, and Illinois with a mask of the lanes still refining), and solve's
// certificates on [0, 1] for the rays the hint leaves and for shadow rays. This file is compiled
// once per target by hwy/foreach_target.h and the entries below call the best one
// (HWY_DYNAMIC_DISPATCH), as roots/march_wide.cpp does. The comments name the scalar step each
// block mirrors; the two must change together (tests/roots/polynomial_wide_test.cpp). The
// vector of lanes they work on (Chunk) and Illinois in lanes are roots/polynomial_chunk-inl.h.
#include "roots/polynomial_wide.h"

#include <cstdint>

#include "roots/polynomial.h"

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "roots/polynomial_wide.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "roots/polynomial_chunk-inl.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace {

using namespace polynomial_chunk;  // NOLINT(build/namespaces): its one includer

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
