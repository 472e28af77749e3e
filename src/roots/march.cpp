#include "roots/march.h"

#include <bit>
#include <cmath>
#include <cstdint>

#include "roots/families.h"
#include "roots/march_wide.h"
#include "roots/ray_batch.h"

namespace zs {
namespace {

/// Samples g at n + 1 evenly spaced points of [t0, t1] and yields each sign change in turn.
/// NaN samples carry no sign information and are skipped (a bracket then spans them).
/// The samples are computed RayBatch::lanes() at a time (roots/ray_batch.h), bit for bit the
/// values g gives one by one; only the samples the scan reaches are counted in EvalStats, so the
/// stats, the brackets and the refinement are those of a one-by-one march.
template <class T>
class UniformBrackets {
 public:
  UniformBrackets(const RayFunction<T>& g, const RayQuery& q, const MarchOptions& opt)
      : g_(g), batch_(q), t0_(static_cast<T>(q.t0)), t1_(static_cast<T>(q.t1)), tolerance_(static_cast<T>(opt.tolerance)) {
    const double span = q.t1 - q.t0;
    if (!(span > 0)) return;
    double steps = std::ceil(span / opt.step);
    if (steps > static_cast<double>(opt.max_steps)) {
      // Keep covering the whole span rather than stopping early: a wider step may miss thin
      // features, but a truncated march would miss everything beyond it.
      steps = static_cast<double>(opt.max_steps);
      ++g.stats().budget_exhausted;
    }
    n_ = std::max(1L, static_cast<long>(steps));
    h_ = static_cast<T>(span / static_cast<double>(n_));
  }

  std::optional<Bracket<T>> operator()() {
    if (n_ == 0) return std::nullopt;
    if (i_ == 0) {
      ta_ = t0_;
      ga_ = sample(0);
      ++i_;
      if (ga_ == 0) return Bracket<T>{ta_, ta_, ga_, ga_};
    }
    for (; i_ <= n_; ++i_) {
      if (!std::isnan(ga_)) {
        skip_quiet();
        if (i_ > n_) break;
      }
      // t from the index, not by accumulating h, so the last sample is exactly t1.
      const T tb = t_at(i_);
      const T gb = sample(i_);
      ++g_.stats().steps;
      if (std::isnan(gb)) {
        skipped_ = true;
        t_nan_ = tb;
        continue;
      }
      if (std::isnan(ga_)) {
        // Entering f's domain (log, sqrt of negatives): a root may lie between its edge and
        // this first finite sample, closer than a step. Find the edge by bisection on NaN.
        const T t_nan = i_ == 1 ? t0_ : t_nan_;
        std::optional<Bracket<T>> entry = domain_entry(g_, t_nan, tb, gb, tolerance_);
        ta_ = tb;
        ga_ = gb;
        skipped_ = false;
        if (entry) {
          ++g_.stats().brackets;
          ++i_;
          return entry;
        }
        if (ga_ == 0) {
          ++i_;
          return Bracket<T>{ta_, ta_, ga_, ga_};
        }
        continue;
      }
      const Bracket<T> br{ta_, tb, ga_, gb, skipped_};
      ta_ = tb;
      ga_ = gb;
      skipped_ = false;
      if (changes_sign(br.ga, br.gb)) {
        ++g_.stats().brackets;
        ++i_;
        return br;
      }
    }
    return std::nullopt;
  }

 private:
  /// Sample i's t: from the index, not by accumulating h, so the last sample is exactly t1.
  T t_at(long i) const { return i == 0 ? t0_ : i == n_ ? t1_ : t0_ + static_cast<T>(i) * h_; }

  /// g(t_at(i)), from the block of samples i, i + 1, … evaluated together when i is past the
  /// block in hand. The last block repeats t1 in its lanes beyond n.
  T sample(long i) {
    fetch(i);
    const T g = g_block_[i - first_];
    RayBatch<T>::count(g_.stats(), g);
    return g;
  }

