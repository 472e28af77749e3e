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

void Camera::rays(const double* __restrict px, const double* __restrict py, int n,
                  double* __restrict ox, double* __restrict oy, double* __restrict oz,
                  double* __restrict dx, double* __restrict dy, double* __restrict dz) const {
  // ray()'s operations in its order, each over all lanes: fx·u + fy·v − w as glm sums it,
  // then glm::normalize, v · (1 / sqrt((x² + y²) + z²)). The members in locals and one loop
  // per projection, so that the compiler vectorises the lanes.
  const double w = width_, h = height_, half = half_height_, aspect = aspect_, shift = shift_;
  const glm::dvec3 e = eye_, u = u_, v = v_, back = w_;
  double fx[max_lanes], fy[max_lanes];
  for (int k = 0; k < n; ++k) {
    fx[k] = (2 * px[k] / w - 1) * half * aspect + shift;
    fy[k] = (1 - 2 * py[k] / h) * half;
  }
  if (orthographic_) {
    for (int k = 0; k < n; ++k) {
      ox[k] = e.x + fx[k] * u.x + fy[k] * v.x;
      oy[k] = e.y + fx[k] * u.y + fy[k] * v.y;
      oz[k] = e.z + fx[k] * u.z + fy[k] * v.z;
      dx[k] = -back.x, dy[k] = -back.y, dz[k] = -back.z;
    }
    return;
  }
  for (int k = 0; k < n; ++k) {
    ox[k] = e.x, oy[k] = e.y, oz[k] = e.z;
    const double x = fx[k] * u.x + fy[k] * v.x - back.x;
    const double y = fx[k] * u.y + fy[k] * v.y - back.y;
    const double z = fx[k] * u.z + fy[k] * v.z - back.z;
    const double inverse = 1.0 / std::sqrt(x * x + y * y + z * z);
    dx[k] = x * inverse, dy[k] = y * inverse, dz[k] = z * inverse;
  }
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
