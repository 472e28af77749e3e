// accel/embree_scene: the one acceleration structure of a scene. Implicit objects go in as
// Embree user geometry; this is the only module that includes Embree (docs/architecture.md §3).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/stats.h"
#include "geom/implicit.h"
#include "geom/mesh.h"

namespace zs {

/// Evaluation statistics per object, indexed like the objects the scene was built from.
using ObjectStats = std::vector<EvalStats>;

/// A triangle mesh placed in the world; meshes used by several instances are built once.
struct MeshInstance {
  const TriangleMesh* mesh = nullptr;
  glm::dmat4 world_from_object{1.0};
};

/// The closest hit of a ray: which object, and the root in world ray parameter t.
struct SceneHit {
  enum class Kind { implicit, mesh };
  Kind kind = Kind::implicit;
  int object = -1;  ///< index into the implicit objects, or into the mesh instances
  Root root;        ///< for meshes t from Embree and t_err = 0
  glm::dvec3 origin{0};     ///< the ray root.t refers to: as given (implicit objects) or as
  glm::dvec3 direction{0};  ///< Embree traced it, float-rounded (meshes)
  unsigned triangle = 0;    ///< meshes: the triangle, with Embree's barycentrics u, v
  float u = 0, v = 0;
};

/// One camera ray of a packet (EmbreeScene::intersect_packet): the ray and its sources, as
/// EmbreeScene::intersect takes them.
struct PacketRay {
  glm::dvec3 origin{0};
  glm::dvec3 direction{0};
  const PolynomialSource* const* sources = nullptr;
};

/// One shadow ray of a packet (EmbreeScene::occluded_packet): the ray, its t range and
/// sources, as EmbreeScene::occluded takes them.
struct OcclusionRay {
  glm::dvec3 origin{0};
  glm::dvec3 direction{0};
  double t_min = 0;
  double t_max = 0;
  const PolynomialSource* const* sources = nullptr;
  EvalStats* object_stats = nullptr;  ///< the ray's own counters (one per object), or null
};

/// The widest packet EmbreeScene::intersect_packet and occluded_packet trace (rtcIntersect8,
/// rtcOccluded8).
inline constexpr int max_packet_width = 8;

/// How a scene's rays find their objects.
enum class Traversal {
  automatic,  ///< up to ObjectList::max_objects implicit objects outside Embree (accel/
              ///< object_list), Embree for the meshes alone, and none without meshes
  embree,     ///< implicit objects as Embree user geometry beside the meshes (measurements,
              ///< tests of that path; what `automatic` does past max_objects)
};

/// Embree device + scene over fixed lists of implicit objects and mesh instances (not owned;
/// they must outlive it). Meshes go in as instances of one triangle scene per distinct mesh.
/// Embree works in float, in a frame centred on `frame_origin` (the camera, for a render):
/// float then keeps its digits where the rays are, however far the scene is from the origin.
/// A few implicit objects stay out of Embree (see Traversal): each query asks Embree for the
/// meshes, then an ObjectList for the implicit objects over what is left of the ray, and the
/// nearer hit wins; without meshes there is no Embree device or scene at all.
/// `device_config` goes to rtcNewDevice (empty: Embree's defaults). `wide` lets a packet's
/// camera rays search an object outside Embree together where its strategy has a wide path
/// (ObjectList::intersect_wide; docs/architecture.md §7) — the same hits and counts either way.
class EmbreeScene {
 public:
  EmbreeScene(const std::vector<const ImplicitObject*>& objects,
              const std::vector<MeshInstance>& meshes = {},
              const glm::dvec3& frame_origin = glm::dvec3(0),
              Traversal traversal = Traversal::automatic,
              const std::string& device_config = {}, bool wide = true);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Closest hit along o + t·d (d need not be unit) for t in (t_min, t_max). The work is
  /// counted per object in `object_stats` (one entry per object).
  /// `spread` is the ray's footprint growth per unit t (a camera ray: the pixel's angle).
  /// `sources`, when given, holds per object a source of the ray's polynomial restriction
  /// (null entries where there is none): a camera ray's coherent restriction.
  std::optional<SceneHit> intersect(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                    double t_max, ObjectStats& object_stats,
                                    double spread = 0,
                                    const PolynomialSource* const* sources = nullptr) const;
  /// The closest hits of rays[0 .. count) at once, as one Embree packet of `width` (4 or 8,
  /// ≥ count) lanes — rtcIntersect4/8 with the coherent flag; lanes from count on are invalid.
  /// hits[i] is what intersect() gives for rays[i] with the same t range, spread and stats
  /// (implicit objects: the same root, found by the same search on the same double ray).
  /// `lane_stats`, when given, holds per ray the ObjectStats that ray's implicit work is
  /// counted in instead of `object_stats` (per-pixel work planes).
  void intersect_packet(const PacketRay* rays, int count, int width, double t_min, double t_max,
                        ObjectStats& object_stats, double spread, std::optional<SceneHit>* hits,
                        ObjectStats* lane_stats = nullptr) const;
  /// Whether the device's kernels trace packets of `width` (4, 8 or 16) natively, so that
  /// callbacks see the packet as traced (RTC_DEVICE_PROPERTY_NATIVE_RAYn_SUPPORTED).
  bool native_packets(int width) const;
  /// Whether anything blocks o + t·d for t in (t_min, t_max).
  /// `sources`, when given, holds per object a source of the ray's polynomial restriction
  /// (null entries where there is none): a shadow ray's line pencil (render/coherent_shadow).
  bool occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                ObjectStats& object_stats,
                const PolynomialSource* const* sources = nullptr) const;
  /// Whether anything blocks each of rays[0 .. count), as one Embree packet of `width` (4 or 8,
  /// ≥ count) lanes — rtcOccluded4/8, flagged coherent only when there is no implicit object
  /// (Embree's coherent traversal would change their work); lanes from count on are invalid.
  /// blocked[i] is what occluded() gives for rays[i] with its t range and sources, and the work
  /// is counted as occluded() counts it: in `object_stats`, or in the ray's own object_stats.
  void occluded_packet(const OcclusionRay* rays, int count, int width, ObjectStats& object_stats,
                       bool* blocked) const;

