#include "render/brick_spans.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/pages.h"

namespace zs {
namespace {

/// One occupied brick as the camera sees it: its image's bounding box in pixels, its distances.
struct Footprint {
  double x0 = 0, y0 = 0, x1 = -1, y1 = -1;  ///< empty when x1 < x0: not in the image
  DistanceSpan span;
};

/// A lattice point of the grid (a brick's corner) in the world and in the image.
struct Corner {
  glm::dvec3 world;
  double px, py;
  bool in_front;  ///< Camera::project's answer: px, py are set
};

/// The bricks in the image (footprints[b], x1 ≥ x0), nearest span first, ties in brick order:
/// the same for any thread count. An LSD radix sort on the near end's bits (8 bits a pass,
/// passes where every key has the same byte skipped), stable from brick order, without
/// std::sort's comparisons through the footprints. (Spans of equal near ends merge into the
/// same span in either order, so the far ends need no sorting.)
std::vector<uint32_t> nearest_first(const PageVector<Footprint>& footprints) {
  struct Key {
    uint64_t near;  ///< the near end's bits, ordered as the doubles are
    uint32_t brick;
  };
  std::vector<Key> keys, scratch;
  keys.reserve(footprints.size());
  for (size_t b = 0; b < footprints.size(); ++b) {
    const Footprint& f = footprints[b];
    if (f.x1 < f.x0) continue;
    const uint64_t bits = std::bit_cast<uint64_t>(f.span.near == 0 ? 0.0 : f.span.near);  // −0 as 0
    keys.push_back({bits >> 63 ? ~bits : bits | (uint64_t{1} << 63), static_cast<uint32_t>(b)});
  }
  scratch.resize(keys.size());
  for (int shift = 0; shift < 64; shift += 8) {
    size_t count[257] = {};
    for (const Key& k : keys) ++count[(k.near >> shift & 0xff) + 1];
    if (std::find(count + 1, count + 257, keys.size()) != count + 257) continue;  // one byte value
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (const Key& k : keys) scratch[count[k.near >> shift & 0xff]++] = k;
    keys.swap(scratch);
  }
  std::vector<uint32_t> order(keys.size());
  for (size_t n = 0; n < keys.size(); ++n) order[n] = keys[n].brick;
  return order;
}

}  // namespace

std::unique_ptr<CameraBrickSpans> CameraBrickSpans::build(const ImplicitObject& object,
                                                          const Camera& camera, int width,
                                                          int height, double budget, int node) {
  const BrickGrid* grid = object.bricks();
  if (!grid || camera.orthographic() || width <= 0 || height <= 0) return nullptr;
  auto spans = std::make_unique<CameraBrickSpans>();
  const int bricks = grid->resolution();
  // What is projected: bricks, or nodes of 2 bricks a side (the resolution is a power of two),
  // res a side; lattice point n of the cells is the grid's stride·n.
  const bool nodes = node == 2 && bricks > 1;
  const int res = nodes ? grid->node_resolution() : bricks;
  const int stride = nodes ? 2 : 1;
  const auto lattice = [&](int i, int j, int k) {
    return grid->corner(stride * i, stride * j, stride * k);
  };
  const glm::dmat4& m = object.world_from_object();
  const glm::dvec3 eye = camera.eye();
  // The bricks' own rounding allowance (BrickGrid::pad_for), in world units: a millionth of
  // the smallest edge of the box, as the DDA widens its runs.
  const glm::dvec3 box = object.bounds().hi - object.bounds().lo;
  double edge = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (box[a] > 0) edge = std::min(edge, box[a] / bricks);
  const double stretch = std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                                   glm::length(glm::dvec3(m[2]))});
  const double pad = std::isfinite(edge) ? 1e-6 * edge * stretch : 0;
  // Where the placement is a similarity (rotation, uniform scale s, translation: most are),
  // the nearest point of a brick is s times its object-space distance from the eye there,
  // tighter than the circumscribed sphere.
  const glm::dmat3 linear(m);
  const glm::dmat3 gram = glm::transpose(linear) * linear;
  const double s2 = (gram[0][0] + gram[1][1] + gram[2][2]) / 3;
  bool similarity = s2 > 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      similarity = similarity && std::abs(gram[c][r] - (r == c ? s2 : 0)) <= 1e-12 * s2;
  const double scale = std::sqrt(s2) * (1 - 1e-12);
  const glm::dvec3 eye_object(glm::inverse(m) * glm::dvec4(eye, 1.0));

  // Per occupied brick (in the grid's order) the tiles its image covers and its distances.
  // Its corners are lattice points that up to eight bricks share: each run of layers k (the
  // runs in parallel) projects the lattice points of planes k and k + 1 once and hands plane
  // k + 1 on to layer k + 1. The same bits as each brick projecting its own corners, with a
  // few times fewer projections.
  const std::vector<uint32_t>& occupied = nodes ? grid->occupied_nodes() : grid->occupied_bricks();
  const size_t layer = static_cast<size_t>(res) * res, side = static_cast<size_t>(res) + 1;
  PageVector<Footprint> footprints(occupied.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, res, std::max(1, res / 8)),
                    [&](const tbb::blocked_range<int>& layers) {
    // Plane z's lattice points in plane[z % 2], each set when first asked for (made[] says
    // for which plane).
    const std::unique_ptr<Corner[]> plane[2] = {std::make_unique_for_overwrite<Corner[]>(side * side),
                                                std::make_unique_for_overwrite<Corner[]>(side * side)};
    std::vector<int> made[2] = {std::vector<int>(side * side, -1), std::vector<int>(side * side, -1)};
    auto corner = [&](int i, int j, int z) -> const Corner& {
      const size_t at = static_cast<size_t>(j) * side + static_cast<size_t>(i);
      Corner& c = plane[z & 1][at];
      if (made[z & 1][at] != z) {
        made[z & 1][at] = z;
        c.world = glm::dvec3(m * glm::dvec4(lattice(i, j, z), 1.0));
        c.in_front = camera.project(c.world, c.px, c.py);
      }
      return c;
    };
    const auto first = std::lower_bound(occupied.begin(), occupied.end(), layers.begin() * layer);
    const auto last = std::lower_bound(first, occupied.end(), layers.end() * layer);
    for (auto b = first; b != last; ++b) {
      const int i = static_cast<int>(*b % res), j = static_cast<int>(*b / res % res),
                k = static_cast<int>(*b / layer);
      Footprint& f = footprints[static_cast<size_t>(b - occupied.begin())];
      const glm::dvec3 lo = lattice(i, j, k), hi = lattice(i + 1, j + 1, k + 1);
      const Corner* corners[8];
      glm::dvec3 centre(0);
      for (int c = 0; c < 8; ++c) {
        corners[c] = &corner(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
        centre += corners[c]->world / 8.0;
      }
      // The image of a convex brick in front of the eye is the hull of its corners' images; a
      // brick reaching behind the eye may be seen anywhere.
      constexpr double inf = std::numeric_limits<double>::infinity();
      double px0 = inf, py0 = inf, px1 = -inf, py1 = -inf;
      bool in_front = true;
      // The largest squares, then one root each: the same bits as the largest of the lengths
      // (glm::length is the root of the dot product, and the root is monotonic).
      double radius2 = 0, far2 = 0;
      for (const Corner* c : corners) {
        const glm::dvec3& w = c->world;
        radius2 = std::max(radius2, glm::dot(w - centre, w - centre));
        far2 = std::max(far2, glm::dot(w - eye, w - eye));  // convex: largest at a corner
        if (!c->in_front) {
          in_front = false;
          continue;
        }
        px0 = std::min(px0, c->px), px1 = std::max(px1, c->px);
        py0 = std::min(py0, c->py), py1 = std::max(py1, c->py);
      }
      const double radius = std::sqrt(radius2), far = std::sqrt(far2);
      if (!in_front) px0 = 0, py0 = 0, px1 = width, py1 = height;
      if (px1 < -0.5 || py1 < -0.5 || px0 > width + 0.5 || py0 > height + 0.5) continue;  // unseen
      // Half a pixel more each way against the rounding of projection and ray.
      f.x0 = px0 - 0.5, f.x1 = px1 + 0.5, f.y0 = py0 - 0.5, f.y1 = py1 + 0.5;
      // The nearest point of the brick is no nearer than its circumscribed sphere's.
      double near = glm::length(centre - eye) - radius;
      if (similarity) near = std::max(near, scale * glm::length(glm::clamp(eye_object, lo, hi) - eye_object));
      f.span = {std::max(0.0, near) - pad, far + pad};
    }
  });
  // The finest tiles whose binned spans stay within a budget: a tile's rays see little more
  // than their own bricks, and each brick lands in a few tiles.
  int tile = 1;
  for (; tile < max_tile; tile *= 2) {
    double entries = 0;
    for (const Footprint& f : footprints)
      if (f.x1 >= f.x0) entries += (std::floor(f.x1 / tile) - std::floor(f.x0 / tile) + 1) *
                                   (std::floor(f.y1 / tile) - std::floor(f.y0 / tile) + 1);
    if (entries <= budget) break;
  }
  spans->tile_ = tile;
  spans->per_tile_ = 1.0 / tile;
  spans->columns_ = (width + tile - 1) / tile;
  spans->rows_ = (height + tile - 1) / tile;
  struct Range {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  ///< tiles, inclusive
  };
  const auto tile_of = [tile](double p, int count) {
    const double t = std::floor(p / tile);
    return t < 0 ? 0 : t >= count ? count - 1 : static_cast<int>(t);
  };
  PageVector<Range> ranges(footprints.size());
  for (size_t b = 0; b < footprints.size(); ++b) {
    const Footprint& f = footprints[b];
    if (f.x1 < f.x0) continue;
    ranges[b] = {tile_of(f.x0, spans->columns_), tile_of(f.y0, spans->rows_),
                 tile_of(f.x1, spans->columns_), tile_of(f.y1, spans->rows_)};
  }
  // The bricks in the image, nearest span first. Binned in that order, each tile's spans arrive
  // sorted and merge as they come: a span that starts before the tile's last one ends extends
  // it. That is what sorting and merging each tile's spans gave, without the sorts.
  const std::vector<uint32_t> order = nearest_first(footprints);
  const size_t tiles = static_cast<size_t>(spans->columns_) * spans->rows_;
  PageVector<uint32_t> count(tiles + 1, 0);
  for (const Range& r : ranges)
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) ++count[static_cast<size_t>(y) * spans->columns_ + x];
  PageVector<uint32_t> start(tiles + 1, 0);
  for (size_t t = 0; t < tiles; ++t) start[t + 1] = start[t] + count[t];
  PageVector<DistanceSpan> binned(start[tiles]);
  PageVector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const uint32_t b : order) {
    const DistanceSpan& span = footprints[b].span;
    for (int y = ranges[b].y0; y <= ranges[b].y1; ++y)
      for (int x = ranges[b].x0; x <= ranges[b].x1; ++x) {
        const size_t t = static_cast<size_t>(y) * spans->columns_ + x;
        uint32_t& f = fill[t];
        if (f > start[t] && span.near <= binned[f - 1].far)
          binned[f - 1].far = std::max(binned[f - 1].far, span.far);
        else
          binned[f++] = span;
      }
  }
  PageVector<uint32_t> merged(tiles, 0);
  for (size_t t = 0; t < tiles; ++t) merged[t] = fill[t] - start[t];
  spans->first_.assign(tiles + 1, 0);
  for (size_t t = 0; t < tiles; ++t) spans->first_[t + 1] = spans->first_[t] + merged[t];
  spans->spans_.resize(spans->first_[tiles]);
  for (size_t t = 0; t < tiles; ++t)
    std::copy_n(binned.begin() + start[t], merged[t], spans->spans_.begin() + spans->first_[t]);
  return spans;
}

