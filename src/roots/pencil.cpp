#include "roots/pencil.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>

#include "roots/pencil_sum.h"

namespace zs {
namespace {

/// A query belongs to the pencil when its direction is within this angle (radians, as a sine)
/// of the pencil's line through its origin. Shadow rays toward the light miss it by rounding
/// (~1e-16 relative); the guard only turns away rays meant for another light or no light.
constexpr double line_tolerance = 1e-9;

/// The highest i + j of the fit kept for q_k.
constexpr int limit(LinePencil::Kind kind, int n, int k) { return kind == LinePencil::Kind::point ? n : n - k; }

/// σ of the point nearest the centre c on the line m + σ·d of a point pencil, m − c = u·a + v·b
/// ⟂ e, d = e + u·a + v·b, |e| = e_length: −(u² + v²)/|d|².
double nearest_centre(double u, double v, double e_length) {
  const double w = u * u + v * v;
  return -w / (e_length * e_length + w);
}

/// The fit's q_k at (û, v̂) (roots/pencil_sum: every k at once), shifted and scaled to the
/// query's span and trimmed into p (shifted_restriction). Each q_k is the sum over j, then
/// over i, in that order, of the terms a loop over one k would add, plus terms of zero past
/// limit(k), which change nothing but perhaps the sign of a zero.
bool fit_sum(int n, const double* t, double uh, double vh, double shift, double span,
             RayPolynomial& p) {
  constexpr int cap = RayPolynomial::max_degree + 1;
  double tu[cap], tv[cap];
  chebyshev_values(uh, n, tu);
  chebyshev_values(vh, n, tv);
  alignas(64) double sums[pencil_lanes(RayPolynomial::max_degree)];
  pencil_sums(t, n, tu, tv, sums);
  return shifted_restriction(sums, n, shift, span, p);
}

}  // namespace

LinePencil::LinePencil(const expr::Tape& field, const glm::dvec3& lo, const glm::dvec3& hi,
                       double sphere_radius, Kind kind, const glm::dvec3& at, EvalStats& stats)
    : n_(field.degree()), kind_(kind) {
  if (n_ < 1 || n_ > RayPolynomial::max_degree) return;
  const bool sphere = sphere_radius > 0;
  centre_ = sphere ? glm::dvec3(0) : 0.5 * (lo + hi);
  const double radius = sphere ? sphere_radius : 0.5 * glm::length(hi - lo);
  if (!(radius > 0) || !std::isfinite(radius)) return;
  glm::dvec3 e = kind == Kind::point ? centre_ - at : at;
  const double length = glm::length(e);
  if (!(length > 0) || !std::isfinite(length)) return;
  normal_ = e / length;
  if (kind == Kind::point) {
    point_ = at;
    e_length_ = length;
  } else {
    e = radius * normal_;  // σ then runs over about [−1, 1] across the bounds
    e_length_ = radius;
  }
  // a, b: completed from the coordinate axis least aligned with ê.
  const glm::dvec3 n = glm::abs(normal_);
  const glm::dvec3 axis = n.x <= n.y && n.x <= n.z ? glm::dvec3(1, 0, 0)
                          : n.y <= n.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  a_ = glm::normalize(glm::cross(normal_, axis));
  b_ = glm::cross(normal_, a_);

  // The rectangle of Π crossed by the pencil's lines through the bounds.
  double u_lo = 0, u_hi = 0, v_lo = 0, v_hi = 0;
  if (sphere) {
    // A direction projects the ball onto its disc; a point outside it, by its tangent cone,
    // onto the disc of radius r·D/√(D² − r²).
    double w = radius;
    if (kind == Kind::point) {
      if (!(length > radius)) return;
      w = radius * length / std::sqrt((length - radius) * (length + radius));
    }
    u_lo = v_lo = -w;
    u_hi = v_hi = w;
  } else {
    u_lo = v_lo = std::numeric_limits<double>::infinity();
    u_hi = v_hi = -std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 x(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
      glm::dvec3 r = x - centre_;
      if (kind == Kind::point) {
        // Central projection from L: the box is convex, so its lines cross Π inside the hull
        // of the corners' images — when every corner lies in front of L.
        const double h = glm::dot(x - at, normal_);
        if (!(h > 0)) return;
        r = (x - at) * (length / h);
      }
      const double u = glm::dot(r, a_), v = glm::dot(r, b_);
      u_lo = std::min(u_lo, u);
      u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v);
      v_hi = std::max(v_hi, v);
    }
  }
  const double spread = 0.5 * std::max(u_hi - u_lo, v_hi - v_lo) / radius;
  const int tiles = tiles_per_side(spread, n_);
  // Tiles only for a point outside the ball about the centre through the bounds' corners (a
  // box's corners may all lie in front of a point inside it, the lines then fanning out wide).
  if (tiles < 1 || (tiles > 1 && kind == Kind::point && !(length > radius))) return;
  // A line crossing Π at (u, v) takes the tile its (u, v) falls in; an axis the bounds
  // project to a point (a flat box seen edge-on) has one tile's width.
  grid_u0_ = u_lo;
  grid_u_scale_ = u_hi > u_lo ? tiles / (u_hi - u_lo) : 0;
  grid_v0_ = v_lo;
  grid_v_scale_ = v_hi > v_lo ? tiles / (v_hi - v_lo) : 0;
  // A margin so that rounding never puts a line through the bounds outside its tile's fit; a
  // flat box seen edge-on still gets a rectangle.
  const double margin = 1e-3 * radius;
  const double tile_u = (u_hi - u_lo) / tiles, tile_v = (v_hi - v_lo) / tiles;
  AffineRays rays;
  rays.o0 = centre_;
  rays.ou = a_;
  rays.ov = b_;
  rays.d0 = e;
  if (kind == Kind::point) {
    rays.du = a_;
    rays.dv = b_;
  }
  tile_.resize(static_cast<size_t>(tiles * tiles));
  for (int iv = 0; iv < tiles; ++iv)
    for (int iu = 0; iu < tiles; ++iu) {
      Tile& tile = tile_[static_cast<size_t>(iv * tiles + iu)];
      const double t_u_lo = u_lo + iu * tile_u - margin, t_u_hi = u_lo + (iu + 1) * tile_u + margin;
      const double t_v_lo = v_lo + iv * tile_v - margin, t_v_hi = v_lo + (iv + 1) * tile_v + margin;
      // A tile's central line m + σ·d, m − c = u·a + v·b ⟂ e, is nearest the centre at
      // σ = −(u² + v²)/|d|² (0 for a direction, whose d = e): there its lines run through the
      // object rather than beside it (measured: 10–100× smaller errors than expanding the
      // tiles on Π). A single fit keeps its expansion on Π.
      const double uc = 0.5 * (t_u_lo + t_u_hi), vc = 0.5 * (t_v_lo + t_v_hi);
      if (kind == Kind::point && tiles > 1) tile.sigma_c = nearest_centre(uc, vc, length);
      const CoherentRestriction fit(field, rays, t_u_lo, t_u_hi, t_v_lo, t_v_hi, tile.sigma_c, stats);
      if (!fit.valid()) {
        tile_.clear();
        return;
      }
      tile.u0 = t_u_lo;
      tile.u_scale = 2 / (t_u_hi - t_u_lo);
      tile.v0 = t_v_lo;
      tile.v_scale = 2 / (t_v_hi - t_v_lo);
      const int lanes = pencil_lanes(n_);
      for (int i = 0; i <= n_; ++i)
        for (int j = 0; j <= n_ - i; ++j)
          for (int k = 0; k < lanes; ++k)
            tile.t.push_back(k <= n_ && i + j <= limit(kind_, n_, k) ? fit.chebyshev(k, i, j) : 0.0);
    }
  tiles_ = tiles;
  static_assert(max_tiles_per_side * max_tiles_per_side <= pencil_max_tiles);
  frame_.point = kind_ == Kind::point;
  for (int x = 0; x < 3; ++x) {
    frame_.light[x] = point_[x];
    frame_.centre[x] = centre_[x];
    frame_.normal[x] = normal_[x];
    frame_.a[x] = a_[x];
    frame_.b[x] = b_[x];
  }
  frame_.e_length = e_length_;
  frame_.tolerance_squared = line_tolerance * line_tolerance;
  frame_.grid_u0 = grid_u0_;
  frame_.grid_u_scale = grid_u_scale_;
  frame_.grid_v0 = grid_v0_;
  frame_.grid_v_scale = grid_v_scale_;
  frame_.tiles = tiles_;
  for (size_t i = 0; i < tile_.size(); ++i) {
    frame_.u0[i] = tile_[i].u0;
    frame_.u_scale[i] = tile_[i].u_scale;
    frame_.v0[i] = tile_[i].v0;
    frame_.v_scale[i] = tile_[i].v_scale;
    frame_.sigma_c[i] = tile_[i].sigma_c;
  }
  valid_ = true;
}

