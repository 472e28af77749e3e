// geom/implicit: an implicit object — compiled field, bounds, root finder and placement — and
// the two phases of a hit: find t (cheap, per candidate), then the surface at t (once, closest).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "expr/expr.h"
#include "geom/bounds.h"
#include "geom/bricks.h"
#include "geom/placement.h"
#include "math/dual.h"
#include "roots/coherent.h"
#include "roots/root_finder.h"

namespace zs {

/// The surface at the closest hit, in world space.
struct SurfacePoint {
  glm::dvec3 position{0};  ///< on the side of the surface the ray came from
  glm::dvec3 normal{0};    ///< unit ∇f direction (points to f > 0)
  double position_error = 0;  ///< bound on each coordinate's distance from the true hit
  bool singular = false;      ///< ∇f vanished or was not finite: `normal` is a fallback
  glm::dvec3 object_position{0};  ///< the hit in the object's own coordinates (for textures)
  glm::dvec3 object_normal{0};    ///< unit ∇f in object coordinates
};

/// f(x, y, z) = 0 inside `bounds`, placed in the world by `world_from_object`.
class ImplicitObject {
 public:
  ImplicitObject(std::string name, expr::Tape field, Bounds bounds,
                 std::shared_ptr<const RootFinder> finder, std::string strategy_label,
                 const glm::dmat4& world_from_object = glm::dmat4(1.0));

  /// The first root along the world ray o + t·d for t in [t_min, t_max]; t is a world ray
  /// parameter (the transform maps rays affinely, so t is the same in object space).
  /// `spread` is the pixel footprint per unit t (see RayQuery), 0 when unknown.
  /// `source`, when given, may supply the polynomial restriction of the ray (a camera ray's
  /// coherent restriction, roots/coherent) in place of the strategy's own Jet evaluation.
  std::optional<Root> first_hit(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                double t_max, EvalStats& stats, double spread = 0,
                                const PolynomialSource* source = nullptr) const;
  /// The rays of first_hits and occluded_many: first_hit's arguments per ray, by coordinate
  /// (world space). The coordinates and t ranges are Bounds::clip_rays' own arrays, so that an
  /// object placed by the identity clips them where they lie (no copy per packet); the lanes
  /// from the caller's count on are the object's to overwrite (it pads them for the clip).
  struct HitRays {
    ClipRays8 rays;
    EvalStats* stats[Bounds::max_clip_rays];
    const PolynomialSource* source[Bounds::max_clip_rays];
    /// Ray i's origin, direction and range (the stats and source are the caller's to set).
    void set(int i, const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) {
      rays.ox[i] = o.x, rays.oy[i] = o.y, rays.oz[i] = o.z;
      rays.dx[i] = d.x, rays.dy[i] = d.y, rays.dz[i] = d.z;
      rays.t_min[i] = t_min, rays.t_max[i] = t_max;
    }
  };
  /// Whether first_hits searches the rays together: the strategy has a wide path
  /// (RootFinder::has_wide_path; docs/architecture.md §7, "Rays in lanes"). Otherwise it clips
  /// them together and searches them one by one.
  bool wide() const { return wide_; }
  /// first_hit for rays 0 .. count of `rays` at once (count ≤ max_wide_rays): roots[i], and the
  /// work counted in rays.stats[i], are first_hit's for ray i with `spread`.
  void first_hits(HitRays& rays, int count, double spread, std::optional<Root>* roots) const;
  /// occluded for rays 0 .. count at once (count ≤ max_wide_rays): blocked[i], and the work
  /// counted in rays.stats[i], are occluded's for ray i.
  void occluded_many(HitRays& rays, int count, bool* blocked) const;
  /// Whether the surface crosses o + t·d for some t in [t_min, t_max].
  /// `source`, when given, may supply the polynomial restriction of the ray (a shadow ray's
  /// line pencil, roots/pencil); counted in stats.shadow_restrictions or shadow_fallbacks.
  bool occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                EvalStats& stats, const PolynomialSource* source = nullptr) const;
  /// Position, normal and error bound for a hit found by first_hit on the same ray.
  SurfacePoint surface_at(const glm::dvec3& o, const glm::dvec3& d, const Root& root,
                          EvalStats& stats) const;
  /// surface_at for n hits on this object at once (o[i], d[i], roots[i] → out[i]), each the
  /// same bits as surface_at on its own: the packet shading path's entry, where the gradients
  /// can share one vector evaluation of the tape.
  void surfaces_at(int n, const glm::dvec3* o, const glm::dvec3* d, const Root* roots,
                   EvalStats& stats, SurfacePoint* out) const;

  /// Corners of a world-space box containing the bounds.
  std::pair<glm::dvec3, glm::dvec3> world_box() const;

  const std::string& name() const { return name_; }
  const expr::Tape& field() const { return field_; }
  const Bounds& bounds() const { return bounds_; }
  const std::string& strategy_label() const { return strategy_label_; }
  const glm::dmat4& world_from_object() const { return world_from_object_; }

