#include "render/coherent_shadow.h"

#include <glm/matrix.hpp>

#include "render/coherent_camera.h"

namespace zs {
CoherentShadows::CoherentShadows(const Scene& scene, ObjectStats& stats, bool enabled)
    : objects_(scene.objects.size()),
      pencils_(scene.lights.size() * scene.objects.size()),
      pointers_(pencils_.size(), nullptr),
      lit_(scene.lights.size(), false) {
  if (!enabled) return;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ImplicitObject& object = *scene.objects[i];
    if (!takes_coherent_restriction(object)) continue;
    // The lights in object space, as ImplicitObject::local_query maps the rays: points and
    // vectors through M⁻¹.
    const glm::dmat4 inverse = glm::inverse(object.world_from_object());
    const Bounds& bounds = object.bounds();
    const double sphere = bounds.kind == Bounds::Kind::sphere ? bounds.radius : 0;
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      const Light& light = scene.lights[l];
      if (!light.shadows) continue;  // casts no shadow rays to serve
      // Shadow rays run toward the light: against a directional light's direction.
      const LinePencil::Kind kind = light.directional ? LinePencil::Kind::direction : LinePencil::Kind::point;
      const glm::dvec3 at = light.directional ? glm::dvec3(inverse * glm::dvec4(-light.direction, 0.0))
                                              : glm::dvec3(inverse * glm::dvec4(light.position, 1.0));
      auto pencil = std::make_unique<LinePencil>(object.field(), bounds.lo, bounds.hi, sphere, kind,
                                                 at, stats[i]);
      if (!pencil->valid()) continue;
      const size_t slot = l * objects_ + i;
      fits_ += pencil->tiles() * pencil->tiles();
      pointers_[slot] = pencil.get();
      pencils_[slot] = std::move(pencil);
      lit_[l] = true;
      ++active_;
    }
  }
}

const PolynomialSource* const* CoherentShadows::sources(size_t light) const {
  if (light >= lit_.size() || !lit_[light]) return nullptr;
  return pointers_.data() + light * objects_;
}

}  // namespace zs