  size_t object_count() const;
  /// Whether an Embree scene traces the rays (false: accel/object_list alone, no device).
  bool uses_embree() const;
  /// Whether the implicit objects are Embree user geometry (Traversal::embree, or many).
  bool implicits_in_embree() const;
  /// The world point Embree's float coordinates are relative to.
  const glm::dvec3& frame_origin() const;
  /// Triangle scenes built: one per distinct mesh, however many instances use it.
  size_t mesh_prototype_count() const;
  /// Wall time of rtcNewDevice in the constructor (part of a render's setup).
  double device_seconds() const;

  struct Impl;

 private:
  /// The implicit objects outside Embree (ObjectList) for one ray, after the meshes: replaces
  /// `result` when a root lies before it (or t_max when there is none).
  void intersect_implicits(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                           EvalStats* object_stats, double spread,
                           const PolynomialSource* const* sources,
                           std::optional<SceneHit>& result) const;
  /// intersect_packet's implicit half through ObjectList::intersect_wide; false where the
  /// objects cannot be searched together (nothing done).
  bool intersect_implicits_wide(const PacketRay* rays, int count, double t_min, double t_max,
                                ObjectStats& object_stats, double spread,
                                std::optional<SceneHit>* hits, ObjectStats* lane_stats) const;
  /// The Embree halves of intersect, intersect_packet, occluded and occluded_packet.
  void intersect_embree(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                        ObjectStats& object_stats, double spread,
                        const PolynomialSource* const* sources,
                        std::optional<SceneHit>& result) const;
  void intersect_packet_embree(const PacketRay* rays, int count, int width, double t_min,
                               double t_max, ObjectStats& object_stats, double spread,
                               std::optional<SceneHit>* hits, ObjectStats* lane_stats) const;
  bool occluded_embree(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                       ObjectStats& object_stats, const PolynomialSource* const* sources) const;
  void occluded_packet_embree(const OcclusionRay* rays, int count, int width,
                              ObjectStats& object_stats, bool* blocked) const;

  std::unique_ptr<Impl> impl_;
};

/// Sets flush-to-zero and denormals-are-zero on the calling thread, as Embree asks of every
/// thread that traces rays.
void set_embree_thread_state();

}  // namespace zs
