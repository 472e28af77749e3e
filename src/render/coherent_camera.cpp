#include "render/coherent_camera.h"

#include <cstdlib>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace zs {
namespace {

/// Rows cached per object and tile: enough for the distinct sub-pixel rows of a tile row with
/// several samples per pixel.
constexpr size_t cached_rows = 8;


}  // namespace

bool takes_coherent_restriction(const ImplicitObject& object) {
  const StrategyInfo* strategy = find_strategy(object.strategy_name);
  const int degree = object.field().degree();
  return strategy && strategy->polynomial_only && degree >= 1 && degree <= RayPolynomial::max_degree;
}

bool coherent_switch_on(const char* variable) {
  const char* e = std::getenv(variable);
  return !(e && std::strcmp(e, "0") == 0);
}

CoherentCamera::CoherentCamera(const Scene& scene, const Camera& camera, ObjectStats& stats,
                               bool enabled)
    : objects_(scene.objects.size()), world_(camera.affine_rays()) {
  if (!enabled || !coherent_switch_on("ZS_COHERENT")) return;
  const double width = scene.desc.render.width, height = scene.desc.render.height;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ImplicitObject& object = *scene.objects[i];
    if (!takes_coherent_restriction(object)) continue;
    // The family in object space: points and vectors through M⁻¹.
    const glm::dmat4 inverse = glm::inverse(object.world_from_object());
    const glm::dmat3 linear(inverse);
    AffineRays local;
    local.o0 = glm::dvec3(inverse * glm::dvec4(world_.o0, 1.0));
    local.ou = linear * world_.ou;
    local.ov = linear * world_.ov;
    local.d0 = linear * world_.d0;
    local.du = linear * world_.du;
    local.dv = linear * world_.dv;
    // Expand about the point of the central ray nearest the bounds' centre, so σ stays within
    // about a bounds radius over the object.
    const glm::dvec3 centre = 0.5 * (object.bounds().lo + object.bounds().hi);
    const glm::dvec3 a = local.origin(0.5 * width, 0.5 * height);
    const glm::dvec3 c = local.direction(0.5 * width, 0.5 * height);
    const double tau_c = glm::dot(centre - a, c) / glm::dot(c, c);
    auto r = std::make_unique<CoherentRestriction>(object.field(), local, 0.0, width, 0.0, height,
                                                   tau_c, stats[i]);
    if (!r->valid()) continue;
    objects_[i] = std::move(r);
    ++active_;
  }
}

CoherentCamera::Tile::Tile(const CoherentCamera& camera)
    : camera_(camera),
      pixels_(camera.objects_.size()),
      pointers_(camera.objects_.size(), nullptr),
      rows_(camera.objects_.size()) {
  for (size_t i = 0; i < camera.objects_.size(); ++i) {
    if (!camera.objects_[i]) continue;
    pixels_[i].restriction = camera.objects_[i].get();
    rows_[i].rows.reserve(cached_rows);
    pointers_[i] = &pixels_[i];
  }
}

const PolynomialSource* const* CoherentCamera::Tile::sources(double px, double py) {
  if (camera_.empty()) return nullptr;
  const double length = glm::length(camera_.world_.direction(px, py));
  for (size_t i = 0; i < pixels_.size(); ++i) {
    Pixel& pixel = pixels_[i];
    if (!pixel.restriction) continue;
    Rows& cache = rows_[i];
    CoherentRestriction::Row* row = nullptr;
    for (auto& r : cache.rows)
      if (r.v == py) row = &r;
    if (!row) {
      if (cache.rows.size() < cached_rows) {
        cache.rows.emplace_back();
        row = &cache.rows.back();
      } else {
        row = &cache.rows[cache.next];
        cache.next = (cache.next + 1) % cached_rows;
      }
      pixel.restriction->row(py, *row);
    }
    pixel.row = row;
    pixel.u = px;
    pixel.length = length;
  }
  return pointers_.data();
}

bool CoherentCamera::Tile::Pixel::restrict(const RayQuery& q, RayPolynomial& p) const {
  const double span = q.t1 - q.t0;
  if (!(span > 0)) return false;
  // The query's t is world t minus t_offset (unit world direction); τ = world t / length.
  const double inv = 1 / length;
  if (!restriction->restrict(*row, u, (q.t_offset + q.t0) * inv, span * inv, span, p))
    return false;
  p.t0 = q.t0;
  p.hint = (last_root - q.t_offset - q.t0) / span;  // NaN stays NaN
  return true;
}

void CoherentCamera::Tile::Pixel::found(const RayQuery& q, const std::optional<Root>& root) const {
  last_root = root ? q.t_offset + root->t : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace zs