std::span<const DistanceSpan> CameraBrickSpans::at(double px, double py) const {
  // × 1/tile is ÷ tile exactly: the tile is a power of two.
  const double tx = std::floor(px * per_tile_), ty = std::floor(py * per_tile_);
  const int x = tx < 0 ? 0 : tx >= columns_ ? columns_ - 1 : static_cast<int>(tx);
  const int y = ty < 0 ? 0 : ty >= rows_ ? rows_ - 1 : static_cast<int>(ty);
  const size_t t = static_cast<size_t>(y) * columns_ + x;
  return {spans_.data() + first_[t], first_[t + 1] - first_[t]};
}

std::unique_ptr<LightBrickSpans> LightBrickSpans::build(const ImplicitObject& object,
                                                        const glm::dvec3& light, double budget,
                                                        int node) {
  if (!object.bricks()) return nullptr;
  // The world bounding sphere of the object's box (its corners through the placement).
  const glm::dmat4& m = object.world_from_object();
  const glm::dvec3 lo = object.bounds().lo, hi = object.bounds().hi;
  const glm::dvec3 centre(m * glm::dvec4(0.5 * (lo + hi), 1.0));
  double radius = 0;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    radius = std::max(radius, glm::length(glm::dvec3(m * glm::dvec4(p, 1.0)) - centre));
  }
  const double distance = glm::length(centre - light);
  // Clearly outside: the sphere's cone from the light is then under 2·asin(1/1.1) ≈ 130°.
  if (!(radius > 0) || !(distance > 1.1 * radius) || !std::isfinite(distance)) return nullptr;
  CameraDesc desc;
  desc.eye = light;
  desc.target = centre;
  // Any up not along the view: the axis least aligned with it.
  const glm::dvec3 view = (centre - light) / distance;
  const glm::dvec3 a = glm::abs(view);
  desc.up = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0) : a.y <= a.z ? glm::dvec3(0, 1, 0)
                                                                          : glm::dvec3(0, 0, 1);
  // The square image holds the sphere's cone with a margin, so no brick lands near its edge.
  const double half_angle = std::asin(radius / distance);
  desc.fov = std::min(179.0, 2 * half_angle * 180 / std::numbers::pi * 1.05 + 0.5);
  const Camera camera(desc, image_size, image_size);
  std::unique_ptr<LightBrickSpans> spans(new LightBrickSpans(camera, m, light));
  spans->spans_ = CameraBrickSpans::build(object, camera, image_size, image_size, budget, node);
  if (!spans->spans_) return nullptr;
  return spans;
}

std::optional<CandidateSpans> LightBrickSpans::candidate_spans(const RayQuery& query) const {
  // The query's ray in world space: its origin moved back by t_offset, through the placement.
  const glm::dvec3 o_object = query.origin - query.t_offset * query.direction;
  const glm::dvec3 o(world_from_object_ * glm::dvec4(o_object, 1.0));
  const glm::dvec3 d(world_from_object_ * glm::dvec4(query.direction, 0.0));
  const double d2 = glm::dot(d, d);
  // Where the ray's line passes the light (the shadow ray ends there) and its pixel.
  const double t_light = glm::dot(light_ - o, d) / d2;
  double px, py;
  // A start behind the light, or a line outside the image, meets no brick: the image holds
  // the bounding sphere's whole cone from the light, with a margin.
  if (!camera_.project(o, px, py) || px < -1 || py < -1 || px > image_size + 1 ||
      py > image_size + 1)
    return CandidateSpans{{}, 0, 1};
  return CandidateSpans{spans_->at(px, py), t_light, -1 / std::sqrt(d2)};
}

}  // namespace zs