int LinePencil::tiles_per_side(double spread, int n) {
  if (!(spread > 0) || n < 1) return 0;
  const double reach = std::pow(max_amplification, 1.0 / n);  // a single fit's half-width bound
  if (spread <= reach) return 1;
  for (int t = 2; t <= max_tiles_per_side; ++t)
    if (spread <= tile_shrink * reach * t) return t;
  return 0;
}

bool LinePencil::locate(const RayQuery& q, Line& line) const {
  const double span = q.t1 - q.t0;
  if (!valid_ || !(span > 0)) return false;
  const glm::dvec3& d = q.direction;
  const double dn = glm::dot(d, normal_);
  double u, v, sigma0;  // where the line crosses Π, and σ at the query's t = 0
  if (kind_ == Kind::point) {
    // The line through L and the origin: it holds the origin exactly, whatever the rounding of
    // the query's direction.
    const glm::dvec3 r = q.origin - point_;
    const glm::dvec3 off = glm::cross(d, r);
    if (!(glm::dot(off, off) <= line_tolerance * line_tolerance * glm::dot(d, d) * glm::dot(r, r)))
      return false;
    // Everything else from the origin's offset from the centre, never from r: a light D away
    // rounds r by ε·D, which would move the origin along its line by that much.
    const glm::dvec3 oc = q.origin - centre_;
    const double along = glm::dot(oc, normal_);  // h − |e|, h = (o − L)·ê
    const double h = e_length_ + along;
    if (!(h > 0)) return false;
    const double scale = e_length_ / h;  // m − L = (o − L)·|e|/h, and e ⟂ a, b
    u = glm::dot(oc, a_) * scale;
    v = glm::dot(oc, b_) * scale;
    sigma0 = along / e_length_;
  } else {
    const glm::dvec3 off = glm::cross(d, normal_);
    if (!(glm::dot(off, off) <= line_tolerance * line_tolerance * glm::dot(d, d))) return false;
    const glm::dvec3 r = q.origin - centre_;
    u = glm::dot(r, a_);
    v = glm::dot(r, b_);
    sigma0 = glm::dot(r, normal_) / e_length_;
  }
  // The tile: clamped, so that a line in the margin of an outer tile still finds it.
  const double fu = (u - grid_u0_) * grid_u_scale_, fv = (v - grid_v0_) * grid_v_scale_;
  if (!(fu > -1 && fu < tiles_ + 1 && fv > -1 && fv < tiles_ + 1)) return false;
  // One tile (a light not too near, the common case): tile 0 whatever fu and fv, so its
  // fields load without waiting for them. fu > −1 above, so truncation is floor once clamped.
  const int iu = tiles_ == 1 ? 0 : std::clamp(static_cast<int>(fu), 0, tiles_ - 1);
  const int iv = tiles_ == 1 ? 0 : std::clamp(static_cast<int>(fv), 0, tiles_ - 1);
  line.tile = iv * tiles_ + iu;
  const Tile& tile = tile_[static_cast<size_t>(line.tile)];
  line.uh = (u - tile.u0) * tile.u_scale - 1;
  line.vh = (v - tile.v0) * tile.v_scale - 1;
  if (!(std::abs(line.uh) <= 1 && std::abs(line.vh) <= 1)) return false;
  // σ = σ0 + t·(d·ê)/|e| along the query, and the tile's fit is in σ − σc; the solvers want
  // s ∈ [0, 1] over [t0, t1].
  const double rate = dn / e_length_;
  line.shift = sigma0 - tile.sigma_c + q.t0 * rate;
  line.span = span * rate;
  return true;
}

