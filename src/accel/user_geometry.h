// accel/user_geometry: the adapter between Embree's user-geometry callbacks and ImplicitObject —
// the whole Embree contract (valid lanes, tnear < t < tfar, write on accept) lives here.
#pragma once

#include <embree3/rtcore.h>

#include "core/stats.h"
#include "geom/implicit.h"

namespace zs {

/// One ray of a packet as the callbacks see it (EmbreeScene::intersect_packet and
/// occluded_packet), found by the
/// Embree ray's `id`: Embree may split or reorder a packet before calling back.
struct PacketLane {
  const glm::dvec3* origin = nullptr;  ///< the double ray, as RayContext::origin
  const glm::dvec3* direction = nullptr;
  const PolynomialSource* const* sources = nullptr;  ///< as RayContext::sources
  EvalStats* object_stats = nullptr;  ///< the lane's own counters, or null: the context's
  Root root;                          ///< as RayContext::root, for this lane
};

/// Embree's intersect context extended with what our callbacks report back. Embree passes the
/// context pointer through to the callbacks, so they can reach these fields (Embree tutorials,
/// "IntersectContext" extension).
struct RayContext {
  RTCIntersectContext embree;       ///< must stay the first member
  EvalStats* object_stats = nullptr;  ///< one per object, indexed like the scene's objects
  Root root;                        ///< double-precision root of the last accepted implicit hit
  double spread = 0;                ///< pixel footprint growth per unit t (0: unknown)
  /// The ray in double precision, as the caller gave it: implicit objects are intersected with
  /// it, not with Embree's float copy (which only steers the traversal), so that a coherent
  /// restriction and a per-ray Jet restriction see the same ray. Null: use Embree's ray.
  const glm::dvec3* origin = nullptr;
  const glm::dvec3* direction = nullptr;
  /// Per object (indexed like object_stats), a source of the ray's polynomial restriction, or
  /// null (roots/coherent, roots/pencil); null as a whole when the ray has none (any ray but a
  /// camera ray or a shadow ray toward a light with pencils).
  const PolynomialSource* const* sources = nullptr;
  /// A packet's lanes, indexed by the Embree ray id; null for a single ray. The intersect and
  /// occluded callbacks then read each lane's ray, sources and counters from here, and the
  /// intersect callback writes the lane's root here.
  PacketLane* lanes = nullptr;
};

/// What a user geometry's callbacks get as user data.
struct ImplicitGeometry {
  const ImplicitObject* object = nullptr;
  int index = 0;  ///< the object's index, for its statistics
  /// The world point Embree's coordinates are relative to (EmbreeScene's frame origin): rays
  /// and boxes reach Embree as world − frame_origin, so float keeps digits near the camera.
  glm::dvec3 frame_origin{0};
};

/// Creates, commits and attaches a user geometry for `geometry` (which must outlive the scene);
/// returns its geometry ID.
unsigned attach_implicit(RTCDevice device, RTCScene scene, const ImplicitGeometry& geometry);

}  // namespace zs
