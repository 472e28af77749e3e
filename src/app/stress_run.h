// app/stress_run: one cell of the extremes table — a case rendered with one strategy and
// precision, measured against the case's long-double reference (app/stress_reference).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/stress_cases.h"
#include "app/stress_reference.h"
#include "app/tuning.h"
#include "render/integrator.h"

namespace zs {

/// A case's reference, computed once for all its cells.
struct StressReference {
  ReferenceRender render;
  std::vector<bool> tangent;  ///< pixels set aside (compare's tangent_pixels on the reference)
  long hits = 0;              ///< reference hits outside the tangent pixels
  double seconds = 0;
};

/// What one render of a case measured.
struct StressCell {
  std::string strategy;   ///< registry name, or "embree" for mesh-only cases
  std::string precision;  ///< "float" or "double"
  std::string error;      ///< non-empty: not run (e.g. a polynomial-only strategy, f is not one)
  long pixels = 0;
  long compared = 0;       ///< pixels outside the tangent set
  long false_hits = 0, false_misses = 0;
  long tangent_pixels = 0, tangent_mismatches = 0;
  long nonfinite_pixels = 0;  ///< any NaN or ±inf in colour or normal, NaN in depth
  double evals_per_pixel = 0;
  double evals_per_ray = 0;   ///< evaluations of f (and ∇f) over primary + shadow rays
  uint64_t nonfinite_evals = 0;  ///< evaluations of f that gave NaN or ±inf (all objects)
  uint64_t singular_normals = 0;
  double depth_error_max = 0;    ///< max |Δt| where both hit, over the scene's length scale
  double seconds = 0;
  std::vector<std::string> warnings;  ///< per-object warnings, as `zeroset render` prints them
  RenderResult result;                ///< the render itself (kept for tests; dropped by the table)

  long mismatches() const { return false_hits + false_misses; }
  double mismatch_rate() const {
    return compared ? static_cast<double>(mismatches()) / static_cast<double>(compared) : 0;
  }
};

/// The scene of `c` at `size`² pixels, one sample per pixel, with `strategy` and `precision`
/// for every implicit object (empty: as the case says). `reference` selects the reference scene.
Scene build_stress_scene(const StressCase& c, int size, const std::string& strategy,
                         const std::string& precision, bool reference = false,
                         const Tuning& tuning = {});

StressReference make_stress_reference(const StressCase& c, int size);

/// Renders `c` with `strategy` in `precision` and compares it with `reference`. A strategy
/// that cannot serve the case's fields gives a cell with `error` set.
StressCell run_stress_cell(const StressCase& c, const StressReference& reference, int size,
                           const std::string& strategy, const std::string& precision, int threads = 0,
                           const Tuning& tuning = {});

/// Pixels of `film` with a NaN or ±inf colour or normal, or a NaN depth.
long count_nonfinite_pixels(const Film& film);

}  // namespace zs