  /// Makes sample i one of the block in hand.
  void fetch(long i) {
    if (i >= first_ && i < first_ + batch_.lanes()) return;
    first_ = i;
    T t[RayBatch<T>::max_lanes];
    for (int l = 0; l < batch_.lanes(); ++l) t[l] = t_at(std::min(i + l, n_));
    batch_(t, g_block_);
  }

  /// Moves i_ past the samples of its block that are quiet: not NaN, not zero, of ga_'s sign
  /// (finite ga_). They give no bracket, so they are only counted, as the loop would count them
  /// one by one; the first sample that is not quiet is left to the loop. The block is tested in
  /// one branch-free pass (a mask) instead of sample by sample.
  void skip_quiet() {
    fetch(i_);
    const int lanes = batch_.lanes();
    const bool negative = ga_ < 0;
    uint32_t loud = 0, infinite = 0;
    for (int l = 0; l < lanes; ++l) {
      const T g = g_block_[l];
      const bool quiet = g == g && g != 0 && (g < 0) == negative;
      loud |= static_cast<uint32_t>(!quiet) << l;
      infinite |= static_cast<uint32_t>(std::isinf(g)) << l;
    }
    const int from = static_cast<int>(i_ - first_);
    const int in_block = static_cast<int>(std::min<long>(lanes, n_ + 1 - first_));
    const uint32_t ahead = (loud >> from) << from;
    const int to = ahead ? std::min(std::countr_zero(ahead), in_block) : in_block;
    if (to == from) return;
    const uint32_t skipped = (to == 32 ? ~0u : (1u << to) - 1) & ~((1u << from) - 1);
    EvalStats& stats = g_.stats();
    stats.evals += static_cast<uint64_t>(to - from);
    stats.steps += static_cast<uint64_t>(to - from);
    stats.nonfinite += static_cast<uint64_t>(std::popcount(infinite & skipped));
    i_ = first_ + to;
    ta_ = t_at(i_ - 1);
    ga_ = g_block_[to - 1];
    skipped_ = false;
  }

  const RayFunction<T>& g_;
  RayBatch<T> batch_;
  long first_ = -RayBatch<T>::max_lanes;  ///< the index of the sample in g_block_[0]
  T g_block_[RayBatch<T>::max_lanes];
  T t0_, t1_;
  T tolerance_;  ///< how closely the edge of f's domain is located
  long n_ = 0, i_ = 0;
  T h_ = 0;
  T ta_ = 0, ga_ = 0;
  T t_nan_ = 0;  ///< the last NaN sample
  bool skipped_ = false;
};

}  // namespace

template <class T>
std::optional<Root> UniformMarch::first(const RayQuery& q, EvalStats& stats) const {
  const RayFunction<T> g(q, stats);
  const RefineOptions refine_options{options_.tolerance, options_.max_iterations};
  UniformBrackets<T> brackets(g, q, options_);
  // One loop per refiner (the switch is per ray, the loops are not).
  auto run = [&](auto refine_bracket) { return first_root_of<T>(brackets, refine_bracket); };
  switch (options_.refiner) {
    case BracketRefiner::illinois:
      return run([&](const Bracket<T>& br) { return illinois(g, br, refine_options, stats); });
    case BracketRefiner::toms748:
      return run([&](const Bracket<T>& br) { return toms748(g, br, refine_options, stats); });
    case BracketRefiner::newton:
      return run([&](const Bracket<T>& br) { return newton(g, br, refine_options, stats); });
    case BracketRefiner::bisection: break;
  }
  // Bisection eight points a pass, in the lanes (roots/ray_batch.h).
  const RayBatch<T> batch(q);
  return run([&](const Bracket<T>& br) { return multisect(batch, g, br, refine_options, stats); });
}

template <class T>
bool UniformMarch::any(const RayQuery& q, EvalStats& stats) const {
  const RayFunction<T> g(q, stats);
  const RefineOptions refine_options{options_.tolerance, options_.max_iterations};
  UniformBrackets<T> brackets(g, q, options_);
  // Only a bracket across NaN samples is refined, and bisection is the one refiner that
  // handles NaN samples itself.
  return any_root_of<T>(brackets,
                        [&](const Bracket<T>& br) { return bisect(g, br, refine_options, stats); });
}

std::optional<Root> UniformMarch::first_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? first<float>(q, stats) : first<double>(q, stats);
}

