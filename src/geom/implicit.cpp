#include "geom/implicit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "math/transform.h"
#include "roots/march_wide.h"
#include "roots/restrict.h"

namespace zs {
namespace {

glm::dvec3 transform_point(const glm::dmat4& m, const glm::dvec3& p) {
  return glm::dvec3(m * glm::dvec4(p, 1.0));
}

/// Whether a root bracket [t, t + t_err] of a field that is not continuous (Tape::is_continuous)
/// encloses a pole (1/x across 0) rather than a zero: |g| peaks at the bracket, smaller a step δ
/// outside it on both sides, where at a zero it is smallest. Two evaluations beyond the bracket
/// ends; undecided (NaN) is not a pole.
bool encloses_pole(const RayQuery& q, const Root& root, EvalStats& stats) {
  if (!(root.t_err > 0)) return false;  // an exact zero
  auto g = [&](double t) {
    const glm::dvec3 p = q.origin + t * q.direction;
    ++stats.evals;
    return std::abs(q.field->eval<double>(p.x, p.y, p.z));
  };
  const double a = root.t, b = root.t + root.t_err;
  const double delta = std::max(4 * root.t_err, 1e-6 * (q.t1 - q.t0));
  const double ga = g(a), gb = g(b);
  if (!(ga > 0) || !(gb > 0)) return false;
  return g(a - delta) < ga && g(b + delta) < gb;
}

}  // namespace

ImplicitObject::ImplicitObject(std::string name, expr::Tape field, Bounds bounds,
                               std::shared_ptr<const RootFinder> finder,
                               std::string strategy_label, const glm::dmat4& world_from_object)
    : name_(std::move(name)),
      field_(std::move(field)),
      bounds_(bounds),
      finder_(std::move(finder)),
      strategy_label_(std::move(strategy_label)),
      world_from_object_(world_from_object),
      object_from_world_(glm::inverse(world_from_object)),
      normal_to_world_(normal_matrix(world_from_object)),
      to_object_(object_from_world_) {
  const glm::dmat3 linear(world_from_object_);
  stretch_ = std::sqrt(glm::dot(linear[0], linear[0]) + glm::dot(linear[1], linear[1]) +
                       glm::dot(linear[2], linear[2]));
  wide_ = finder_ && finder_->has_wide_path() && !field_.empty();
}

std::optional<RayQuery> ImplicitObject::local_query(const glm::dvec3& o, const glm::dvec3& d,
                                                    double t_min, double t_max,
                                                    double& offset) const {
  const glm::dvec3 lo = to_object_.point(o);
  const glm::dvec3 ld = to_object_.vector(d);
  auto span = bounds_.clip(lo, ld, t_min, t_max);
  if (!span) return std::nullopt;
  // Evaluate near the object, never at the world coordinates of a far-away camera: the origin
  // moves to the bounds entry and t restarts from 0 (docs/architecture.md §4).
  offset = span->first;
  RayQuery q;
  q.field = &field_;
  q.origin = lo + offset * ld;
  q.direction = ld;
  q.t0 = 0;
  q.t1 = span->second - offset;
  q.t_offset = offset;
  return q;
}

std::optional<Root> ImplicitObject::first_hit(const glm::dvec3& o, const glm::dvec3& d,
                                              double t_min, double t_max, EvalStats& stats,
                                              double spread,
                                              const PolynomialSource* source) const {
  double offset = 0;
  auto q = local_query(o, d, t_min, t_max, offset);
  if (!q) return std::nullopt;
  q->spread = spread;
  return first_in(*q, offset, stats, source);
}

std::optional<Root> ImplicitObject::first_in(RayQuery& q, double offset, EvalStats& stats,
                                             const PolynomialSource* source) const {
  std::optional<Root> root;
  RayPolynomial coherent;
  if (bricks_) {
    root = search_bricks(q, stats, source, false);
  } else {
    if (source && source->restrict(q, coherent)) q.polynomial = &coherent;
    root = search(q, stats);
  }
  if (source) source->found(q, root);
  q.polynomial = nullptr;  // `coherent` ends here
  if (!root) return std::nullopt;
  root->t += offset;
  return root;
}

unsigned ImplicitObject::local_queries(HitRays& rays, int count, RayQuery* queries,
                                       double* offsets) const {
  // local_query's steps, the clip for all rays at once (geom/bounds_wide): the same bits.
  // Lanes past count repeat the first ray (finite values for the clip).
  if (count == 0) return 0;
  ClipRays8& world = rays.rays;
  for (int i = count; i < Bounds::max_clip_rays; ++i) {
    world.ox[i] = world.ox[0], world.oy[i] = world.oy[0], world.oz[i] = world.oz[0];
    world.dx[i] = world.dx[0], world.dy[i] = world.dy[0], world.dz[i] = world.dz[0];
    world.t_min[i] = world.t_min[0], world.t_max[i] = world.t_max[0];
  }
  // Placed by the identity, a ray whose coordinates are all normal numbers is its own
  // object-space ray (geom/placement): the clip then reads the caller's arrays as they are.
  bool plain = to_object_.identity();
  for (int i = 0; plain && i < count; ++i)
    plain = Placement::plain(glm::dvec3(world.ox[i], world.oy[i], world.oz[i])) &&
            Placement::plain(glm::dvec3(world.dx[i], world.dy[i], world.dz[i]));
  ClipRays8 placed;
  const ClipRays8* in = &world;
  if (!plain) {
    for (int i = 0; i < Bounds::max_clip_rays; ++i) {
      const glm::dvec3 lo = to_object_.point({world.ox[i], world.oy[i], world.oz[i]});
      const glm::dvec3 ld = to_object_.vector({world.dx[i], world.dy[i], world.dz[i]});
      placed.ox[i] = lo.x, placed.oy[i] = lo.y, placed.oz[i] = lo.z;
      placed.dx[i] = ld.x, placed.dy[i] = ld.y, placed.dz[i] = ld.z;
      placed.t_min[i] = world.t_min[i];
      placed.t_max[i] = world.t_max[i];
    }
    in = &placed;
  }
  ClipRanges8 out;
  bounds_.clip_rays(*in, out);
  const unsigned inside = out.inside & ((1u << count) - 1);
  for (int i = 0; i < count; ++i) {
    if (!((inside >> i) & 1u)) continue;
    const double offset = out.t0[i];
    RayQuery& q = queries[i];
    q.field = &field_;
    // lo + offset·ld, as glm computes it coordinate by coordinate.
    q.origin = {in->ox[i] + offset * in->dx[i], in->oy[i] + offset * in->dy[i],
                in->oz[i] + offset * in->dz[i]};
    q.direction = {in->dx[i], in->dy[i], in->dz[i]};
    q.t0 = 0;
    q.t1 = out.t1[i] - offset;
    q.spread = 0;
    q.t_offset = offset;
    q.polynomial = nullptr;
    offsets[i] = offset;
  }
  return inside;
}

std::optional<Root> ImplicitObject::search(const RayQuery& q, EvalStats& stats) const {
  auto root = finder_->first_root(q, stats);
  // A sign change across a pole is no surface: look on past it (a few poles per ray at most).
  for (int pole = 0; root && pole < 8 && !field_.is_continuous() && encloses_pole(q, *root, stats); ++pole) {
    RayQuery rest = q;
    rest.t0 = std::nextafter(root->t + root->t_err, q.t1);
    if (!(rest.t0 < rest.t1)) return std::nullopt;
    root = finder_->first_root(rest, stats);
  }
  return root;
}

void ImplicitObject::set_bricks(int res) {
  if (res <= 0) {
    bricks_.reset();
    return;
  }
  bricks_ = std::make_shared<const BrickGrid>(field_, bounds_.lo, bounds_.hi, res);
  derive_polynomial_ = strategy && strategy->polynomial_only &&
                       jet_size_for_degree(field_.degree()) > 0;
  wide_ = finder_ && finder_->has_wide_path() && !field_.empty() && !derive_polynomial_;
}

std::optional<Root> ImplicitObject::search_bricks(const RayQuery& q, EvalStats& stats,
                                                  const PolynomialSource* source,
                                                  bool any) const {
  // A polynomial strategy's runs share the ray's restriction to the whole span (the camera's
  // coherent fit, a light's pencil, or one Jet evaluation), made on the first run and shifted
  // to each run's sub-span: P(s) on [0, 1] ↦ P((a − t0)/span + s·(b − a)/span).
  RayPolynomial whole;
  enum { not_yet, ready, failed } state = not_yet;
  auto whole_polynomial = [&] {
    if (state != not_yet) return state == ready;
    state = failed;
    if (source) {
      const bool ok = source->restrict(q, whole);
      if (any) ++(ok ? stats.shadow_restrictions : stats.shadow_fallbacks);
      if (ok) return (state = ready), true;
    }
    RayQuery plain = q;
    plain.polynomial = nullptr;
    if (auto p = restrict_to_ray(plain, stats)) whole = *p, state = ready;
    return state == ready;
  };
  std::optional<Root> found;
  auto solve_run = [&](double a, double b) {
    RayQuery run = q;
    run.t0 = a;
    run.t1 = b;
    RayPolynomial part;
    if (derive_polynomial_ && whole_polynomial()) {
      if (a == q.t0 && b == q.t1) {
        run.polynomial = &whole;
      } else {
        part = whole;
        if (shift_and_scale(part.c.data(), whole.degree, (a - whole.t0) / whole.span,
                            (b - a) / whole.span)) {
          trim_restriction(part, whole.degree);
          part.t0 = a;
          part.span = b - a;
          part.hint = (whole.t_of(whole.hint) - a) / part.span;  // the hint in the run's s
          run.polynomial = &part;
        }
      }
    }
    if (any) {
      if (finder_->any_root(run, stats)) found = Root{a, b - a};
    } else {
      found = search(run, stats);
    }
    return found.has_value();
  };
  for_each_run(q, source, solve_run);
  return found;
}

template <class Run>
void ImplicitObject::for_each_run(const RayQuery& q, const PolynomialSource* source, Run&& run) const {
  // A camera ray's source knows the spans of its tile where the occupied bricks can be, and
  // a shadow ray's the spans of the light's (render/brick_spans): the runs are their parts
  // within the query, with no walk of the grid. A light's spans come farthest from the ray's
  // origin first; a shadow ray takes any root, so the order does not matter there.
  if (const auto candidates = source ? source->candidate_spans(q) : std::nullopt) {
    const double t0 = candidates->t_at_zero - q.t_offset, dt = candidates->t_per_unit;
    for (const DistanceSpan& s : candidates->spans) {
      const double near = t0 + dt * s.near, far = t0 + dt * s.far;
      const double a = std::max(q.t0, std::min(near, far)), b = std::min(q.t1, std::max(near, far));
      if (a <= b && run(a, b)) return;
    }
    return;
  }
  bricks_->for_each_run(q.origin, q.direction, q.t0, q.t1, run);
}

/// One wide search's rays: each one's query and runs as first_hit or occluded makes them, and
/// its work counted apart until the ray is settled. One per thread and use (`of_thread`),
/// kept from search to search: zeroing its arrays for every packet cost more than the rest of
/// first_hits' own work, and the runs' vectors keep their storage.
struct ImplicitObject::WideBatch {
  RayQuery queries[max_wide_rays];
  double offsets[max_wide_rays];
  int index[max_wide_rays];  ///< the caller's ray
  WideRay rays[max_wide_rays];
  WideResult results[max_wide_rays];
  EvalStats work[max_wide_rays];
  EvalStats* work_of[max_wide_rays];
  std::vector<double> runs[max_wide_rays];
  int count = 0;

