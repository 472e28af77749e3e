// The per-pass lane work (sample points, coordinates, the scan for the first sign change) runs
// as vectors of a ray's samples; this file is compiled once per target by
// hwy/foreach_target.h and march_wide calls the best one (HWY_DYNAMIC_DISPATCH), as
// expr/batch_eval.cpp does. Every vector operation is one IEEE operation per lane (no FMA), so
// each t and point is the bits the one-ray march computes.
#include "roots/march_wide.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "expr/batch_eval.h"
#include "roots/march.h"
#include "roots/refine.h"

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "roots/march_wide.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

/// Points a refining ray contributes to each pass: multisection's eight (roots/ray_batch.h).
constexpr int K = expr::batch_width_narrow;
/// The most samples a marching ray contributes to each pass: sixteen where the tape is vector
/// code, eight where its libm calls run lane by lane (expr::batch_width_for).
constexpr int KM = expr::batch_width_wide;
static_assert(KM % K == 0 && KM <= 16);
constexpr int max_lanes = KM * max_wide_rays;

/// One ray's place in the march: its run, the samples of the run taken so far, and — while a
/// bracket is being refined — the bracket. The fields mirror UniformBrackets and multisect
/// (roots/march.cpp, roots/ray_batch.h) so that each step can be checked against them.
template <class T>
struct Lane {
  RayIn<T> ray{RayQuery{}};
  const WideRay* source = nullptr;
  WideResult* result = nullptr;
  EvalStats stats;  ///< the ray's work, handed over only when it is settled here
  int run = -1;     ///< the run being marched
  long n = 0;       ///< the run's steps: samples 0 … n
  long next = 0;    ///< the first sample not yet taken
  T t0 = 0, t1 = 0, h = 0;
  T ta = 0, ga = 0;  ///< the last sample taken
  bool refining = false;
  Bracket<T> br{};
  T tol = 0;
  T points[KM];   ///< this pass's t values
  int width = K;  ///< how many
  bool done = false;

  T t_at(long i) const { return i == 0 ? t0 : i == n ? t1 : t0 + static_cast<T>(i) * h; }
};

template <class T>
class WideMarch {
 public:
  WideMarch(const MarchOptions& options, WideSearch search, const WideRay* rays, int count,
            WideResult* results)
      : options_(options),
        any_(search == WideSearch::any),
        refine_{options.tolerance, options.max_iterations},
        field_(*rays[0].query->field),
        frame_(thread_frame(field_.program())),
        march_width_(expr::batch_width_for(field_.program())),
        count_(count) {
    for (int r = 0; r < count; ++r) {
      Lane<T>& lane = lanes_[r];
      lane.ray = RayIn<T>(*rays[r].query);
      lane.source = &rays[r];
      lane.result = &results[r];
      *lane.result = {};
      next_run(lane);
    }
  }

  /// Passes until every ray is settled; then the work of those settled here is handed over.
  void run(EvalStats* const* stats) {
    for (;;) {
      int slots = 0;
      for (int r = 0; r < count_; ++r) {
        Lane<T>& lane = lanes_[r];
        if (!lane.done && prepare(lane)) slot_[slots++] = r;
      }
      if (slots == 0) break;
      const T* values = evaluate(slots);
      for (int s = 0; s < slots; ++s) {
        Lane<T>& lane = lanes_[slot_[s]];
        const T* g = values + offset_[s];
        if (lane.refining)
          refine_step(lane, g);
        else
          march_step(lane, g);
      }
    }
    for (int r = 0; r < count_; ++r)
      if (lanes_[r].result->outcome != WideOutcome::scalar) *stats[r] += lanes_[r].stats;
  }

