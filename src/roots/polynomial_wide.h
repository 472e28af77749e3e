// roots/polynomial_wide: the sturm strategy's hinted first root (SturmFinder; its certificate
// is hinted_first_root in roots/polynomial.h) for up to eight camera rays at once, and its first
// certificates for up to eight shadow rays, as vectors of their coefficients with a mask of the
// lanes still refining (docs/architecture.md §7, "Rays in lanes"). Compiled once per Highway target and dispatched at run time, as roots/march_wide is.
//
// Each lane's bracket and counts are the ones hinted_first_root computes for its polynomial
// alone: every vector operation is one IEEE operation per lane in the scalar code's order (no
// FMA), so the wide path changes the order of work, not its result. A lane the certificate does
// not settle is left to the full search; a lane that meets what only the scalar code handles (a
// non-finite value, the refinement's budget) is handed back with nothing counted.
#pragma once

#include <cstdint>

#include "roots/polynomial.h"
#include "roots/refine.h"
#include "roots/restrict.h"

namespace zs {

/// Up to eight rays' polynomials, coefficient-major: c[k][lane] is lane's c_k. Every lane has
/// `degree` (the caller groups them: a trimmed restriction of lower degree stays scalar).
struct PolynomialLanes {
  static constexpr int lanes = 8;
  alignas(64) double c[RayPolynomial::max_degree + 1][lanes];
  alignas(64) double hint[lanes];       ///< RayPolynomial::hint; NaN: none
  alignas(64) double tolerance[lanes];  ///< the final bracket width, in s
  int degree = 0;                        ///< 1 … max_degree
  unsigned active = 0;                   ///< bit l: lane l holds a polynomial
};

/// What hinted_first_roots decided for a lane.
enum class HintedOutcome : uint8_t {
  uncertified,  ///< the hint proves nothing (or there is none): the full search decides
  root,         ///< `bracket` holds the first root, refined: hinted_first_root's
  scalar,       ///< certified, but the refinement needs the scalar path: nothing counted
};

struct HintedLanes {
  HintedOutcome outcome[PolynomialLanes::lanes];
  Bracket<double> bracket[PolynomialLanes::lanes];  ///< in s, for `root`
  long refine_iterations[PolynomialLanes::lanes];   ///< counted for `root`
};

/// hinted_first_root for each active lane of `p` (its brackets: +1 where `root`).
void hinted_first_roots(const PolynomialLanes& p, HintedLanes& out);

/// What certain_any_roots decided for a lane.
enum class AnyOutcome : uint8_t {
  none,       ///< the Bernstein coefficients certainly share a sign: no root in [0, 1] (or
              ///< in each leaf of the isolation)
  root,       ///< P(0) and P(1) certainly differ in sign, or a leaf of the isolation holds one
              ///< simple root: a root (its brackets: +1)
  undecided,  ///< the full search decides
};

struct AnyLanes {
  AnyOutcome outcome[PolynomialLanes::lanes];
  /// For `undecided`: where the isolation's first leaf not certainly without a root starts
  /// (certain_first_isolation's lo), the sequence's start.
  double from[PolynomialLanes::lanes];
  /// solve's steps: the interior samples tried and the isolation's halvings, also for `undecided`
  int halvings[PolynomialLanes::lanes];
};

/// The levels of the isolation's tree certain_first_roots builds in lanes: sturm's whole
/// isolation (a node is halved only when some lane's depth-first search reaches it undecided),
/// so a lane decided here is decided as certain_first_isolation to sturm_isolation_depth
/// decides it (the same leaves, visited in the same order), and a lane left undecided goes
/// straight to the Sturm sequence (SturmFinder::sequence_search), the halvings counted.
inline constexpr int lane_isolation_depth = sturm_isolation_depth;

/// What certain_first_roots decided: `none` (bit l: lane l certainly has no root in [0, 1]),
/// and in `refined` the lanes whose one root was refined (`root`, from [0, 1] or the leaf of
/// the isolation holding it: its brackets +1), handed back (`scalar`), or left to the full
/// search (`uncertified`, also `none`'s); `halvings`: the isolation's (solve's steps), for
/// every lane.
struct FirstLanes {
  unsigned none = 0;
  HintedLanes refined;
  /// For `uncertified`: where the isolation stopped, as AnyLanes::from (0 when it did not run).
  double from[PolynomialLanes::lanes];
  int halvings[PolynomialLanes::lanes];
};

/// SturmFinder::first_root's steps after the hint, for each active lane of `p`: no root
/// (certain_variations of the Bernstein form on [0, 1] is 0), or exactly one with a sign change
/// (it is 1 and certain_sign_change holds), refined from [0, 1] by Illinois; else the Bernstein
/// isolation (certain_first_isolation to sturm_isolation_depth): no root, or the leaf of the
/// first one refined by Illinois when P changes sign between its ends. Lanes that need more
/// (the Sturm sequence) are left.
void certain_first_roots(const PolynomialLanes& p, FirstLanes& out);

/// SturmFinder::any_root's first certificates (certain_variations of the Bernstein form on
/// [0, 1], then certain_sign_change, then interior_sign_change) for each active lane of `p`,
/// then the Bernstein isolation as certain_first_roots runs it (no root; a leaf holding one: a
/// root); hints and tolerances unused. Lanes with P(0) = 0 are the caller's (a root at once).
void certain_any_roots(const PolynomialLanes& p, AnyLanes& out);

}  // namespace zs
