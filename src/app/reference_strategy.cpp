// app/reference_strategy: the reference strategy of a scene and the view cosines of a film.
#include "app/reference_strategy.h"

#include <glm/geometric.hpp>

#include "expr/expr.h"
#include "render/camera.h"
#include "roots/root_finder.h"

namespace zs {

std::string default_reference(const SceneDesc& desc) {
  bool all_polynomial = true;
  for (const auto& o : desc.objects) {
    expr::Params params;
    for (const auto& [name, value] : o.params) params[name] = value.value;
    if (!expr::compile(o.equation.value, o.equation.loc, params).is_polynomial())
      all_polynomial = false;
  }
  const char* wanted = all_polynomial ? "sturm" : "interval";
  return find_strategy(wanted) ? wanted : "march-bisect";
}

std::vector<float> view_cosines(const Scene& scene, const Film& film) {
  const Camera camera(scene.desc.camera, film.width(), film.height());
  std::vector<float> out(film.pixel_count(), 0.0f);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const auto& n = film.normal(x, y);
      const glm::dvec3 d = camera.ray(x + 0.5, y + 0.5).direction;
      out[static_cast<size_t>(y) * film.width() + x] =
          static_cast<float>(glm::dot(glm::dvec3(n[0], n[1], n[2]), d));
    }
  return out;
}

}  // namespace zs
