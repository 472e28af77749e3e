// geom/bricks: interval culling of empty space — an object's bounds box split into a grid of
// bricks, those where interval arithmetic proves f ≠ 0 marked empty, and a 3D-DDA that hands a
// ray the runs of non-empty bricks it crosses, front to back (issue 8, "Interval culling"). The
// walk crosses an empty octree node of the classification in one step, so a fine grid costs
// steps only where the surface is.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "expr/expr.h"
#include "roots/root_finder.h"

namespace zs {

/// A res × res × res grid over the box [lo, hi] of an object's own space. A brick is empty when
/// the tape's interval evaluation over it (math/interval: outward rounding, so it encloses every
/// value a double point evaluation computes there) excludes 0 and cannot be undefined: no root
/// of f, exact or computed, lies in it. Built by octree subdivision (an empty parent's children
/// are empty without evaluation), so res is a power of two. Immutable; shared by all threads.
class BrickGrid {
 public:
  static constexpr int max_resolution = 128;

  /// Classifies the bricks of [lo, hi] for `field` (res a power of two, 1 … max_resolution),
  /// the octree's subtrees in parallel.
  BrickGrid(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi, int res);

  int resolution() const { return res_; }
  /// Whether brick (i, j, k) may hold a root (i along x, from lo).
  bool occupied(int i, int j, int k) const { return skip_[index(i, j, k)] == 0; }
  /// The edge, in bricks, of the largest empty node of the classification's octree that holds
  /// brick (i, j, k): 0 for an occupied brick, else a power of two. The walk crosses such a
  /// node in one step.
  int empty_node_size(int i, int j, int k) const {
    const int level = skip_[index(i, j, k)];
    return level == 0 ? 0 : 1 << (level - 1);
  }
  /// Bricks that may hold a root, of res³.
  size_t occupied_count() const { return occupied_bricks_.size(); }
  /// Their indices (k·res + j)·res + i, ascending: what a pass over the occupied bricks every
  /// render (render/brick_spans, each frame of a view) reads instead of a scan of all res³.
  const std::vector<uint32_t>& occupied_bricks() const { return occupied_bricks_; }
  /// The octree's nodes of 2 × 2 × 2 bricks, node_resolution() along each axis (one brick when
  /// res is 1), that hold an occupied brick: their indices (k·n + j)·n + i, ascending. Node
  /// (i, j, k) spans the lattice points 2i … 2i + 2 along x (0 … 1 when res is 1), and so on:
  /// about an eighth of the lattice points and a quarter to an eighth of the bricks, for spans
  /// that may be a brick looser (render/brick_spans, the lights of a view's coarse frames).
  const std::vector<uint32_t>& occupied_nodes() const { return occupied_nodes_; }
  int node_resolution() const { return std::max(1, res_ / 2); }
  /// Interval evaluations the classification took.
  size_t evaluations() const { return evaluations_; }
  /// Corners of brick (i, j, k): the same expression for a brick's far face and its
  /// neighbour's near face, so the bricks tile the box without gaps.
  glm::dvec3 corner(int i, int j, int k) const;

  /// Calls visit(a, b) for each maximal run of consecutive non-empty bricks that o + t·d crosses
  /// for t in [t0, t1], front to back, [a, b] ⊆ [t0, t1] widened by `pad` each way (clipped to
  /// [t0, t1]) against the DDA's rounding; stops when visit returns true. Returns whether some
  /// visit did. A ray that crosses only empty bricks makes no call. Points of [t0, t1] outside
  /// the box are not searched (the caller clips to bounds inside the box).
  template <class Visit>
  bool for_each_run(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1, Visit&& visit) const;

  /// The t-padding for_each_run needs for a ray of direction d: a millionth of the smallest
  /// brick edge, in t. The DDA's crossings are computed to a few ulps of t (≤ res bricks), far
  /// below this.
  double pad_for(const glm::dvec3& d) const;

 private:
  struct Counts {
    size_t occupied = 0, evaluations = 0;
  };
  /// Classifies the node of `size` bricks at (i, j, k): marks it empty, or counts an occupied
  /// brick; true when its children need classifying.
  bool split(const expr::Tape& field, int i, int j, int k, int size, Counts& counts);
  void classify(const expr::Tape& field, int i, int j, int k, int size, Counts& counts);
  size_t index(int i, int j, int k) const { return (static_cast<size_t>(k) * res_ + j) * res_ + i; }

