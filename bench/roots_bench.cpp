// zs_bench_roots: root-finding throughput, strategy × surface. Every registered strategy (with
// its default options, double precision) meets every surface it can serve; new strategies show
// up here without editing this file. One item is one first_root call on a fixed set of
// camera-like rays clipped to the bounds (bench/surfaces.h).
//
// Counters: evals_per_ray (EvalStats::evals / rays: point, interval and jet evaluations alike;
// the polynomial strategies make one jet evaluation per ray and then work on the polynomial,
// which refine_per_ray shows), hit_rate (rays with a root / rays; sturm's is the reference, it
// misses no crossing), refine_per_ray (bracket refinement iterations / rays), and where nonzero
// exhausted_per_ray, unresolved_per_ray and max_slope. Names: roots/<strategy>/<surface>.
//
// Beside them, the shadow pencil's kernel alone: pencil/lines/<degree>, one item one
// pencil_lines call (8 lines of one fit of random coefficients: roots/pencil_sum).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/surfaces.h"
#include "roots/pencil_sum.h"
#include "roots/root_finder.h"

namespace zs::bench {
namespace {

constexpr size_t ray_count = 4096;

struct Case {
  const StrategyInfo* strategy;
  size_t surface;
};

void first_roots(benchmark::State& state, const Case& c) {
  const Surface& s = surfaces()[c.surface];
  const expr::Tape tape = compile_surface(s);
  const std::vector<RayQuery> rays = camera_rays(s.bounds, tape, ray_count, 7);

  StrategyContext context;
  context.bounds_diagonal = s.bounds.diagonal();
  context.box_lo = s.bounds.lo;
  context.box_hi = s.bounds.hi;
  context.field = &tape;
  context.precision = Precision::double_;
  std::vector<std::string> warnings;
  context.warnings = &warnings;
  const std::unique_ptr<RootFinder> finder =
      c.strategy->create(c.strategy->resolve({}, context), context);
  context.field = nullptr;  // valid during create only

  EvalStats stats;
  uint64_t hits = 0;
  for (auto _ : state) {
    for (const RayQuery& q : rays) {
      const auto root = finder->first_root(q, stats);
      hits += root.has_value();
      benchmark::DoNotOptimize(root);
    }
  }
  const double calls = static_cast<double>(state.iterations()) * static_cast<double>(rays.size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
  state.counters["evals_per_ray"] = benchmark::Counter(static_cast<double>(stats.evals) / calls);
  state.counters["hit_rate"] = benchmark::Counter(static_cast<double>(hits) / calls);
  state.counters["refine_per_ray"] =
      benchmark::Counter(static_cast<double>(stats.refine_iterations) / calls);
  // Only where they happen: rays given up on, spans left undecided, and the largest slope
  // lipschitz-bisect saw (above its max_gradient option means it may have left holes).
  if (stats.budget_exhausted > 0)
    state.counters["exhausted_per_ray"] =
        benchmark::Counter(static_cast<double>(stats.budget_exhausted) / calls);
  if (stats.unresolved > 0)
    state.counters["unresolved_per_ray"] =
        benchmark::Counter(static_cast<double>(stats.unresolved) / calls);
  if (stats.max_slope > 0) state.counters["max_slope"] = benchmark::Counter(stats.max_slope);
}

void pencil_lines_kernel(benchmark::State& state, int n) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> t(static_cast<size_t>((n + 1) * (n + 2) / 2 * pencil_lanes(n)));
  for (double& x : t) x = unit(random);
  double uh[pencil_max_lines], vh[pencil_max_lines], shift[pencil_max_lines], span[pencil_max_lines];
  for (int l = 0; l < pencil_max_lines; ++l)
    uh[l] = unit(random), vh[l] = unit(random), shift[l] = unit(random), span[l] = 0.5;
  std::vector<double> c(static_cast<size_t>((n + 1) * pencil_max_lines));
  double degrees[pencil_max_lines];
  for (auto _ : state) {
    pencil_lines(t.data(), n, uh, vh, shift, span, c.data(), degrees);
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
}

void register_all() {
  for (int n = 4; n <= 12; ++n)
    benchmark::RegisterBenchmark(("pencil/lines/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& state) { pencil_lines_kernel(state, n); });
  static std::vector<Case> cases;  // outlives the benchmarks, which hold pointers into it
  std::vector<expr::Tape> tapes;
  for (const Surface& s : surfaces()) tapes.push_back(compile_surface(s));
  for (const StrategyInfo& info : strategies())
    for (size_t i = 0; i < surfaces().size(); ++i)
      if (info.cannot_serve(tapes[i]).empty()) cases.push_back({&info, i});
  for (const Case& c : cases)
    benchmark::RegisterBenchmark(
        ("roots/" + c.strategy->name + "/" + surfaces()[c.surface].name).c_str(),
        [&c](benchmark::State& state) { first_roots(state, c); });
}

}  // namespace
}  // namespace zs::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  zs::bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
