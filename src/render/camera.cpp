#include "render/camera.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "math/transform.h"

namespace zs {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : eye_(desc.eye),
      orthographic_(desc.orthographic),
      aspect_(static_cast<double>(width) / height),
      width_(width),
      height_(height) {
  // At the vectors' own scale: an eye 1e-200 from its target still has a direction (math/transform).
  w_ = unit_vector(desc.eye - desc.target);
  u_ = unit_vector(glm::cross(unit_vector(desc.up), w_));
  v_ = glm::cross(w_, u_);
  half_height_ = orthographic_ ? 0.5 * desc.height : std::tan(0.5 * desc.fov * M_PI / 180.0);
}

Camera::Camera(const CameraDesc& desc, int width, int height, double eye_offset, double convergence)
    : Camera(desc, width, height) {
  // From eye + e·u, the point at depth D seen by the centre camera at fx lies at
  // fx·D·u − e·u: its direction at unit depth is fx − e/D.
  eye_ += eye_offset * u_;
  shift_ = -eye_offset / convergence;
}

bool Camera::project(const glm::dvec3& p, double& px, double& py) const {
  const glm::dvec3 v = p - eye_;
  double fx = glm::dot(v, u_), fy = glm::dot(v, v_);
  if (!orthographic_) {
    // ray() looks along fx·u + fy·v − w: scale v to depth 1 along −w.
    const double depth = -glm::dot(v, w_);
    if (!(depth > 0)) return false;
    fx /= depth, fy /= depth;
  }
  px = ((fx - shift_) / (half_height_ * aspect_) + 1) * 0.5 * width_;
  py = (1 - fy / half_height_) * 0.5 * height_;
  return std::isfinite(px) && std::isfinite(py);
}

AffineRays Camera::affine_rays() const {
  // fx = px·(2·h·aspect/W) − h·aspect and fy = h − py·(2·h/H), as in ray().
  const double sx = 2 * half_height_ * aspect_ / width_, sy = -2 * half_height_ / height_;
  const glm::dvec3 fu = sx * u_, fv = sy * v_;
  const glm::dvec3 f0 = (shift_ - half_height_ * aspect_) * u_ + half_height_ * v_;  // shift_: stereo eye
  AffineRays r;
  if (orthographic_) {
    r.o0 = eye_ + f0;
    r.ou = fu;
    r.ov = fv;
    r.d0 = -w_;
  } else {
    r.o0 = eye_;
    r.d0 = f0 - w_;
    r.du = fu;
    r.dv = fv;
  }
  return r;
}

}  // namespace zs
