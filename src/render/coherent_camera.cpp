#include "render/coherent_camera.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace zs {
namespace {

/// Rows cached per object and tile: enough for the distinct sub-pixel rows of a tile row with
/// several samples per pixel.
constexpr size_t cached_rows = 8;

/// Root hints kept per object: one per pixel column of a tile, the column's pixel x modulo
/// this (no tile is wider).
constexpr size_t hint_columns = RenderDesc::max_tile_size;


}  // namespace

bool takes_coherent_restriction(const ImplicitObject& object) {
  const StrategyInfo* strategy = object.strategy;
  const int degree = object.field().degree();
  return strategy && strategy->polynomial_only && degree >= 1 && degree <= RayPolynomial::max_degree;
}

CoherentCamera::CoherentCamera(const Scene& scene, const Camera& camera, ObjectStats& stats,
                               bool enabled, bool root_hints, bool brick_spans,
                               double spans_share)
    : objects_(scene.objects.size()),
      spans_(scene.objects.size()),
      world_(camera.affine_rays()),
      hints_(root_hints) {
  const double width = scene.desc.render.width, height = scene.desc.render.height;
  if (brick_spans) {
    const auto start = std::chrono::steady_clock::now();
    const double budget = spans_share * CameraBrickSpans::default_budget;
    for (size_t i = 0; i < scene.objects.size(); ++i)
      spans_[i] = CameraBrickSpans::build(*scene.objects[i], camera, scene.desc.render.width,
                                          scene.desc.render.height, budget);
    spans_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (enabled) build_restrictions(scene, width, height, stats);
  // The objects served: by spans, a restriction or both.
  for (size_t i = 0; i < scene.objects.size(); ++i) active_ += spans_[i] || objects_[i];
}

void CoherentCamera::build_restrictions(const Scene& scene, double width, double height,
                                        ObjectStats& stats) {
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
  }
}

CoherentCamera::Tile::Tile(const CoherentCamera& camera, int lanes, bool spans)
    : camera_(camera),
      objects_(camera.objects_.size()),
      lanes_(static_cast<size_t>(lanes)),
      pixels_(objects_ * static_cast<size_t>(lanes)),
      pointers_(objects_ * static_cast<size_t>(lanes), nullptr),
      rows_(objects_),
      last_roots_(objects_ * hint_columns, std::numeric_limits<double>::quiet_NaN()) {
  // Each lane's row must survive the other lanes' misses (below): more rows than lanes.
  const size_t capacity = std::max(cached_rows, static_cast<size_t>(lanes) + 1);
  for (size_t i = 0; i < objects_; ++i) {
    if (!camera.objects_[i] && !camera.spans_[i]) continue;
    if (camera.objects_[i]) {
      rows_[i].capacity = capacity;
      // Default-initialised: a row is 3 KiB, and zeroing eight of them was most of a tile's
      // setup.
      rows_[i].rows.reset(new CoherentRestriction::Row[capacity]);
    }
    for (int lane = 0; lane < lanes; ++lane) {
      Pixel& pixel = pixels_[lane * objects_ + i];
      pixel.restriction = camera.objects_[i].get();
      pixel.spans = spans ? camera.spans_[i].get() : nullptr;
      pointers_[lane * objects_ + i] = &pixel;
    }
  }
}

const CoherentRestriction::Row* CoherentCamera::Tile::row_for(size_t i, double py, size_t lane) {
  Rows& cache = rows_[i];
  for (size_t k = 0; k < cache.size; ++k)
    if (cache.rows[k].v == py) return &cache.rows[k];
  CoherentRestriction::Row* row = nullptr;
  if (cache.size < cache.capacity) {
    row = &cache.rows[cache.size++];
  } else {
    // Round robin, passing over the rows other lanes of the packet still point at.
    auto in_use = [&](const CoherentRestriction::Row* r) {
      for (size_t l = 0; l < lanes_; ++l)
        if (l != lane && pixels_[l * objects_ + i].row == r) return true;
      return false;
    };
    while (in_use(&cache.rows[cache.next])) cache.next = (cache.next + 1) % cache.size;
    row = &cache.rows[cache.next];
    cache.next = (cache.next + 1) % cache.size;
  }
  pixels_[lane * objects_ + i].restriction->row(py, *row);
  return row;
}

const PolynomialSource* const* CoherentCamera::Tile::sources(double px, double py, int lane) {
  const PolynomialSource* const* out = nullptr;
  sources(&px, &py, 1, &out, static_cast<size_t>(lane));
  return out;
}

void CoherentCamera::Tile::sources(const double* px, const double* py, int count,
                                   const PolynomialSource* const** out) {
  sources(px, py, count, out, 0);
}

