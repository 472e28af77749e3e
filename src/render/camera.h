// render/camera: primary rays for pixel positions, by the convention of docs/architecture.md §4.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "roots/coherent.h"
#include "scene/scene_desc.h"

namespace zs {

/// A primary ray: origin and unit direction.
struct CameraRay {
  glm::dvec3 origin{0};
  glm::dvec3 direction{0, 0, -1};
};

/// Pinhole (perspective) or orthographic camera for a W×H image.
class Camera {
 public:
  Camera(const CameraDesc& desc, int width, int height);
  /// One eye of a stereo pair: the eye moved by `eye_offset` along the right vector u, looking
  /// the same way, its image window shifted so that the plane at distance `convergence` is seen
  /// the same as from the centre (an off-axis, asymmetric frustum: no toe-in).
  Camera(const CameraDesc& desc, int width, int height, double eye_offset, double convergence);

  /// The ray through image position (px, py) in pixels: x from the left edge, y from the top
  /// edge; the centre of pixel (i, j) is (i + 0.5, j + 0.5).
  /// Inline: a packet's rays stay in registers (render/packet) instead of going through a
  /// returned struct in memory, whose reload stalled on store forwarding.
  CameraRay ray(double px, double py) const {
    const double fx = (2 * px / width_ - 1) * half_height_ * aspect_ + shift_;
    const double fy = (1 - 2 * py / height_) * half_height_;
    if (orthographic_) return {eye_ + fx * u_ + fy * v_, -w_};
    return {eye_, glm::normalize(fx * u_ + fy * v_ - w_)};
  }

  /// The rays through (px[k], py[k]), k < n, as ray() gives them, bit for bit: origins and
  /// unit directions as separate coordinates. A loop over the lanes of each step (the §4 sums,
  /// the square root and the division in vector registers) instead of one ray's chain of
  /// dependent operations after another's: a camera packet's rays (render/packet).
  /// n ≤ max_lanes.
  void rays(const double* px, const double* py, int n, double* ox, double* oy, double* oz,
            double* dx, double* dy, double* dz) const;
  static constexpr int max_lanes = 16;

  /// How fast a pixel's footprint grows with distance: the angle one pixel subtends
  /// (perspective), 0 for orthographic views whose footprint does not grow.
  double pixel_spread() const { return orthographic_ ? 0.0 : 2 * half_height_ / height_; }
  /// A pixel's width where rays start: the view height over the rows (orthographic), 0 for a
  /// pinhole.
  double pixel_width() const { return orthographic_ ? 2 * half_height_ / height_ : 0.0; }

  /// The same rays as affine functions of (px, py), direction not normalised (roots/coherent).
  AffineRays affine_rays() const;

  bool orthographic() const { return orthographic_; }
  /// The pinhole: the origin of every ray of a perspective camera.
  const glm::dvec3& eye() const { return eye_; }
  /// The image position (px, py) whose ray passes through p: the inverse of ray(). False for a
  /// perspective camera when p is not in front of the eye (no ray of the camera passes there).
  bool project(const glm::dvec3& p, double& px, double& py) const;

 private:
  glm::dvec3 eye_, u_, v_, w_;
  bool orthographic_;
  double half_height_;  ///< tan(fov/2), or view height / 2 when orthographic
  double shift_ = 0;    ///< horizontal window shift of a stereo eye: −offset / convergence
  double aspect_;
  int width_, height_;
};

}  // namespace zs
