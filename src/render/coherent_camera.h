// render/coherent_camera: the camera's primary rays handed to each implicit object's polynomial
// strategy as one coherent restriction (roots/coherent) per object and image, evaluated per row
// and per pixel — SURFER's scheme — instead of one Jet evaluation of the tape per ray; and to
// each object with bricks the spans of its tile where the ray can meet them (render/brick_spans).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "accel/embree_scene.h"
#include "render/brick_spans.h"
#include "render/camera.h"
#include "roots/coherent.h"
#include "scene/scene.h"

namespace zs {

/// Whether `object` is served by a polynomial strategy of a degree a restriction can hold: the
/// objects the camera's and the lights' coherent restrictions (render/coherent_shadow) serve.
bool takes_coherent_restriction(const ImplicitObject& object);

/// Per render: for each implicit object served by a polynomial strategy, the restriction of its
/// field to every camera ray (object space, pixel coordinates (px, py) ∈ [0, W] × [0, H]).
/// Objects of other strategies get none. Off with RenderOptions::coherent false (--tune
/// coherent=off, for measurements).
class CoherentCamera {
 public:
  /// The restrictions' Jet evaluations ((n+1)² per object) are counted in `stats`. With
  /// `enabled` false there are none. With `root_hints`, each restriction starts from the root
  /// the previous ray of its tile found (which makes a root's last bits depend on ray order).
  /// With `brick_spans`, objects with bricks (geom/bricks) get their tiles' spans, binned
  /// within `spans_share` of CameraBrickSpans::default_budget.
  CoherentCamera(const Scene& scene, const Camera& camera, ObjectStats& stats, bool enabled = true,
                 bool root_hints = true, bool brick_spans = true, double spans_share = 1);

  bool empty() const { return active_ == 0; }
  /// The wall time building the brick spans took (s; 0 without them).
  double spans_seconds() const { return spans_seconds_; }

  /// The per-tile state: a small cache of image rows per object, and the pixel sources.
  class Tile {
   public:
    /// `lanes` sets of sources live at once: one per ray of a packet (render/packet).
    /// `spans` false: the pixels leave out the brick spans (a probe tile without them,
    /// RenderOptions::brick_spans_probe), as a camera built without them.
    explicit Tile(const CoherentCamera& camera, int lanes = 1, bool spans = true);
    /// Per object (indexed like the scene's objects) the source for the camera ray through
    /// image position (px, py); null when the camera has no restriction at all. Valid until
    /// the next call for the same `lane` (0 ≤ lane < lanes).
    const PolynomialSource* const* sources(double px, double py, int lane = 0);
    /// sources(px[l], py[l], l) for the lanes l < count of a packet, in that order, into
    /// out[l]: the same sources, made object by object (a row found once for the lanes on
    /// it, the rays' lengths as one loop over the lanes).
    void sources(const double* px, const double* py, int count, const PolynomialSource* const** out);

   private:
    struct Pixel final : PolynomialSource {
      const CoherentRestriction* restriction = nullptr;  ///< null: brick spans only
      const CameraBrickSpans* spans = nullptr;          ///< null: a restriction only
      std::span<const DistanceSpan> candidates;        ///< the spans of this pixel's tile
      const CoherentRestriction::Row* row = nullptr;
      double u = 0;
      double length = 1;  ///< world |direction(px, py)|: world t = τ·length
      /// Where this ray's root on this object is kept (world t; NaN after a miss): the hint
      /// of the next ray in its pixel column of the tile. Null when hints are off.
      double* last_root = nullptr;
      /// The hint for this ray's root, read when the packet's sources are made: the root of the
      /// ray traced before the packet in this column — the pixel above, or the sample before
      /// in the same pixel (NaN: none). Read once per packet, so no lane waits on another's
      /// root and the lanes can be searched together (or one by one, to the same bits); per
      /// tile, so the same for any thread count.
      double hint = std::numeric_limits<double>::quiet_NaN();
      bool restrict(const RayQuery& query, RayPolynomial& p) const override;
      /// The pixels of one row restrict together (CoherentRestriction::restrict_many).
      const void* restrict_key() const override { return restriction ? row : nullptr; }
      void restrict_many(const PolynomialSource* const* sources, const RayQuery* const* queries,
                         int count, RayPolynomial* const* out, bool* ok) const override;
      std::optional<CandidateSpans> candidate_spans(const RayQuery& /*query*/) const override {
        if (!spans) return std::nullopt;
        return CandidateSpans{candidates};
      }
      void found(const RayQuery& query, const std::optional<Root>& root) const override;
    };
    struct Rows {
      /// A few rows, replaced round robin; allocated up front (the pixels point into them)
      /// and not zeroed: a row is written whole (CoherentRestriction::row) before it is read.
      std::unique_ptr<CoherentRestriction::Row[]> rows;
      size_t size = 0;
      size_t next = 0;
      size_t capacity = 0;
    };
    /// The row at py of object i for `lane`: a cached one, or one made in a slot no other
    /// lane points at.
    const CoherentRestriction::Row* row_for(size_t i, double py, size_t lane);
    /// The packet form of sources for lanes first_lane, first_lane + 1, ….
    void sources(const double* px, const double* py, int count, const PolynomialSource* const** out,
                 size_t first_lane);
    const CoherentCamera& camera_;
    size_t objects_;                 ///< the scene's object count: the stride of a lane's entries
    size_t lanes_;                   ///< sets of sources (a packet's rays)
    std::vector<Pixel> pixels_;      ///< lane-major: pixels_[lane · objects_ + object]
    std::vector<const PolynomialSource*> pointers_;
    std::vector<Rows> rows_;
    std::vector<double> last_roots_;  ///< per object and tile column, see Pixel::last_root
  };

 private:
  /// Per object of a polynomial strategy, its coherent restriction (objects_).
  void build_restrictions(const Scene& scene, double width, double height, ObjectStats& stats);

  std::vector<std::unique_ptr<CoherentRestriction>> objects_;  ///< null where none
  std::vector<std::unique_ptr<CameraBrickSpans>> spans_;       ///< null where none
  AffineRays world_;  ///< the camera's rays in world space
  int active_ = 0;
  double spans_seconds_ = 0;
  /// Whether a pixel's source hints the strategy with the root of the ray traced before it
  /// (RayPolynomial::hint; off when ZS_ROOT_HINTS=0). The hint makes the last bits of a root
  /// depend on the order a tile is traced in — fixed by the tile and packet shape, never by
  /// the thread count.
  bool hints_ = true;
};

}  // namespace zs
