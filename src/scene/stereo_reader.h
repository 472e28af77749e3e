// scene/stereo_reader: the stereo keys of [camera] — `stereo = { separation, convergence }` and
// `stereo_output = "pair" | "anaglyph"` — read into CameraDesc::stereo, located.
#pragma once

#include "scene/scene_desc.h"
#include "scene/toml_reader.h"

namespace zs {

/// Reads `stereo` and `stereo_output` from the [camera] table being read (call before its
/// reject_unknown); defaults: convergence = |target − eye|, separation = convergence / 30.
void read_stereo(TableReader& camera_reader, CameraDesc& camera);

}  // namespace zs
