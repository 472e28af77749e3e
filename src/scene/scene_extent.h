// scene/scene_extent: what the renderer's number formats can hold. Rays are traced in double,
// and Embree's in float relative to the camera eye (EmbreeScene::frame_origin), where
// ray.valid() refuses any origin or direction component past 1.844e18. A scene whose camera,
// lights or objects fall outside that, or are too small to resolve at their coordinates, is
// refused while it is built, at the key that placed it, before a NaN or an abort can happen.
#pragma once

#include "scene/scene_desc.h"

namespace zs {

struct Scene;

/// How far from the eye anything Embree sees may lie: below its 1.844e18, with room for the
/// stereo eyes' offset.
constexpr double kMaxFrameDistance = 1e18;
/// The smallest object Embree's float coordinates resolve: 2^-100, far above float's smallest
/// normal number (1.2e-38), so that differences within the object stay normal too.
constexpr double kMinFrameExtent = 0x1p-100;
/// A length must be at least this fraction of its coordinates' magnitude (2^-40: 12 of the 52
/// bits of a double left to resolve it).
constexpr double kMinRelativeExtent = 0x1p-40;

/// The camera: eye, target and up finite; the view direction and image plane defined once
/// normalised; the orthographic window and stereo separation within kMaxFrameDistance. Throws
/// an input zs::Error at the camera (or its stereo key).
void check_camera_geometry(const CameraDesc& camera);

/// The built scene: the camera (as above, with the image's aspect), each light's direction, and
/// each object's world box within kMaxFrameDistance of the eye and resolvable at its
/// coordinates. Throws an input zs::Error at the camera or the object.
void check_scene_extent(const Scene& scene, const SceneDesc& desc);

}  // namespace zs