 private:
  /// The next run with a span to march, as UniformBrackets sets one up; done when none is left.
  void next_run(Lane<T>& lane) {
    lane.refining = false;
    while (++lane.run < lane.source->run_count) {
      const double a = lane.source->runs[2 * lane.run], b = lane.source->runs[2 * lane.run + 1];
      const double span = b - a;
      if (!(span > 0)) continue;
      double steps = std::ceil(span / options_.step);
      if (steps > static_cast<double>(options_.max_steps)) {
        steps = static_cast<double>(options_.max_steps);
        ++lane.stats.budget_exhausted;
      }
      lane.t0 = static_cast<T>(a);
      lane.t1 = static_cast<T>(b);
      lane.n = std::max(1L, static_cast<long>(steps));
      lane.h = static_cast<T>(span / static_cast<double>(lane.n));
      lane.next = 0;
      return;
    }
    lane.done = true;
  }

  void settle(Lane<T>& lane, const Bracket<T>& br) {
    lane.result->outcome = WideOutcome::root;
    lane.result->root = to_root(br);
    lane.result->run = lane.run;
    lane.done = true;
  }

  void hand_back(Lane<T>& lane) {
    lane.result->outcome = WideOutcome::scalar;
    lane.done = true;
  }

  /// This pass's t values of the lane; false when the lane settled without needing any (its
  /// multisection points no longer distinct, so bisection finished it one point at a time).
  bool prepare(Lane<T>& lane) {
    if (lane.refining) {
      Bracket<T>& br = lane.br;
      // multisect's points a + (l + 1)·h, the product rounded, then the sum; distinct when
      // each exceeds the one before it (a + l·h, computed alike: a itself for the first) and b
      // the last. In registers: reading back the stored points shifted by one lane would wait
      // for the stores.
      lane.width = K;
      const T h = (br.b - br.a) / (K + 1);
      const auto a = hn::Set(d_, br.a), step = hn::Set(d_, h);
      bool distinct = br.a + static_cast<T>(K) * h < br.b;
      for (int l = 0; l < K; l += L) {
        const auto before = hn::Add(a, hn::Mul(hn::Iota(d_, static_cast<T>(l)), step));
        const auto point = hn::Add(a, hn::Mul(hn::Iota(d_, static_cast<T>(l + 1)), step));
        hn::StoreU(point, d_, lane.points + l);
        distinct = distinct && hn::AllTrue(d_, hn::Gt(point, before));
      }
      if (distinct) return true;
      // As multisect: the last bits by bisection.
      const RayFunction<T> g(*lane.source->query, lane.stats);
      const auto refined = bisect(g, br, refine_, lane.stats);
      if (refined) {
        settle(lane, *refined);
        return false;
      }
      lane.refining = false;  // a NaN boundary: march on
      if (lane.next > lane.n) next_run(lane);
      if (lane.done) return false;
    }
    // The run's samples next, next + 1, …; past n the block repeats t1, as UniformBrackets does.
    // A marching ray takes more samples a pass than a refining one: a pass's cost is mostly per
    // ray, and the samples past a sign change are only a run's last pass. A run with no more
    // than K samples left takes K: the lanes past its end would only repeat t1.
    const int width = lane.width = lane.n - lane.next < K ? K : march_width_;
    // t_at(min(i, n)) for i = next, next + 1, …: t0 + i·h, the product rounded, then the sum,
    // with t0 itself at i = 0 and t1 from n on; in lanes while every i is exact in T.
    if (lane.n + KM > (long{1} << std::numeric_limits<T>::digits)) {
      for (int l = 0; l < width; ++l) lane.points[l] = lane.t_at(std::min(lane.next + l, lane.n));
      return true;
    }
    const auto t0 = hn::Set(d_, lane.t0), t1 = hn::Set(d_, lane.t1), h = hn::Set(d_, lane.h);
    const auto last = hn::Set(d_, static_cast<T>(lane.n));
    for (int l = 0; l < width; l += L) {
      const auto i = hn::Iota(d_, static_cast<T>(lane.next + l));
      auto t = hn::Add(t0, hn::Mul(i, h));
      t = hn::IfThenElse(hn::Eq(i, hn::Zero(d_)), t0, t);
      t = hn::IfThenElse(hn::Ge(i, last), t1, t);
      hn::StoreU(t, d_, lane.points + l);
    }
    return true;
  }

