// render/volume: ray marching through a scene's volumes — emission and absorption composited
// front to back up to the first opaque surface, and the transmittance shadow rays see.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/volume.h"
#include "scene/scene.h"

namespace zs {

/// What marching cost, and how much the result depends on the step.
struct VolumeStats {
  uint64_t rays = 0;                ///< camera and reflection rays that crossed a volume
  uint64_t samples = 0;             ///< density samples on those rays (one per volume per step)
  uint64_t early_terminations = 0;  ///< rays stopped once the accumulated opacity passed 0.999
  uint64_t shadow_rays = 0;         ///< shadow rays that crossed a volume
  uint64_t shadow_samples = 0;
  uint64_t nonfinite = 0;           ///< density expressions that were not finite (taken as 0)
  /// Step doubling: per ray, the largest channel difference between the colour composited with
  /// the step and with every other sample at twice the step. Sum (for the mean) and maximum.
  double doubling_sum = 0;
  double doubling_max = 0;

  VolumeStats& operator+=(const VolumeStats& other);
};

/// Light a ray picks up inside volumes, and how much of what lies behind gets through.
struct VolumeSegment {
  glm::dvec3 color{0};      ///< emitted light composited front to back
  double transmittance = 1;  ///< e^(−∫μ ds); 0 after early termination
};

/// The volumes of a scene, marched together (overlapping volumes add their opacities).
class VolumeSet {
 public:
  /// `lights` light the volumes with `shading = "lit"`.
  VolumeSet(const std::vector<Volume>& volumes, const std::vector<Light>& lights);

  /// Marches o + t·d (d unit, so t is distance) over [t_min, t_max]: in each stretch where the
  /// same volumes overlap, equal steps no longer than the smallest of their steps, one sample in
  /// each step (at its midpoint, or at an offset fixed per ray when a volume jitters), α_i = 1 − e^(−μ_i·Δs), and front to back
  /// c ← c + (1 − α_acc)·α_i·c_i, α_acc ← α_acc + (1 − α_acc)·α_i, stopping when α_acc > 0.999.
  VolumeSegment march(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                      VolumeStats& stats) const;

  /// e^(−∫μ ds) along o + t·d over [t_min, t_max], sampled as march does; 0 once below 0.001.
  double transmittance(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                       VolumeStats& stats) const;

  bool empty() const { return volumes_.empty(); }

 private:
  /// Where a ray is inside one volume, with the ray in that volume's space.
  struct Span {
    double t0, t1;
    const Volume* volume;
    glm::dvec3 origin, direction;
  };
  /// The spans of o + t·d in [t_min, t_max], into `spans` (cleared first).
  void spans(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
             std::vector<Span>& spans) const;
  template <bool with_color>
  VolumeSegment integrate(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                          VolumeStats& stats) const;

  /// A lit sample's colour: the light term with −∇density as the normal, turned to face the viewer;
  /// no shadows inside volumes (a shadow ray per sample would multiply the cost by the steps).
  glm::dvec3 lit_color(const Volume& volume, const glm::dvec3& local, const glm::dvec3& world,
                       const glm::dvec3& d, const glm::dvec3& albedo) const;

  std::vector<const Volume*> volumes_;
  const std::vector<Light>& lights_;
};

}  // namespace zs