bool LinePencil::restrict(const RayQuery& q, RayPolynomial& p) const {
  Line line;
  if (!locate(q, line)) return false;
  if (!fit_sum(n_, tile_[static_cast<size_t>(line.tile)].t.data(), line.uh, line.vh, line.shift,
               line.span, p))
    return false;
  p.t0 = q.t0;
  p.span = q.t1 - q.t0;
  return true;
}

static_assert(PolynomialSource::max_restrict_many <= pencil_max_lines);

void LinePencil::locate_many(const RayQuery* const* queries, int count,
                             PencilLocated& lines) const {
  lines.ok = 0;
  if (!valid_) return;
  // The queries into lanes; those past count get an empty span, which locate refuses.
  PencilQueries q;
  for (int i = 0; i < pencil_max_lines; ++i) {
    if (i < count) {
      const RayQuery& query = *queries[i];
      q.ox[i] = query.origin.x, q.oy[i] = query.origin.y, q.oz[i] = query.origin.z;
      q.dx[i] = query.direction.x, q.dy[i] = query.direction.y, q.dz[i] = query.direction.z;
      q.t0[i] = query.t0, q.t1[i] = query.t1;
    } else {
      q.ox[i] = q.oy[i] = q.oz[i] = q.dx[i] = q.dy[i] = q.dz[i] = q.t0[i] = q.t1[i] = 0;
    }
  }
  pencil_locate(frame_, q, lines);
}

