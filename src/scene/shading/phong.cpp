// scene/shading/phong: Phong's specular lobe (r·v)^n, zeroset's default model.
#include <algorithm>

#include <glm/geometric.hpp>

#include "scene/shading_model.h"

namespace zs {
namespace {

double phong_specular(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v,
                      double n_dot_l, double shininess) {
  // B. T. Phong, "Illumination for computer generated pictures", CACM 18(6), 1975.
  const glm::dvec3 reflected = 2 * n_dot_l * n - l;
  const double r_dot_v = std::max(0.0, glm::dot(reflected, v));
  return lobe(r_dot_v, shininess);
}

}  // namespace

const ShadingModel& phong_model() {
  static const ShadingModel model{"phong",
                                  "Phong: specular (r·v)^shininess, r the mirror direction of the light",
                                  phong_specular};
  return model;
}

}  // namespace zs
