// render/coherent_shadow: shadow rays handed to each implicit object's polynomial strategy as
// one line-pencil restriction (roots/pencil) per object and light — the lines through a point
// light, or along a directional light — instead of one Jet evaluation of the tape per ray; and
// to each other object with bricks the spans its point lights' shadow rays can meet them in
// (render/brick_spans).
#pragma once

#include <memory>
#include <vector>

#include "accel/embree_scene.h"
#include "render/brick_spans.h"
#include "roots/pencil.h"
#include "scene/scene.h"

namespace zs {

/// Per render: for each light and each implicit object served by a polynomial strategy, the
/// pencil of the light's shadow rays in the object's space — one fit, or for a point light close
/// to the bounds a grid of tiles (LinePencil::tiles_per_side). Pairs the pencil cannot serve
/// well (a point light inside the bounds, or nearer than max_tiles_per_side tiles can cover)
/// get none, and their rays keep the Jet evaluation. Off with `enabled` false
/// (RenderOptions::coherent or coherent_shadows false). With `light_spans`, each pair of a
/// point light and an object with bricks (geom/bricks) that has no pencil gets the light's brick
/// spans (LightBrickSpans, binned within `spans_share` of its default budget, of the grid's
/// bricks or, `spans_node` 2, its 2 × 2 × 2 nodes) instead of a walk of the grid per ray
/// (RenderOptions::brick_spans, light_spans_node).
class CoherentShadows {
 public:
  /// The pencils' Jet evaluations ((n+1)² per tile) are counted in `stats`.
  CoherentShadows(const Scene& scene, ObjectStats& stats, bool enabled = true,
                  bool light_spans = true, double spans_share = 1, int spans_node = 1);

  /// Pencils built (light × object pairs served, tiled or not): RenderStats::shadow_pencils.
  int count() const { return active_; }
  /// Fits built: Σ tiles² over the pencils (count() when none is tiled).
  int fits() const { return fits_; }
  /// Light × object pairs served by brick spans.
  int light_spans() const { return static_cast<int>(spans_.size()); }
  /// Whether any light has a source for any object (pencil or spans).
  bool serves_any() const { return active_ > 0 || !spans_.empty(); }
  /// The wall time building the lights' brick spans took (s; 0 without them).
  double spans_seconds() const { return spans_seconds_; }

  /// Per object (indexed like the scene's objects) the source for shadow rays toward light
  /// `light` (index into scene.lights), null entries where there is none; null when no object
  /// has one. Rays toward the light: from any point, along the light's position minus it (point
  /// light) or against its direction (directional light). `spans` false: the pencils only, as
  /// without light_spans.
  const PolynomialSource* const* sources(size_t light, bool spans = true) const;

 private:
  void build_pencils(const Scene& scene, ObjectStats& stats);

  size_t objects_ = 0;
  std::vector<std::unique_ptr<LinePencil>> pencils_;  ///< [light·objects + object], null: none
  std::vector<std::unique_ptr<LightBrickSpans>> spans_;  ///< the pairs with brick spans
  std::vector<const PolynomialSource*> pointers_;     ///< pencils or spans, as sources
  std::vector<bool> lit_;                             ///< per light: any pencil or spans
  std::vector<const PolynomialSource*> pencil_pointers_;  ///< pointers_ without the spans
  std::vector<bool> pencil_lit_;                          ///< per light: any pencil
  int active_ = 0;
  int fits_ = 0;
  double spans_seconds_ = 0;
};

}  // namespace zs
