#include "render/coherent_shadow.h"

#include <chrono>

#include <glm/matrix.hpp>
#include <tbb/parallel_for.h>

#include "render/coherent_camera.h"

namespace zs {
CoherentShadows::CoherentShadows(const Scene& scene, ObjectStats& stats, bool enabled,
                                 bool light_spans, double spans_share, int spans_node)
    : objects_(scene.objects.size()),
      pencils_(scene.lights.size() * scene.objects.size()),
      pointers_(pencils_.size(), nullptr),
      lit_(scene.lights.size(), false) {
  if (enabled) build_pencils(scene, stats);
  pencil_pointers_ = pointers_;
  pencil_lit_ = lit_;
  if (!light_spans) return;
  const auto start = std::chrono::steady_clock::now();
  // The objects with bricks and no pencil: their shadow rays toward a point light read the
  // light's spans instead of walking the grid.
  std::vector<size_t> slots;
  for (size_t l = 0; l < scene.lights.size(); ++l) {
    const Light& light = scene.lights[l];
    if (!light.shadows || light.directional) continue;
    for (size_t i = 0; i < scene.objects.size(); ++i)
      if (!pointers_[l * objects_ + i] && scene.objects[i]->bricks()) slots.push_back(l * objects_ + i);
  }
  // The pairs side by side: each build is partly serial (its binning).
  std::vector<std::unique_ptr<LightBrickSpans>> built(slots.size());
  const double budget = spans_share * LightBrickSpans::default_budget;
  tbb::parallel_for(size_t{0}, slots.size(), [&](size_t k) {
    built[k] = LightBrickSpans::build(*scene.objects[slots[k] % objects_],
                                      scene.lights[slots[k] / objects_].position, budget, spans_node);
  });
  for (size_t k = 0; k < slots.size(); ++k) {
    if (!built[k]) continue;
    pointers_[slots[k]] = built[k].get();
    lit_[slots[k] / objects_] = true;
    spans_.push_back(std::move(built[k]));
  }
  spans_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void CoherentShadows::build_pencils(const Scene& scene, ObjectStats& stats) {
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

const PolynomialSource* const* CoherentShadows::sources(size_t light, bool spans) const {
  const std::vector<bool>& lit = spans ? lit_ : pencil_lit_;
  if (light >= lit.size() || !lit[light]) return nullptr;
  return (spans ? pointers_ : pencil_pointers_).data() + light * objects_;
}

}  // namespace zs
