// scene/shading_model: the shading models a material chooses by name (`model = "phong"`), their
// registry, and the one light term that every lit thing (surfaces, lit volumes) adds per light.
// One model is one file in src/scene/shading/ (docs/architecture.md §9).
#pragma once

#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace zs {

/// A shading model: how much of a light's radiance a material reflects specularly toward the
/// viewer. The diffuse part (Lambert, colour · n·l) is common to every model.
struct ShadingModel {
  std::string_view name;     ///< as written in `[material.NAME] model = "…"`
  std::string_view summary;  ///< one line for the docs
  /// The specular factor for unit vectors n (normal, on the viewer's side), l (toward the
  /// light), v (toward the viewer), with n·l > 0 given, and the material's exponent.
  double (*specular)(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v,
                     double n_dot_l, double shininess);
};

/// Phong (1975): (r·v)^shininess with r = 2(n·l)n − l, the mirror direction of l.
const ShadingModel& phong_model();
/// Blinn (1977): (n·h)^shininess with h = normalize(l + v), the half vector; SURFER's model.
const ShadingModel& blinn_phong_model();

/// Every model, in the order the docs list them; the first is the default.
const std::vector<const ShadingModel*>& shading_models();
/// The model called `name`, or null.
const ShadingModel* find_shading_model(std::string_view name);

/// What one light of unit radiance adds at a point: diffuse · (n·l), plus specular times the
/// model's factor. A material without specular never calls the model, so its term is exactly
/// diffuse · (n·l) (no pow of anything).
inline glm::dvec3 light_term(const ShadingModel& model, const glm::dvec3& diffuse,
                             const glm::dvec3& specular, double shininess, const glm::dvec3& n,
                             const glm::dvec3& l, const glm::dvec3& v, double n_dot_l) {
  glm::dvec3 lit = diffuse * n_dot_l;
  if (specular != glm::dvec3(0)) lit += specular * model.specular(n, l, v, n_dot_l, shininess);
  return lit;
}

}  // namespace zs
