// scene/shading/blinn_phong: Blinn's half-vector lobe (n·h)^n, the model of SURFER (jsurf's
// rendering/cpu/Shader.java).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "scene/shading_model.h"

namespace zs {
namespace {

double blinn_phong_specular(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v,
                            double /*n_dot_l*/, double shininess) {
  // J. F. Blinn, "Models of light reflection for computer synthesized pictures", SIGGRAPH 1977.
  // For the same exponent the lobe is wider than Phong's: with l, v and n in one plane, the
  // angle from n to h is half the angle from r to v.
  const glm::dvec3 sum = l + v;
  const double length = std::sqrt(glm::dot(sum, sum));
  if (!(length > 0)) return 0;  // light exactly behind the viewer's line: no half vector
  const double n_dot_h = std::max(0.0, glm::dot(n, sum) / length);
  return lobe(n_dot_h, shininess);
}

}  // namespace

const ShadingModel& blinn_phong_model() {
  static const ShadingModel model{"blinn-phong",
                                  "Blinn–Phong: specular (n·h)^shininess, h halfway between light and viewer",
                                  blinn_phong_specular};
  return model;
}

}  // namespace zs