  /// Interval culling of empty space (geom/bricks): splits the bounds box into res³ bricks and
  /// from then on searches only the runs of non-empty bricks along each ray, in order; 0 turns
  /// it off. Call after `strategy` is set: a polynomial strategy's runs get their
  /// polynomial from the ray's whole-span restriction by a Taylor shift, not a new restriction.
  void set_bricks(int res);
  /// The brick grid, or null when culling is off.
  const BrickGrid* bricks() const { return bricks_.get(); }

  /// The registry's entry (roots/root_finder): its name and the traits the renderer asks for;
  /// null for an object made without the registry.
  const StrategyInfo* strategy = nullptr;
  Precision precision = Precision::double_;  ///< the strategy's arithmetic (for error bounds)
  StrategyOptions strategy_options;  ///< every option's value, defaults included
  int front_material = 0;  ///< index into the scene's materials
  int back_material = 0;   ///< seen from inside (where f < 0)

 private:
  /// The ray in object space, clipped to the bounds and with the origin moved to the entry
  /// point; `offset` is the t of that new origin. Nothing when the ray misses the bounds.
  std::optional<RayQuery> local_query(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                      double t_max, double& offset) const;
  /// local_query for rays 0 .. count at once, their clips as one (Bounds::clip_rays): bit i
  /// of the result says whether ray i meets the bounds, and then queries[i] and offsets[i] are
  /// local_query's. Pads the lanes of `rays` from count on.
  unsigned local_queries(HitRays& rays, int count, RayQuery* queries, double* offsets) const;
  /// first_hit from its local query on (t in the query's frame, `offset` added at the end).
  std::optional<Root> first_in(RayQuery& q, double offset, EvalStats& stats,
                               const PolynomialSource* source) const;
  /// occluded from its local query on.
  bool occluded_in(RayQuery& q, EvalStats& stats, const PolynomialSource* source) const;
  /// The first root of q, looking on past poles (non-polynomial fields).
  std::optional<Root> search(const RayQuery& q, EvalStats& stats) const;
  struct RestrictedBatch;
  /// local_query for rays[0 .. count), then each ray in the bounds whose source restricts it
  /// (not through bricks) into `batch`, for the strategy's *_restricted calls; each other ray
  /// in the bounds to alone(i, query, offset). `shadow`: counted as occluded_in counts a pencil.
  template <class Alone>
  void restrict_batch(HitRays& rays, int count, double spread, bool shadow,
                      RestrictedBatch& batch, Alone&& alone) const;
  struct WideBatch;
  /// The queries and runs of rays[0 .. count) as first_hit (or, `any`, occluded) makes them,
  /// for a wide search; rays that miss the bounds are left out.
  void prepare_wide(HitRays& rays, int count, double spread, bool any, WideBatch& batch) const;
  /// Calls run(a, b) for the runs of q that search_bricks searches, in its order, until run
  /// returns true: the parts of the tile's candidate spans within q (`source`), or else the
  /// runs of non-empty bricks of the grid walk.
  template <class Run>
  void for_each_run(const RayQuery& q, const PolynomialSource* source, Run&& run) const;
  /// first_hit / occluded through the brick grid: the runs of non-empty bricks of q in order.
  std::optional<Root> search_bricks(const RayQuery& q, EvalStats& stats,
                                    const PolynomialSource* source, bool any) const;
  /// ∇f at p (object space), and f itself in `value`.
  glm::dvec3 object_gradient(const glm::dvec3& p, EvalStats& stats, double& value) const;
  /// surface_at from the object-space hit p (direction ld) on, given ∇f = g and f = value there.
  SurfacePoint surface_from(const glm::dvec3& o, const glm::dvec3& d, const Root& root,
                            const glm::dvec3& ld, const glm::dvec3& p, glm::dvec3 g,
                            double value, EvalStats& stats) const;

  /// surface_from for the lanes of surfaces_at's vector pass (f[l]: f and ∇f at p[l]), the
  /// lanes side by side; each out[l] surface_from's bits.
  void surfaces_from(int count, const glm::dvec3* o, const glm::dvec3* d, const Root* roots,
                     const glm::dvec3* ld, const glm::dvec3* p, const Dual<double, 3>* f,
                     EvalStats& stats, SurfacePoint* out) const;
  /// What a float strategy's rounding adds to a hit's distance from the surface (object
  /// units), at p where |∇f| = length.
  double float_band(const glm::dvec3& p, double length) const;

  std::string name_;
  expr::Tape field_;
  Bounds bounds_;
  std::shared_ptr<const RootFinder> finder_;
  std::string strategy_label_;
  glm::dmat4 world_from_object_;
  glm::dmat4 object_from_world_;
  glm::dmat3 normal_to_world_;  ///< (M⁻¹)ᵀ of the linear part
  std::shared_ptr<const BrickGrid> bricks_;
  bool derive_polynomial_ = false;  ///< runs take shifted copies of the whole-span polynomial
  bool wide_ = false;               ///< first_hits goes through RootFinder::first_roots
  Placement to_object_;  ///< object_from_world_, with the identity's shortcut
  double stretch_;       ///< Frobenius norm of world_from_object_'s linear part
};

}  // namespace zs
