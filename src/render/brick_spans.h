// render/brick_spans: where the camera's rays can meet an object's occupied bricks
// (geom/bricks), per square tile of a few pixels: the bricks are
// projected into the image once per render, so a camera ray of a uniform marcher skips empty
// space by reading its tile's spans of distance, without a walk of the grid per ray
// (docs/architecture.md §7).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "geom/implicit.h"
#include "render/camera.h"
#include "roots/coherent.h"

namespace zs {

class CameraBrickSpans {
 public:
  /// The largest tile edge in pixels. Finer tiles fit the rays more closely, at more spans to
  /// build: the edge is the smallest power of two whose spans stay within a budget, 1 … this.
  static constexpr int max_tile = 16;

  /// For an object with bricks seen by a perspective camera on a W×H image; null otherwise
  /// (the rays then walk the grid themselves).
  static std::unique_ptr<CameraBrickSpans> build(const ImplicitObject& object, const Camera& camera,
                                                 int width, int height);

  /// The spans of world t (distance from the eye along a unit direction) of the tile holding
  /// image position (px, py), nearest first and disjoint: every occupied brick that a ray
  /// through any position of the tile meets lies within them.
  std::span<const DistanceSpan> at(double px, double py) const;

  /// Spans over all tiles (for tests and measurements).
  size_t size() const { return spans_.size(); }
  /// The tile edge in pixels.
  int tile() const { return tile_; }

 private:
  int tile_ = 1;
  int columns_ = 0, rows_ = 0;
  std::vector<uint32_t> first_;  ///< per tile, where its spans start in spans_ (one more entry)
  std::vector<DistanceSpan> spans_;
};

}  // namespace zs
