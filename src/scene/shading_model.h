// scene/shading_model: the shading models a material chooses by name (`model = "phong"`), their
// registry, and the one light term that every lit thing (surfaces, lit volumes) adds per light.
// One model is one file in src/scene/shading/ (docs/architecture.md §9).
#pragma once

#include <cmath>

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

/// x^y for a lobe's x ∈ (0, 1] and exponent y (the material's shininess): by squaring when y is
/// a whole number up to 256, as the catalogue's and most scenes' are (10–100): about eight
/// products in a chain where libm's pow was the specular term's whole cost (3 % of a 512² hunt
/// frame's). Each product rounds once and the later squarings raise that rounding to their
/// powers, so the result is within about y·u of x^y (u = 2⁻⁵³: 4e-15 relative for y = 40,
/// 3e-14 at 256) where pow's is within an ulp: far below an 8-bit colour's step or a
/// half-float's. Any other exponent is pow's.
inline double lobe_power(double x, double y) {
  if (!(y >= 1 && y <= 256) || y != static_cast<double>(static_cast<int>(y))) return std::pow(x, y);
  auto e = static_cast<unsigned>(y);
  double result = 1, base = x;
  for (;;) {
    if (e & 1u) result *= base;
    e >>= 1;
    if (e == 0) return result;
    base *= base;
  }
}

/// A specular model's lobe factor from its cosine c = max(0, r·v) or max(0, n·h) and the
/// material's shininess: 1 for a shininess ≤ 0 (no lobe shape), 0 for a lobe turned away
/// without a power (pow(+0, y) = +0 for y > 0, C17 F.10.4.4: about half of the lit points of a
/// light beside the eye), else lobe_power(c, shininess).
inline double lobe(double c, double shininess) {
  if (!(shininess > 0)) return 1.0;
  return c > 0 ? lobe_power(c, shininess) : 0.0;
}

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
