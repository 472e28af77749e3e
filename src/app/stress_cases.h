// app/stress_cases: the scenes of the extremes suite (issue 5) — far offsets, extreme scales,
// tangent rays, singular points, high degree, undefined and overflowing fields, rays from inside,
// degenerate bounds and meshes. `zeroset stress` tabulates them; tests/extremes asserts on them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace zs {

/// One case: a scene (TOML text, plus whatever code adds) and the scene its reference is
/// computed from (usually the same; for meshes the analytic surface they tessellate).
struct StressCase {
  std::string id;     ///< short, unique: "offset-1e6"
  std::string group;  ///< "offset", "scale", "tangent", "singular", "degree", "undefined",
                      ///< "inside", "mesh", "camera"
  std::string title;  ///< what the case is, for the table
  std::string toml;   ///< the scene; [render] width/height/samples are set by the runner
  /// Changes the built scene before rendering (meshes generated in code, bounds no scene file
  /// may write); null when the TOML says everything.
  std::function<void(Scene&)> modify;
  /// The reference scene, when it differs from `toml` (meshes: the implicit surface they
  /// approximate); empty: the same scene.
  std::string reference_toml;
  /// `modify` for the reference scene.
  std::function<void(Scene&)> modify_reference;
  bool mesh_only = false;  ///< no implicit object is rendered: one column, no strategies
  /// Offset of the whole scene from the origin, or its scale (1 when not that kind of case).
  double offset = 0, scale = 1;
};

/// Every case of the suite, in table order.
std::vector<StressCase> stress_cases();

/// The case called `id`, or nullptr.
const StressCase* find_stress_case(const std::vector<StressCase>& cases, const std::string& id);

/// A lat-long tessellation of the sphere of radius `radius` about the origin with
/// 2·rings·segments triangles (counter-clockwise seen from outside).
TriangleMesh sphere_mesh(int rings, int segments, double radius);

/// An n×n grid of the square [-1, 1]² in the plane z = 0 (2n² triangles), plus `junk`
/// degenerate triangles: repeated indices, zero-area slivers and corners with NaN and ±inf.
TriangleMesh grid_mesh_with_junk(int n, int junk);

}  // namespace zs