  /// The lanes of g[0 .. width) not of the sign `negative` says (NaN and ±0 included: neither
  /// < 0 nor > 0), as bits; the infinite lanes in `infinite`. One mask per vector, no branch on
  /// the data.
  unsigned off_sign(const T* g, int width, bool negative, unsigned& infinite) const {
    unsigned off = 0;
    const auto zero = hn::Zero(d_);
    for (int l0 = 0; l0 < width; l0 += L) {
      const auto v = hn::LoadU(d_, g + l0);
      const auto of_sign = negative ? hn::Lt(v, zero) : hn::Gt(v, zero);
      uint8_t bits[8] = {}, inf_bits[8] = {};
      hn::StoreMaskBits(d_, hn::Not(of_sign), bits);
      hn::StoreMaskBits(d_, hn::IsInf(v), inf_bits);
      off |= static_cast<unsigned>(bits[0]) << l0;
      infinite |= static_cast<unsigned>(inf_bits[0]) << l0;
    }
    return off;
  }

  /// g at every slot's points: slot s's in lanes [offset_[s], offset_[s] + its width).
  const T* evaluate(int slots) {
    int total = 0;
    for (int s = 0; s < slots; ++s) {
      offset_[s] = total;
      total += lanes_[slot_[s]].width;
    }
    // The narrowest block that holds every slot (8 or 16 lanes, else a multiple of 32: most
    // passes have 7 or 8 rays, fewer as they settle); lanes past the last slot repeat its last
    // point. The blocks of 32 lanes and more are written straight into the frame's slots
    // (expr::BatchFrame).
    const int width = total <= 8 ? 8 : total <= 16 ? 16 : (total + 31) / 32 * 32;
    const bool framed = width >= 32;
    T* x = framed ? frame_.x() : x_;
    T* y = framed ? frame_.y() : y_;
    T* z = framed ? frame_.z() : z_;
    for (int s = 0; s < slots; ++s) {
      const Lane<T>& lane = lanes_[slot_[s]];
      const RayIn<T>& r = lane.ray;
      // o + t·d per coordinate, as RayFunction computes it.
      const auto ox = hn::Set(d_, r.ox), oy = hn::Set(d_, r.oy), oz = hn::Set(d_, r.oz);
      const auto dx = hn::Set(d_, r.dx), dy = hn::Set(d_, r.dy), dz = hn::Set(d_, r.dz);
      const int at = offset_[s];
      for (int l = 0; l < lane.width; l += L) {
        const auto t = hn::LoadU(d_, lane.points + l);
        hn::StoreU(hn::Add(ox, hn::Mul(t, dx)), d_, x + at + l);
        hn::StoreU(hn::Add(oy, hn::Mul(t, dy)), d_, y + at + l);
        hn::StoreU(hn::Add(oz, hn::Mul(t, dz)), d_, z + at + l);
      }
    }
    if (total < width) {
      const auto px = hn::Set(d_, x[total - 1]), py = hn::Set(d_, y[total - 1]),
                 pz = hn::Set(d_, z[total - 1]);
      for (int i = total; i < width; i += L) {
        hn::StoreU(px, d_, x + i);
        hn::StoreU(py, d_, y + i);
        hn::StoreU(pz, d_, z + i);
      }
    }
    switch (width) {
      case 8: expr::eval_batch<T, 8>(field_, x_, y_, z_, g_); return g_;
      case 16: expr::eval_batch<T, 16>(field_, x_, y_, z_, g_); return g_;
      default: return frame_.run(width);
    }
  }