void LinePencil::restrict_many(const PolynomialSource* const* /*sources: this*/,
                               const RayQuery* const* queries, int count, RayPolynomial* const* out,
                               bool* ok) const {
  PencilLocated lines;
  locate_many(queries, count, lines);
  for (int i = 0; i < count; ++i) ok[i] = (lines.ok >> i) & 1u;
  // The lines of one tile at a time (one tile for a light not too near), in the lanes
  // pencil_locate left them in: pencil_lines computes all of its lanes whatever their tile (the
  // refused ones zero), and each lane's bits are its own, so a lane of another tile costs
  // nothing that moving the lines of this one together would save.
  unsigned pending = lines.ok;
  while (pending) {
    const int64_t tile = lines.tile[std::countr_zero(pending)];
    alignas(64) double c[(RayPolynomial::max_degree + 1) * pencil_max_lines];
    alignas(64) double degrees[pencil_max_lines];
    pencil_lines(tile_[static_cast<size_t>(tile)].t.data(), n_, lines.uh, lines.vh, lines.shift,
                 lines.span, c, degrees);
    for (int i = 0; i < count; ++i) {
      if (!((pending >> i) & 1u) || lines.tile[i] != tile) continue;
      pending &= ~(1u << i);
      RayPolynomial& p = *out[i];
      if (!(ok[i] = lane_restriction(c, degrees, i, p))) continue;
      p.t0 = queries[i]->t0;
      p.span = queries[i]->t1 - queries[i]->t0;
    }
  }
}

}  // namespace zs
