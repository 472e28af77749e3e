// app/frames: frame sequences for `zeroset render` — a parameter swept over a range
// (`--param a=0:1:30`) or a turntable around the camera target (`--orbit N`).
#pragma once

#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace zs {

/// A parsed `--param NAME=FROM:TO:COUNT`.
struct ParamSweep {
  std::string name;
  double from = 0, to = 0;
  int count = 1;
};

/// Parses "a=0:1:30"; throws an input zs::Error at "--param" when malformed.
ParamSweep parse_param_sweep(const std::string& text);

/// Sets parameter `name` to `value` on every object of `scene` that has it, range-checked as a
/// scene file's value would be (catalogue surfaces recompute their derived values); false when
/// no object has it. `zeroset render --param` and the Python module's render(params=…).
bool set_parameter(SceneDesc& scene, const std::string& name, const Located<double>& value);

/// The scene of each frame: `sweep.name` set to the frame's value on every object that has the
/// parameter (catalogue surfaces recompute their derived values), range-checked as a scene
/// file's value would be. Throws when no object has the parameter.
std::vector<SceneDesc> sweep_frames(const SceneDesc& scene, const ParamSweep& sweep);

/// `frames` views turning the eye about the camera's up axis through its target, 360°/frames
/// apart, the first one the scene's own view.
std::vector<SceneDesc> orbit_frames(const SceneDesc& scene, int frames);

/// "out.png" → "out_0001.png" for frame 0.
std::string frame_path(const std::string& output, int frame);

}  // namespace zs