bool UniformMarch::any_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? any<float>(q, stats) : any<double>(q, stats);
}

bool UniformMarch::has_wide_path() const { return true; }

void UniformMarch::first_roots(const WideRay* rays, int count, WideResult* results,
                               EvalStats* const* stats) const {
  march_wide(options_, WideSearch::first, rays, count, results, stats);
}

void UniformMarch::any_roots(const WideRay* rays, int count, WideResult* results,
                             EvalStats* const* stats) const {
  march_wide(options_, WideSearch::any, rays, count, results, stats);
}

void append_march_strategies(std::vector<StrategyInfo>& list) {
  for (BracketRefiner refiner : {BracketRefiner::bisection, BracketRefiner::illinois,
                                 BracketRefiner::toms748, BracketRefiner::newton})
    list.push_back(march_strategy(refiner));
}

StrategyInfo march_bisect_strategy() { return march_strategy(BracketRefiner::bisection); }

StrategyInfo march_strategy(BracketRefiner refiner) {
  StrategyInfo info;
  // Their cost is steps through the span: skipping empty bricks pays (geom/bricks).
  info.automatic_bricks = 64;
  info.options = {
      {"step", 1.0 / 512, 1e-12, 1e12, OptionScale::bounds,
       "marching step in object units (default: bounds diagonal / 512)", false},
      {"tolerance", 1e-9, 0, 1e12, OptionScale::bounds,
       "refinement stops at this bracket width (default: bounds diagonal × 1e-9)", false},
      {"max_steps", 100000, 1, 1e9, OptionScale::absolute,
       "steps per ray before the step is widened (and the ray counted)", true},
  };
  const OptionSpec max_iterations{
      "max_iterations", 100, 1, 1e6, OptionScale::absolute,
      "refinement evaluations per bracket; when used up the bracket so far is the hit (and the "
      "ray is counted)",
      true};
  switch (refiner) {
    case BracketRefiner::bisection:
      info.name = "march-bisect";
      info.summary =
          "uniform steps, first sign change, bisection (misses features thinner than a step)";
      break;
    case BracketRefiner::illinois:
      info.name = "march-illinois";
      info.summary = "uniform steps, first sign change, Illinois regula falsi (superlinear)";
      info.options.push_back(max_iterations);
      break;
    case BracketRefiner::toms748:
      info.name = "march-toms748";
      info.summary = "uniform steps, first sign change, TOMS 748 (Boost.Math)";
      info.options.push_back(max_iterations);
      break;
    case BracketRefiner::newton:
      info.name = "march-newton";
      info.summary =
          "uniform steps, first sign change, Newton on g' (dual numbers) safeguarded by bisection";
      info.options.push_back(max_iterations);
      break;
  }
  info.create = [refiner](const StrategyOptions& o,
                          const StrategyContext& context) -> std::unique_ptr<RootFinder> {
    MarchOptions opt;
    opt.step = o.at("step");
    opt.tolerance = o.at("tolerance");
    opt.max_steps = static_cast<long>(o.at("max_steps"));
    opt.refiner = refiner;
    if (auto it = o.find("max_iterations"); it != o.end())
      opt.max_iterations = static_cast<long>(it->second);
    opt.precision = context.precision;
    return std::make_unique<UniformMarch>(opt);
  };
  return info;
}

}  // namespace zs
