// geom/bounds_wide: Bounds::clip for up to eight rays at once, as vectors of the rays (a
// packet's, ImplicitObject::first_hits). Each operation is the scalar clip's, in its order, one
// IEEE operation per lane (no FMA), so each ray's range is the bits clip gives it. Compiled once
// per Highway target (hwy/foreach_target.h) and dispatched at run time, as expr/batch_eval.cpp.
#include "geom/bounds.h"

#include <cstdint>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geom/bounds_wide.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::CappedTag<double, Bounds::max_clip_rays>;
using V = hn::Vec<D>;

/// glm::dot's order: (x·x′ + y·y′) + z·z′.
HWY_INLINE V dot(V ax, V ay, V az, V bx, V by, V bz) { return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz)); }

}  // namespace

void ClipRays(const Bounds& bounds, const ClipRays8& in, ClipRanges8& out) {
  const D d;
  constexpr int L = static_cast<int>(hn::MaxLanes(D()));
  for (int l = 0; l < Bounds::max_clip_rays; l += L) {
    const V ox = hn::LoadU(d, in.ox + l), oy = hn::LoadU(d, in.oy + l), oz = hn::LoadU(d, in.oz + l);
    const V dx = hn::LoadU(d, in.dx + l), dy = hn::LoadU(d, in.dy + l), dz = hn::LoadU(d, in.dz + l);
    V t0 = hn::LoadU(d, in.t_min + l), t1 = hn::LoadU(d, in.t_max + l);
    auto ok = hn::FirstN(d, L);  // every lane, until a test fails
    if (bounds.kind == Bounds::Kind::box) {
      const V o[3] = {ox, oy, oz}, dir[3] = {dx, dy, dz};
      const double lo[3] = {bounds.lo.x, bounds.lo.y, bounds.lo.z};
      const double hi[3] = {bounds.hi.x, bounds.hi.y, bounds.hi.z};
      for (int axis = 0; axis < 3; ++axis) {
        const V inv = hn::Div(hn::Set(d, 1.0), dir[axis]);
        V near = hn::Mul(hn::Sub(hn::Set(d, lo[axis]), o[axis]), inv);
        V far = hn::Mul(hn::Sub(hn::Set(d, hi[axis]), o[axis]), inv);
        const auto swap = hn::Gt(near, far);
        const V n2 = hn::IfThenElse(swap, far, near), f2 = hn::IfThenElse(swap, near, far);
        near = n2, far = f2;
        t0 = hn::IfThenElse(hn::Gt(near, t0), near, t0);
        t1 = hn::IfThenElse(hn::Lt(far, t1), far, t1);
        ok = hn::AndNot(hn::Gt(t0, t1), ok);
      }
    } else {
      const V a = dot(dx, dy, dz, dx, dy, dz);
      const V b = dot(ox, oy, oz, dx, dy, dz);
      const V s = hn::Div(b, a);
      const V px = hn::Sub(ox, hn::Mul(s, dx)), py = hn::Sub(oy, hn::Mul(s, dy)),
              pz = hn::Sub(oz, hn::Mul(s, dz));
      const V r2 = hn::Set(d, bounds.radius * bounds.radius);
      const V disc = hn::Mul(a, hn::Sub(r2, dot(px, py, pz, px, py, pz)));
      ok = hn::AndNot(hn::Lt(disc, hn::Zero(d)), ok);
      const V q = hn::Sub(hn::Neg(b), hn::CopySign(hn::Sqrt(disc), b));
      V r0 = hn::Div(q, a), r1 = hn::Div(hn::Sub(dot(ox, oy, oz, ox, oy, oz), r2), q);
      const auto zero_q = hn::Eq(q, hn::Zero(d));
      r0 = hn::IfThenZeroElse(zero_q, r0);
      r1 = hn::IfThenZeroElse(zero_q, r1);
      const auto swap = hn::Gt(r0, r1);
      const V lo = hn::IfThenElse(swap, r1, r0), hi = hn::IfThenElse(swap, r0, r1);
      t0 = hn::IfThenElse(hn::Lt(t0, lo), lo, t0);  // std::max(t0, r0)
      t1 = hn::IfThenElse(hn::Lt(hi, t1), hi, t1);  // std::min(t1, r1)
      ok = hn::AndNot(hn::Gt(t0, t1), ok);
    }
    hn::StoreU(t0, d, out.t0 + l);
    hn::StoreU(t1, d, out.t1 + l);
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, ok, bits);
    out.inside |= static_cast<unsigned>(bits[0]) << l;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace zs
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs {

HWY_EXPORT(ClipRays);

void Bounds::clip_rays(const ClipRays8& in, ClipRanges8& out) const {
  out.inside = 0;
  HWY_DYNAMIC_DISPATCH(ClipRays)(*this, in, out);
}

}  // namespace zs
#endif  // HWY_ONCE