  /// UniformBrackets' loop over the samples of one pass: the first sign change starts the
  /// refinement; a NaN sample hands the ray back. The samples that keep the last one's sign
  /// (not NaN, not zero) are found in one mask and counted together, as skip_quiet does.
  void march_step(Lane<T>& lane, const T* g) {
    EvalStats& stats = lane.stats;
    const long first = lane.next;  // the sample in lane 0
    int l = 0;
    if (first == 0) {
      count_evaluation(stats, g[0]);
      if (std::isnan(g[0])) return hand_back(lane);
      lane.ta = lane.t0;
      lane.ga = g[0];
      l = 1;
      // An exact zero at the run's start: multisect's exact end.
      if (lane.ga == 0) return settle(lane, Bracket<T>{lane.t0, lane.t0, T(0), T(0)});
    }
    const int end = static_cast<int>(std::min<long>(lane.width, lane.n - first + 1));
    unsigned infinite = 0;
    const unsigned loud = off_sign(g, lane.width, lane.ga < 0, infinite);
    const unsigned from_l = ~((1u << l) - 1);
    const unsigned ahead = loud & from_l & ((1u << end) - 1);
    const int stop = ahead ? std::countr_zero(ahead) : end;
    if (stop > l) {
      const unsigned quiet = from_l & ((1u << stop) - 1);
      stats.evals += static_cast<uint64_t>(stop - l);
      stats.steps += static_cast<uint64_t>(stop - l);
      if (infinite & quiet) stats.nonfinite += static_cast<uint64_t>(std::popcount(infinite & quiet));
      lane.ta = lane.points[stop - 1];
      lane.ga = g[stop - 1];
    }
    lane.next = first + stop;
    if (stop == end) {
      if (lane.next > lane.n) next_run(lane);
      return;
    }
    // Not quiet: NaN, an exact zero or the other sign.
    const T gb = g[stop];
    count_evaluation(stats, gb);
    ++stats.steps;
    if (std::isnan(gb)) return hand_back(lane);
    const Bracket<T> br{lane.ta, lane.points[stop], lane.ga, gb};
    lane.ta = br.b;
    lane.ga = gb;
    ++stats.brackets;
    lane.next = first + stop + 1;
    if (any_) {
      // any_root_of: a sign change between finite samples is a root, unrefined.
      lane.result->outcome = WideOutcome::root;
      lane.result->root = Root{lane.t0, lane.t1 - lane.t0};
      lane.result->run = lane.run;
      lane.done = true;
      return;
    }
    start_refinement(lane, br);
  }

  /// multisect's set-up: an exact end is the root, a bracket already narrow enough is one.
  void start_refinement(Lane<T>& lane, const Bracket<T>& br) {
    using namespace refine_detail;
    if (options_.refiner != BracketRefiner::bisection) {
      // Illinois, TOMS 748 and Newton refine one point at a time: the ray's own, as
      // UniformMarch::first calls them; a bracket they reject lets the march go on.
      const RayFunction<T> g(*lane.source->query, lane.stats);
      std::optional<Bracket<T>> refined;
      switch (options_.refiner) {
        case BracketRefiner::illinois: refined = illinois(g, br, refine_, lane.stats); break;
        case BracketRefiner::toms748: refined = toms748(g, br, refine_, lane.stats); break;
        case BracketRefiner::newton: refined = newton(g, br, refine_, lane.stats); break;
        case BracketRefiner::bisection: break;
      }
      if (refined) return settle(lane, *refined);
      if (lane.next > lane.n) next_run(lane);
      return;
    }
    if (auto exact = exact_end(br)) return settle(lane, *exact);
    lane.br = br;
    lane.tol = stop_width(br, refine_);
    lane.refining = true;
    if (!(br.b - br.a > lane.tol)) finish_refinement(lane);
  }

