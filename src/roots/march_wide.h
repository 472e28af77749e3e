// roots/march_wide: the uniform march (UniformMarch, every refiner) for up to eight rays at
// once — each pass over the tape evaluates the next sixteen march samples of every ray still
// marching (eight where the tape's libm calls run lane by lane, or where no more than eight
// are left in the ray's run) and march-bisect's eight multisection points of every ray
// refining, as one block of up to 128 lanes (expr/batch_eval); Illinois, TOMS 748 and Newton
// refine a ray's bracket one point at a time, as they do for one ray. The block is up to eight
// times wider than one ray's sixteen lanes, so the interpreter's cost per instruction is shared
// by that many more samples (docs/architecture.md §7, "Rays in lanes").
//
// Each ray's samples, brackets, roots and counts are the ones UniformMarch::first_root gives
// over each of its runs in turn (the same t, the same arithmetic, lane for lane): the wide path
// changes the order of work, not its result. What only the one-ray march handles — a NaN
// sample, the edge of f's domain — is handed back (WideOutcome::scalar) before any of its work
// is counted, and the caller asks first_root.
#pragma once

#include <cstdint>

#include "roots/root_finder.h"

namespace zs {

/// The most rays first_roots takes at once (a camera packet's).
inline constexpr int max_wide_rays = 8;

/// One ray of a wide search: the field, origin and direction of `query` (its t0 and t1 unused),
/// marched over its runs [runs[2k], runs[2k + 1]] in order, nearest first, as first_root would
/// march a query with t0 = runs[2k] and t1 = runs[2k + 1]; the first run with a root ends it.
struct WideRay {
  const RayQuery* query = nullptr;
  const double* runs = nullptr;
  int run_count = 0;
};

enum class WideOutcome : uint8_t {
  none,    ///< no root in any run
  root,    ///< `root` is the first root
  scalar,  ///< not settled here (a NaN sample): nothing was counted, ask first_root run by run
};

struct WideResult {
  WideOutcome outcome = WideOutcome::none;
  Root root;
  int run = -1;  ///< the run the root lies in
};

struct MarchOptions;

/// What a wide search looks for.
enum class WideSearch : uint8_t {
  first,  ///< the first root, refined (first_root)
  any,    ///< whether there is one (any_root): the first sign change settles it, unrefined
};

/// UniformMarch's march with options.refiner, in options.precision, over rays[0 .. count), count ≤
/// max_wide_rays: results[i] and the work counted in stats[i] are those of first_root (or
/// any_root) over rays[i]'s runs, none counted where the outcome is `scalar`. For `any`, a
/// root's t and t_err are the run it lies in. All rays share one field.
void march_wide(const MarchOptions& options, WideSearch search, const WideRay* rays,
                       int count, WideResult* results, EvalStats* const* stats);

}  // namespace zs