  /// This thread's batch for first_hits (`any` false) or occluded_many: neither calls the
  /// other, nor itself, while its batch is in use.
  static WideBatch& of_thread(bool any) {
    thread_local WideBatch first, shadow;
    return any ? shadow : first;
  }

  /// The run of ray k that its root lies in, as a query.
  RayQuery run_of(int k) const {
    RayQuery run = queries[k];
    run.t0 = rays[k].runs[2 * results[k].run];
    run.t1 = rays[k].runs[2 * results[k].run + 1];
    return run;
  }
};

void ImplicitObject::prepare_wide(HitRays& rays, int count, double spread, bool any,
                                  WideBatch& batch) const {
  // The clipped queries by the caller's index, then packed to the rays inside (m ≤ i).
  const unsigned inside = local_queries(rays, count, batch.queries, batch.offsets);
  int m = 0;
  for (int i = 0; i < count; ++i) {
    if (!((inside >> i) & 1u)) continue;
    const PolynomialSource* source = rays.source[i];
    RayQuery* q = &batch.queries[m];
    if (m != i) {
      *q = batch.queries[i];
      batch.offsets[m] = batch.offsets[i];
    }
    q->spread = spread;
    batch.work[m] = {};
    std::vector<double>& runs = batch.runs[m];
    runs.clear();
    if (bricks_) {
      for_each_run(*q, source, [&](double a, double b) {
        runs.push_back(a);
        runs.push_back(b);
        return false;
      });
    } else {
      // first_hit and occluded ask the source too; the march takes no polynomial.
      RayPolynomial unused;
      const bool restricted = source && source->restrict(*q, unused);
      if (any && source) ++(restricted ? batch.work[m].shadow_restrictions : batch.work[m].shadow_fallbacks);
      runs = {q->t0, q->t1};
    }
    batch.index[m] = i;
    batch.work_of[m] = &batch.work[m];
    ++m;
  }
  for (int k = 0; k < m; ++k)
    batch.rays[k] = WideRay{&batch.queries[k], batch.runs[k].data(), static_cast<int>(batch.runs[k].size() / 2)};
  batch.count = m;
}

/// A packet's rays in the bounds, by the caller's index, and those a source restricted.
struct ImplicitObject::RestrictedBatch {
  RayQuery queries[max_wide_rays];
  double offsets[max_wide_rays];
  RayPolynomial restricted[max_wide_rays];
  const RayQuery* batch[max_wide_rays];  ///< the restricted rays' queries, in order
  EvalStats* stats[max_wide_rays];
  int index[max_wide_rays];
  int count = 0;