  /// One of multisect's passes: the first of the nine parts that holds a sign change (or
  /// reaches a NaN point) is kept.
  void refine_step(Lane<T>& lane, const T* v) {
    using namespace refine_detail;
    EvalStats& stats = lane.stats;
    Bracket<T>& br = lane.br;
    // The first point off g(a)'s sign (NaN, zero or the other sign) ends the scan; the points
    // up to it are counted, as multisect counts them.
    unsigned infinite = 0;
    const unsigned off = off_sign(v, K, br.ga < 0, infinite);
    const int l = off ? std::countr_zero(off) : K;
    const int counted = std::min(l + 1, K);
    stats.evals += static_cast<uint64_t>(counted);
    stats.refine_iterations += static_cast<uint64_t>(counted);
    const unsigned scanned = (1u << counted) - 1;
    if (infinite & scanned) stats.nonfinite += static_cast<uint64_t>(std::popcount(infinite & scanned));
    if (l < K && std::isnan(v[l])) ++stats.nonfinite;
    if (l < K && v[l] == 0) return settle(lane, Bracket<T>{lane.points[l], lane.points[l], v[l], v[l]});
    if (l < K) {
      br.b = lane.points[l], br.gb = v[l];
      if (l > 0) br.a = lane.points[l - 1], br.ga = v[l - 1];
    } else {
      br.a = lane.points[K - 1], br.ga = v[K - 1];
    }
    if (!(br.b - br.a > lane.tol)) finish_refinement(lane);
  }

  /// multisect's end: a bracket that converged onto a NaN boundary is no root, and the march
  /// goes on past it.
  void finish_refinement(Lane<T>& lane) {
    lane.refining = false;
    if (std::isnan(lane.br.gb)) {
      if (lane.next > lane.n) next_run(lane);
      return;
    }
    lane.br.spans_nonfinite = false;
    settle(lane, lane.br);
  }

  /// This thread's frame, bound to `program`: its constants are written once per tape, not
  /// once per wide search (a frame's fill was 1 % of a marching frame).
  static expr::BatchFrame<T, max_lanes>& thread_frame(const expr::TapeProgram& program) {
    thread_local std::optional<expr::BatchFrame<T, max_lanes>> frame;
    if (frame)
      frame->bind(program);
    else
      frame.emplace(program);
    return *frame;
  }

  static constexpr hn::CappedTag<T, K> d_{};
  static constexpr int L = static_cast<int>(hn::MaxLanes(d_));
  static_assert(K % L == 0 && L <= 8);

  const MarchOptions& options_;
  const bool any_;
  const RefineOptions refine_;
  const expr::Tape& field_;
  expr::BatchFrame<T, max_lanes>& frame_;
  const int march_width_;  ///< a marching ray's samples a pass (K or KM)
  int count_;
  Lane<T> lanes_[max_wide_rays];
  int slot_[max_wide_rays];
  int offset_[max_wide_rays];  ///< slot s's first lane of the block
  // The 8- and 16-lane blocks' coordinates and values (eval_batch).
  alignas(64) T x_[2 * K], y_[2 * K], z_[2 * K], g_[2 * K];
};

}  // namespace

void MarchWideD(const MarchOptions& options, WideSearch search, const WideRay* rays,
                      int count, WideResult* results, EvalStats* const* stats) {
  WideMarch<double> march(options, search, rays, count, results);
  march.run(stats);
}

void MarchWideF(const MarchOptions& options, WideSearch search, const WideRay* rays,
                      int count, WideResult* results, EvalStats* const* stats) {
  WideMarch<float> march(options, search, rays, count, results);
  march.run(stats);
}

}  // namespace HWY_NAMESPACE
}  // namespace zs
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs {

HWY_EXPORT(MarchWideD);
HWY_EXPORT(MarchWideF);

void march_wide(const MarchOptions& options, WideSearch search, const WideRay* rays,
                       int count, WideResult* results, EvalStats* const* stats) {
  if (count <= 0) return;
  if (options.precision == Precision::single)
    HWY_DYNAMIC_DISPATCH(MarchWideF)(options, search, rays, count, results, stats);
  else
    HWY_DYNAMIC_DISPATCH(MarchWideD)(options, search, rays, count, results, stats);
}

}  // namespace zs
#endif  // HWY_ONCE
