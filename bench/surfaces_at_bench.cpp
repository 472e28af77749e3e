// zs_bench_surfaces_at: the shading half of a hit — ImplicitObject::surface_at one hit at a time
// against surfaces_at for groups of n hits (the packet shading path's call, one vector gradient
// evaluation per group), and the gradient evaluation alone: scalar eval<Dual<double,3>> against
// eval_batch_gradient<4|8>. One item is one hit (or one point); ns per item compare directly.
// Hits: the first hits of bench/surfaces.h's camera rays, found once by a fine march.
#include <benchmark/benchmark.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench/surfaces.h"
#include "expr/batch_gradient.h"
#include "geom/implicit.h"
#include "math/dual.h"
#include "roots/march.h"

namespace zs::bench {
namespace {

struct Hits {
  std::unique_ptr<ImplicitObject> object;
  std::vector<glm::dvec3> o, d, p;
  std::vector<Root> roots;
};

const Hits& hits_of(size_t surface) {
  static std::vector<std::unique_ptr<Hits>> cache(surfaces().size());
  if (!cache[surface]) {
    const Surface& s = surfaces()[surface];
    auto h = std::make_unique<Hits>();
    h->object = std::make_unique<ImplicitObject>(
        s.name, compile_surface(s), s.bounds,
        std::make_shared<MarchBisect>(MarchBisectOptions{1e-3, 1e-12, 100000}), "bench");
    const expr::Tape& field = h->object->field();
    EvalStats stats;
    for (const RayQuery& q : camera_rays(s.bounds, field, 2048, 17)) {
      auto root = h->object->first_hit(q.origin, q.direction, 0,
                                       std::numeric_limits<double>::infinity(), stats);
      if (!root) continue;
      h->o.push_back(q.origin);
      h->d.push_back(q.direction);
      h->roots.push_back(*root);
      h->p.push_back(q.origin + root->t * q.direction);
    }
    cache[surface] = std::move(h);
  }
  return *cache[surface];
}

void one_at_a_time(benchmark::State& state, size_t surface) {
  const Hits& h = hits_of(surface);
  const size_t n = h.roots.size();
  std::vector<SurfacePoint> out(n);
  EvalStats stats;
  for (auto _ : state) {
    for (size_t i = 0; i < n; ++i) out[i] = h.object->surface_at(h.o[i], h.d[i], h.roots[i], stats);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void grouped(benchmark::State& state, size_t surface, int group) {
  const Hits& h = hits_of(surface);
  const size_t n = h.roots.size() / group * group;
  std::vector<SurfacePoint> out(n);
  EvalStats stats;
  for (auto _ : state) {
    for (size_t i = 0; i < n; i += group)
      h.object->surfaces_at(group, &h.o[i], &h.d[i], &h.roots[i], stats, &out[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void gradient_scalar(benchmark::State& state, size_t surface) {
  using D = Dual<double, 3>;
  const Hits& h = hits_of(surface);
  const expr::Tape& field = h.object->field();
  std::vector<D> out(h.p.size());
  for (auto _ : state) {
    for (size_t i = 0; i < h.p.size(); ++i)
      out[i] = field.eval<D>(D::variable(h.p[i].x, 0), D::variable(h.p[i].y, 1),
                             D::variable(h.p[i].z, 2));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * h.p.size()));
}

template <int N>
void gradient_batched(benchmark::State& state, size_t surface, expr::BatchIsa isa) {
  using D = Dual<double, 3>;
  const Hits& h = hits_of(surface);
  const size_t n = h.p.size() / N * N;
  std::vector<double> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) x[i] = h.p[i].x, y[i] = h.p[i].y, z[i] = h.p[i].z;
  std::vector<D> out(n);
  for (auto _ : state) {
    for (size_t i = 0; i < n; i += N)
      expr::eval_batch_gradient<N>(isa, h.object->field().program(), &x[i], &y[i], &z[i], &out[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void register_all() {
  const std::vector<expr::BatchIsa> isas = expr::batch_isas();  // every Highway target this CPU runs
  for (size_t i = 0; i < surfaces().size(); ++i) {
    const std::string name = surfaces()[i].name;
    benchmark::RegisterBenchmark(("gradient/scalar/" + name).c_str(),
                                 [i](benchmark::State& s) { gradient_scalar(s, i); });
    for (expr::BatchIsa isa : isas) {
      const std::string tag = std::string("_") + expr::to_string(isa) + "/" + name;
      benchmark::RegisterBenchmark(("gradient/batch4" + tag).c_str(), [i, isa](benchmark::State& s) {
        gradient_batched<4>(s, i, isa);
      });
      benchmark::RegisterBenchmark(("gradient/batch8" + tag).c_str(), [i, isa](benchmark::State& s) {
        gradient_batched<8>(s, i, isa);
      });
    }
    benchmark::RegisterBenchmark(("surface_at/" + name).c_str(),
                                 [i](benchmark::State& s) { one_at_a_time(s, i); });
    for (int group : {2, 4, 8})
      benchmark::RegisterBenchmark(("surfaces_at" + std::to_string(group) + "/" + name).c_str(),
                                   [i, group](benchmark::State& s) { grouped(s, i, group); });
  }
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