  /// This thread's batch for first_hits (`shadow` false) or occluded_many, emptied: per thread,
  /// as WideBatch, so that no packet pays for constructing its arrays (that zeroing was a
  /// quarter of first_hits' own time). Neither calls the other, nor itself, while it is in use.
  static RestrictedBatch& of_thread(bool shadow) {
    thread_local RestrictedBatch first, occluded;
    RestrictedBatch& b = shadow ? occluded : first;
    b.count = 0;
    return b;
  }
};

template <class Alone>
void ImplicitObject::restrict_batch(HitRays& rays, int count, double spread, bool shadow,
                                    RestrictedBatch& b, Alone&& alone) const {
  const unsigned inside = local_queries(rays, count, b.queries, b.offsets);
  for (int i = 0; i < count; ++i)
    if ((inside >> i) & 1u) b.queries[i].spread = spread;
  // Every ray the sources serve is restricted before any is searched (a source's restrict reads
  // nothing found writes); the runs of rays whose sources share a key together, each ray into
  // its own slot (restrict_many: a light's pencil, a camera row's pixels).
  bool restricted[max_wide_rays] = {};
  static_assert(max_wide_rays <= PolynomialSource::max_restrict_many);
  if (!bricks_ && field_.is_polynomial()) {
    for (int i = 0; i < count;) {
      if (!((inside >> i) & 1u) || !rays.source[i]) {
        ++i;
        continue;
      }
      const void* key = rays.source[i]->restrict_key();
      const PolynomialSource* sources[max_wide_rays];
      const RayQuery* queries[max_wide_rays];
      RayPolynomial* out[max_wide_rays];
      int lanes[max_wide_rays];
      int n = 0, next = i;
      do {
        if ((inside >> next) & 1u) {
          sources[n] = rays.source[next];
          queries[n] = &b.queries[next];
          b.restricted[next].hint = std::numeric_limits<double>::quiet_NaN();  // as a new one
          out[n] = &b.restricted[next];
          lanes[n++] = next;
        }
        ++next;
      } while (key && next < count && rays.source[next] && rays.source[next]->restrict_key() == key);
      bool ok[max_wide_rays];
      sources[0]->restrict_many(sources, queries, n, out, ok);
      for (int k = 0; k < n; ++k) restricted[lanes[k]] = ok[k];
      i = next;
    }
  }
  for (int i = 0; i < count; ++i) {
    if (!((inside >> i) & 1u)) continue;
    RayQuery& q = b.queries[i];
    if (restricted[i]) {
      if (shadow) ++rays.stats[i]->shadow_restrictions;  // as occluded_in counts it
      q.polynomial = &b.restricted[i];
      b.batch[b.count] = &q;
      b.stats[b.count] = rays.stats[i];
      b.index[b.count++] = i;
    } else {
      alone(i, q, b.offsets[i]);
    }
  }
}

void ImplicitObject::first_hits(HitRays& rays, int count, double spread,
                                std::optional<Root>* roots) const {
  // A ray handed back, or whose root lies past a pole, is searched by first_hit's own path
  // and counted as that path counts it.
  for (int i = 0; i < count; ++i) roots[i].reset();
  if (!wide_) {
    // The rays' clips are done together; the rays a source restricts (a camera packet's
    // coherent polynomials) go to the strategy together, as first_in would search each one
    // (RootFinder::first_roots_restricted); the others one by one.
    RestrictedBatch& b = RestrictedBatch::of_thread(false);
    restrict_batch(rays, count, spread, false, b, [&](int i, RayQuery& q, double offset) {
      roots[i] = first_in(q, offset, *rays.stats[i], rays.source[i]);
    });
    std::optional<Root> found[max_wide_rays];
    finder_->first_roots_restricted(b.batch, b.count, found, b.stats);
    for (int k = 0; k < b.count; ++k) {
      const int i = b.index[k];
      rays.source[i]->found(b.queries[i], found[k]);
      b.queries[i].polynomial = nullptr;
      if (found[k]) found[k]->t += b.offsets[i];
      roots[i] = found[k];
    }
    return;
  }
  WideBatch& batch = WideBatch::of_thread(false);
  prepare_wide(rays, count, spread, false, batch);
  finder_->first_roots(batch.rays, batch.count, batch.results, batch.work_of);
  for (int k = 0; k < batch.count; ++k) {
    EvalStats& stats = *rays.stats[batch.index[k]];
    const PolynomialSource* source = rays.source[batch.index[k]];
    RayQuery& q = batch.queries[k];
    std::optional<Root> root;
    bool settled = batch.results[k].outcome != WideOutcome::scalar;
    if (settled && batch.results[k].outcome == WideOutcome::root) {
      root = batch.results[k].root;
      // search's test, on the run the root lies in: past a pole, first_hit's path looks on.
      if (!field_.is_continuous() && encloses_pole(batch.run_of(k), *root, batch.work[k])) settled = false;
    }
    if (!settled) {
      roots[batch.index[k]] = first_in(q, batch.offsets[k], stats, source);
      continue;
    }
    stats += batch.work[k];
    if (source) source->found(q, root);
    if (root) root->t += batch.offsets[k];
    roots[batch.index[k]] = root;
  }
}

void ImplicitObject::occluded_many(HitRays& rays, int count, bool* blocked) const {
  for (int i = 0; i < count; ++i) blocked[i] = false;
  if (!wide_) {
    // As first_hits: the rays a source restricts (a light's pencil) go to the strategy
    // together (RootFinder::any_roots_restricted), the others one by one.
    RestrictedBatch& b = RestrictedBatch::of_thread(true);
    restrict_batch(rays, count, 0, true, b, [&](int i, RayQuery& q, double /*offset*/) {
      blocked[i] = occluded_in(q, *rays.stats[i], rays.source[i]);
    });
    bool any[max_wide_rays];
    finder_->any_roots_restricted(b.batch, b.count, any, b.stats);
    for (int k = 0; k < b.count; ++k) blocked[b.index[k]] = any[k];
    return;
  }
  WideBatch& batch = WideBatch::of_thread(true);
  prepare_wide(rays, count, 0, true, batch);
  finder_->any_roots(batch.rays, batch.count, batch.results, batch.work_of);
  for (int k = 0; k < batch.count; ++k) {
    EvalStats& stats = *rays.stats[batch.index[k]];
    if (batch.results[k].outcome == WideOutcome::scalar) {
      blocked[batch.index[k]] = occluded_in(batch.queries[k], stats, rays.source[batch.index[k]]);
      continue;
    }
    stats += batch.work[k];
    blocked[batch.index[k]] = batch.results[k].outcome == WideOutcome::root;
  }
}

bool ImplicitObject::occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                              double t_max, EvalStats& stats,
                              const PolynomialSource* source) const {
  double offset = 0;
  auto q = local_query(o, d, t_min, t_max, offset);
  if (!q) return false;
  return occluded_in(*q, stats, source);
}

bool ImplicitObject::occluded_in(RayQuery& q, EvalStats& stats,
                                 const PolynomialSource* source) const {
  if (bricks_) return search_bricks(q, stats, source, true).has_value();
  RayPolynomial restricted;
  if (source) {
    if (source->restrict(q, restricted)) {
      q.polynomial = &restricted;
      ++stats.shadow_restrictions;
    } else {
      ++stats.shadow_fallbacks;
    }
  }
  const bool any = finder_->any_root(q, stats);
  q.polynomial = nullptr;  // `restricted` ends here
  return any;
}

std::pair<glm::dvec3, glm::dvec3> ImplicitObject::world_box() const {
  glm::dvec3 lo(std::numeric_limits<double>::infinity());
  glm::dvec3 hi(-std::numeric_limits<double>::infinity());
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c((corner & 1) ? bounds_.hi.x : bounds_.lo.x,
                       (corner & 2) ? bounds_.hi.y : bounds_.lo.y,
                       (corner & 4) ? bounds_.hi.z : bounds_.lo.z);
    const glm::dvec3 w = transform_point(world_from_object_, c);
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  return {lo, hi};
}

}  // namespace zs
