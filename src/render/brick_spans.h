// render/brick_spans: where the camera's rays can meet an object's occupied bricks
// (geom/bricks), per square tile of a few pixels: the bricks are
// projected into the image once per render, so a camera ray of a uniform marcher skips empty
// space by reading its tile's spans of distance, without a walk of the grid per ray
// (docs/architecture.md §7). The same from a point light, for the shadow rays toward it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/pages.h"
#include "geom/implicit.h"
#include "render/camera.h"
#include "roots/coherent.h"

namespace zs {

class CameraBrickSpans {
 public:
  /// The largest tile edge in pixels. Finer tiles fit the rays more closely, at more spans to
  /// build: the edge is the smallest power of two whose spans stay within a budget, 1 … this.
  static constexpr int max_tile = 16;

  /// The most spans binned over all tiles by default (RenderOptions::brick_spans_share scales it).
  static constexpr double default_budget = 1 << 21;

  /// For an object with bricks seen by a perspective camera on a W×H image; null otherwise
  /// (the rays then walk the grid themselves). `budget`: the most spans binned over all tiles
  /// before merging (the tile grows until they fit, up to max_tile). `node` 2 projects the
  /// grid's occupied 2 × 2 × 2 nodes (BrickGrid::occupied_nodes) instead of its bricks: a few
  /// times fewer to project and bin, spans up to a brick looser.
  static std::unique_ptr<CameraBrickSpans> build(const ImplicitObject& object, const Camera& camera,
                                                 int width, int height,
                                                 double budget = default_budget, int node = 1);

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
  double per_tile_ = 1;  ///< 1 / tile_, exact (a power of two)
  int columns_ = 0, rows_ = 0;
  PageVector<uint32_t> first_;  ///< per tile, where its spans start in spans_ (one more entry)
  PageVector<DistanceSpan> spans_;
};

/// The same for the shadow rays toward one point light: the occupied bricks projected from the
/// light into a square image framing the object's bounding sphere, so a shadow ray reads the
/// spans (of distance from the light) of the tile its line crosses. Only for a light well
/// outside that sphere, where one image sees all of it; a shadow ray whose line leaves the
/// image, or whose start lies behind the light, misses every brick.
class LightBrickSpans final : public PolynomialSource {
 public:
  /// The image's edge in pixels.
  static constexpr int image_size = 512;
  /// The budget its tiles are chosen within by default (CameraBrickSpans): a quarter of the
  /// camera's, since a point's shadow rays are fewer than its camera rays.
  static constexpr double default_budget = CameraBrickSpans::default_budget / 4;

  /// For an object with bricks and a point light at `light` (world), the tiles chosen within
  /// `budget`, of its bricks or (`node` 2) its 2 × 2 × 2 nodes (CameraBrickSpans::build); null
  /// where the light is not clearly outside the object's bounding sphere.
  static std::unique_ptr<LightBrickSpans> build(const ImplicitObject& object, const glm::dvec3& light,
                                                double budget = default_budget, int node = 1);

  /// The spans of the tile of the query's ray, in world t along it (CandidateSpans).
  std::optional<CandidateSpans> candidate_spans(const RayQuery& query) const override;
  /// No restriction: the strategy evaluates the field itself.
  bool restrict(const RayQuery& /*query*/, RayPolynomial& /*p*/) const override { return false; }

  /// Spans over all tiles (for tests and measurements).
  size_t size() const { return spans_->size(); }

 private:
  LightBrickSpans(const Camera& camera, glm::dmat4 world_from_object, glm::dvec3 light)
      : camera_(camera), world_from_object_(world_from_object), light_(light) {}
  Camera camera_;
  glm::dmat4 world_from_object_;
  glm::dvec3 light_;
  std::unique_ptr<CameraBrickSpans> spans_;
};

}  // namespace zs