  int res_ = 1;
  glm::dvec3 lo_{0}, hi_{0}, width_{0};
  /// Per brick: 0 when it may hold a root, else 1 + log2 of the edge of the largest empty
  /// octree node holding it (empty_node_size).
  std::vector<uint8_t> skip_;
  size_t evaluations_ = 0;
  std::vector<uint32_t> occupied_bricks_;
  std::vector<uint32_t> occupied_nodes_;
};

/// What bench/HISTORY.md ("Interval culling of empty space", "Brick spans") measured to pay,
/// per strategy (its StrategyInfo::automatic_bricks; 0 without one): 64 for the uniform
/// marchers (march-*: their cost is steps through the span, 1.8–5.5× less CPU at 32³; with
/// camera rays on brick spans 64³ takes 0.75–1.0× the CPU of 32³, and 128³ no less than 64³
/// once its classification is counted);
/// 0 (off) for the rest: the polynomial strategies already skip empty space more cheaply than a
/// DDA (behind their coherent restriction and Bernstein certificates; 1.1–1.8× slower with
/// bricks), sphere tracing (up to 1.3× slower), interval and lipschitz-bisect (within noise),
/// and adaptive-march (2.8× faster, but one more tangent-contact mismatch against the
/// long-double reference: --tune bricks=16 turns it on).
/// Off in float precision: the interval enclosure covers what a double evaluation computes,
/// not float's coarser rounding of points and values. Coarser for long equations: at worst the
/// classification evaluates the whole tape (`instructions` long) at every node of the octree,
/// 8/7·res³ of them, and res halves until that is within kBrickClassificationBudget (the
/// catalogue's longest tape, 148 instructions, keeps 64³; a 17 KB equation of ~5,000 took 7 s
/// to classify at 64³ and gets 16³); below 8³ there are no bricks.
inline constexpr double kBrickClassificationBudget = 1.5e8;
int automatic_brick_resolution(const StrategyInfo* strategy, Precision precision,
                               size_t instructions = 0);

template <class Visit>
bool BrickGrid::for_each_run(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1,
                             Visit&& visit) const {
  if (!(t0 <= t1)) return false;
  const double pad = pad_for(d);
  // Amanatides & Woo (1987): the brick holding the start, then the next face crossed per step.
  // The crossing t of a face is computed afresh from the face's coordinate (no accumulated
  // increments), so its error stays a few ulps of the brick coordinates (≤ res): far below
  // `pad`. A multiplication, not a division, per step: the division's latency was most of the
  // walk (bench/README.md, "Brick walk"). An empty octree node is crossed in one step, to the
  // face where the ray leaves it. The walk is in brick coordinates (a brick is a unit cube,
  // its faces at integers), so a crossing is one subtraction and one multiplication.
  double og[3], dg[3], inv[3], next[3];
  int cell[3], step[3], stop[3];
  for (int a = 0; a < 3; ++a) {
    // A flat axis (no width) has one brick, which the ray never leaves along it.
    const bool flat = !(width_[a] > 0);
    og[a] = flat ? 0 : (o[a] - lo_[a]) / width_[a];
    dg[a] = flat ? 0 : d[a] / width_[a];
    const double x = og[a] + t0 * dg[a];
    // Clamped in double first: a finite x beyond int's range must not be cast.
    int c = std::isfinite(x) ? static_cast<int>(std::floor(std::clamp(x, -1.0, double(res_)))) : 0;
    c = c < 0 ? 0 : (c >= res_ ? res_ - 1 : c);
    cell[a] = c;
    inv[a] = 1.0 / dg[a];
    // A component of 0, or so small that its reciprocal overflows (a subnormal, which render
    // threads read as 0 anyway), keeps the ray in its column along that axis.
    if (!std::isfinite(inv[a])) {
      step[a] = 0, stop[a] = -2;
    } else if (dg[a] > 0) {
      step[a] = 1, stop[a] = res_;
    } else {
      step[a] = -1, stop[a] = -1;
    }
  }
  // The t where the ray leaves the node [first, first + size) along axis a.
  auto leave = [&](int a, int first, int size) {
    if (step[a] == 0) return std::numeric_limits<double>::infinity();
    return (static_cast<double>(step[a] > 0 ? first + size : first) - og[a]) * inv[a];
  };
  for (int a = 0; a < 3; ++a) next[a] = leave(a, cell[a], 1);
  double t = t0, t_exit = t0;
  bool in_run = false;
  double run_start = 0;
  auto emit = [&](double a, double b) {
    return visit(std::max(t0, a - pad), std::min(t1, b + pad));
  };
  for (;;) {
    const int level = skip_[index(cell[0], cell[1], cell[2])];
    if (level == 0) {
      if (!in_run) in_run = true, run_start = t;
    } else if (in_run) {
      in_run = false;
      if (emit(run_start, t)) return true;
    }
    if (level > 1) {
      // Across the whole empty node: to its exit face, then the brick beyond it. Along the
      // other axes the brick is found from the exit point, kept inside the node's extent so
      // that rounding cannot step the walk backwards.
      const int size = 1 << (level - 1);
      int first[3];
      double exit[3];
      for (int b = 0; b < 3; ++b) {
        first[b] = cell[b] & ~(size - 1);
        exit[b] = leave(b, first[b], size);
      }
      const int a = exit[0] <= exit[1] ? (exit[0] <= exit[2] ? 0 : 2) : (exit[1] <= exit[2] ? 1 : 2);
      t_exit = std::min(exit[a], t1);
      if (!(exit[a] < t1)) break;
      t = std::max(t, t_exit);
      cell[a] = step[a] > 0 ? first[a] + size : first[a] - 1;
      if (cell[a] == stop[a]) break;  // left the box before t1
      for (int b = 0; b < 3; ++b) {
        if (b != a) {
          const double x = std::floor(og[b] + t * dg[b]);
          const int last = first[b] + size - 1;
          cell[b] = !(x > first[b]) ? first[b] : x >= last ? last : static_cast<int>(x);  // NaN: first
        }
        next[b] = leave(b, cell[b], 1);
      }
      continue;
    }
    const int a = next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2);
    t_exit = std::min(next[a], t1);
    if (!(next[a] < t1)) break;
    t = std::max(t, t_exit);
    cell[a] += step[a];
    if (cell[a] == stop[a]) break;  // left the box before t1
    next[a] = leave(a, cell[a], 1);
  }
  if (in_run) return emit(run_start, t_exit);
  return false;
}

}  // namespace zs