void CoherentCamera::Tile::sources(const double* px, const double* py, int count,
                                   const PolynomialSource* const** out, size_t first_lane) {
  if (camera_.empty()) {
    std::fill(out, out + count, nullptr);
    return;
  }
  // |direction(px, py)| per lane, as glm::length(camera_.world_.direction(px, py)) computes it:
  // (d0 + u·du) + v·dv by coordinate, then sqrt((x² + y²) + z²).
  double length[Camera::max_lanes];
  const AffineRays& r = camera_.world_;
  for (int l = 0; l < count; ++l) {
    const double x = r.d0.x + px[l] * r.du.x + py[l] * r.dv.x;
    const double y = r.d0.y + px[l] * r.du.y + py[l] * r.dv.y;
    const double z = r.d0.z + px[l] * r.du.z + py[l] * r.dv.z;
    length[l] = std::sqrt(x * x + y * y + z * z);
  }
  // Object by object, the lanes in order: each object's rows and hints are its own, so this
  // is what the lanes' calls one after the other do.
  for (size_t i = 0; i < objects_; ++i) {
    const CoherentRestriction::Row* row = nullptr;
    for (int l = 0; l < count; ++l) {
      const size_t lane = first_lane + static_cast<size_t>(l);
      Pixel& pixel = pixels_[lane * objects_ + i];
      if (pixel.spans) pixel.candidates = pixel.spans->at(px[l], py[l]);
      if (!pixel.restriction) continue;
      // A packet's lanes on one row share it: the lookup would find the same one.
      if (!row || py[l] != py[l - 1]) row = row_for(i, py[l], lane);
      pixel.row = row;
      if (camera_.hints_) {
        const auto column = static_cast<size_t>(std::max(0.0, std::floor(px[l]))) % hint_columns;
        pixel.last_root = &last_roots_[i * hint_columns + column];
        pixel.hint = *pixel.last_root;
      }
      pixel.u = px[l];
      pixel.length = length[l];
    }
  }
  for (int l = 0; l < count; ++l)
    out[l] = pointers_.data() + (first_lane + static_cast<size_t>(l)) * objects_;
}

bool CoherentCamera::Tile::Pixel::restrict(const RayQuery& q, RayPolynomial& p) const {
  if (!restriction) return false;
  const double span = q.t1 - q.t0;
  if (!(span > 0)) return false;
  // The query's t is world t minus t_offset (unit world direction); τ = world t / length.
  const double inv = 1 / length;
  if (!restriction->restrict(*row, u, (q.t_offset + q.t0) * inv, span * inv, span, p))
    return false;
  p.t0 = q.t0;
  if (last_root) p.hint = (hint - q.t_offset - q.t0) / span;  // NaN stays NaN
  return true;
}

void CoherentCamera::Tile::Pixel::restrict_many(const PolynomialSource* const* sources,
                                                const RayQuery* const* queries, int count,
                                                RayPolynomial* const* out, bool* ok) const {
  // The same key: pixels of this row, of this restriction. restrict's arithmetic, per lane.
  double us[max_restrict_many] = {}, tau0[max_restrict_many] = {};
  double tau_span[max_restrict_many] = {}, t_span[max_restrict_many] = {};
  RayPolynomial* lane_out[max_restrict_many] = {};
  int lane_of[max_restrict_many];
  int m = 0;
  for (int i = 0; i < count; ++i) {
    ok[i] = false;
    const auto& pixel = static_cast<const Pixel&>(*sources[i]);
    const RayQuery& q = *queries[i];
    const double span = q.t1 - q.t0;
    if (!(span > 0)) continue;
    const double inv = 1 / pixel.length;
    us[m] = pixel.u;
    tau0[m] = (q.t_offset + q.t0) * inv;
    tau_span[m] = span * inv;
    t_span[m] = span;
    lane_out[m] = out[i];
    lane_of[m++] = i;
  }
  bool lane_ok[max_restrict_many];
  restriction->restrict_many(*row, m, us, tau0, tau_span, t_span, lane_out, lane_ok);
  for (int l = 0; l < m; ++l) {
    const int i = lane_of[l];
    if (!(ok[i] = lane_ok[l])) continue;
    const auto& pixel = static_cast<const Pixel&>(*sources[i]);
    const RayQuery& q = *queries[i];
    RayPolynomial& p = *out[i];
    p.t0 = q.t0;
    if (pixel.last_root) p.hint = (pixel.hint - q.t_offset - q.t0) / t_span[l];
  }
}

void CoherentCamera::Tile::Pixel::found(const RayQuery& q, const std::optional<Root>& root) const {
  // Only a restriction is hinted: the spans need no memory of the ray before.
  if (last_root) *last_root = root ? q.t_offset + root->t : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace zs
