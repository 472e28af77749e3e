// scene/shading_model: the registry of shading models (the models are src/scene/shading/*.cpp).
#include "scene/shading_model.h"

namespace zs {

const std::vector<const ShadingModel*>& shading_models() {
  // A new model: its file in src/scene/shading/, its declaration in the header, its line here.
  static const std::vector<const ShadingModel*> models = {&phong_model(), &blinn_phong_model()};
  return models;
}

const ShadingModel* find_shading_model(std::string_view name) {
  for (const ShadingModel* m : shading_models())
    if (m->name == name) return m;
  return nullptr;
}

}  // namespace zs
