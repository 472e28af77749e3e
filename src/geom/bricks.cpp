#include "geom/bricks.h"

#include <algorithm>
#include <bit>
#include <string>

#include "core/error.h"
#include "math/interval.h"

#include <tbb/parallel_for.h>

namespace zs {

BrickGrid::BrickGrid(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi, int res)
    : res_(res), lo_(lo), hi_(hi), width_((hi - lo) / static_cast<double>(res)) {
  if (res < 1 || res > max_resolution || (res & (res - 1)) != 0)
    throw Error({}, "brick resolution must be a power of two in 1 … " +
                        std::to_string(max_resolution) + ", not " + std::to_string(res));
  skip_.assign(static_cast<size_t>(res) * res * res, 0);
  // The octree's top levels one by one, down to nodes of 1/8 of the box's edge; below them each
  // subtree in parallel (each writes only its own bricks, so the grid is the same for any
  // thread count).
  struct Node {
    int i, j, k, size;
  };
  std::vector<Node> nodes{{0, 0, 0, res}};
  const int parallel_size = std::max(1, res / 8);
  Counts top;
  while (!nodes.empty() && nodes.front().size > parallel_size) {
    std::vector<Node> children;
    for (const Node& n : nodes) {
      if (!split(field, n.i, n.j, n.k, n.size, top)) continue;
      const int h = n.size / 2;
      for (int c = 0; c < 8; ++c)
        children.push_back({n.i + (c & 1 ? h : 0), n.j + (c & 2 ? h : 0), n.k + (c & 4 ? h : 0), h});
    }
    nodes.swap(children);
  }
  size_t occupied = top.occupied;
  evaluations_ = top.evaluations;
  std::vector<Counts> counts(nodes.size());
  tbb::parallel_for(size_t(0), nodes.size(), [&](size_t n) {
    classify(field, nodes[n].i, nodes[n].j, nodes[n].k, nodes[n].size, counts[n]);
  });
  for (const Counts& c : counts) occupied += c.occupied, evaluations_ += c.evaluations;
  occupied_bricks_.reserve(occupied);
  for (size_t b = 0; b < skip_.size(); ++b)
    if (skip_[b] == 0) occupied_bricks_.push_back(static_cast<uint32_t>(b));
  const size_t n = static_cast<size_t>(node_resolution());
  std::vector<uint8_t> held(n * n * n, 0);
  for (const uint32_t b : occupied_bricks_) {
    const size_t i = b % res_, j = b / res_ % res_, k = b / (static_cast<size_t>(res_) * res_);
    held[(k / 2 * n + j / 2) * n + i / 2] = 1;
  }
  for (size_t node = 0; node < held.size(); ++node)
    if (held[node]) occupied_nodes_.push_back(static_cast<uint32_t>(node));
}

glm::dvec3 BrickGrid::corner(int i, int j, int k) const {
  const int c[3] = {i, j, k};
  glm::dvec3 p;
  for (int a = 0; a < 3; ++a) p[a] = c[a] == res_ ? hi_[a] : lo_[a] + c[a] * width_[a];
  return p;
}

double BrickGrid::pad_for(const glm::dvec3& d) const {
  // The smallest edge that is not flat: one zero-width axis must not zero every axis' pad.
  double edge = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (width_[a] > 0) edge = std::min(edge, width_[a]);
  if (!std::isfinite(edge)) return 0;
  const double speed = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return speed > 0 ? 1e-6 * edge / speed : 0;
}

bool BrickGrid::split(const expr::Tape& field, int i, int j, int k, int size, Counts& counts) {
  using I = Interval<double>;
  const glm::dvec3 a = corner(i, j, k), b = corner(i + size, j + size, k + size);
  const I f = field.eval<I>(I(a.x, b.x), I(a.y, b.y), I(a.z, b.z));
  ++counts.evaluations;
  // Empty only with a sign proven everywhere: an undefined point (maybe_nan) or a wholly
  // undefined box claims nothing, so the strategies keep seeing what they saw without bricks.
  const bool empty = !f.is_empty() && !f.maybe_nan && (f.lo > 0 || f.hi < 0);
  if (empty) {
    const auto level = static_cast<uint8_t>(1 + std::countr_zero(static_cast<unsigned>(size)));
    for (int kk = k; kk < k + size; ++kk)
      for (int jj = j; jj < j + size; ++jj)
        std::fill_n(skip_.begin() + static_cast<std::ptrdiff_t>(index(i, jj, kk)), size, level);
    return false;
  }
  if (size == 1) {
    ++counts.occupied;
    return false;
  }
  return true;
}

void BrickGrid::classify(const expr::Tape& field, int i, int j, int k, int size, Counts& counts) {
  if (!split(field, i, j, k, size, counts)) return;
  const int h = size / 2;
  for (int c = 0; c < 8; ++c)
    classify(field, i + (c & 1 ? h : 0), j + (c & 2 ? h : 0), k + (c & 4 ? h : 0), h, counts);
}

}  // namespace zs

namespace zs {

int automatic_brick_resolution(const StrategyInfo* strategy, Precision precision,
                               size_t instructions) {
  if (precision == Precision::single || !strategy) return 0;
  int res = strategy->automatic_bricks;
  const auto worst = [&](int r) { return 8.0 / 7.0 * r * r * r * static_cast<double>(instructions); };
  while (res >= 8 && worst(res) > kBrickClassificationBudget) res /= 2;
  return res >= 8 ? res : 0;
}

}  // namespace zs
