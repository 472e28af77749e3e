// zs_bench_eval: tape evaluation throughput, number type × surface. One item is one evaluation
// of f (for "jet", one restriction of f to a ray: restrict_to_ray, what sturm/descartes/
// closed-form do once per ray). Names: eval/<type>/<surface>; the label is the tape length.
// The batched evaluator (expr/batch_eval): eval/batch<N>_<isa>/<float|double>/<surface>, one
// item still one point, so its ns per item compares with eval/<float|double>/<surface> directly.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bench/surfaces.h"
#include "expr/batch_eval.h"
#include "expr/expr.h"
#include "expr/tape.h"
#include "math/dual.h"
#include "math/interval.h"
#include "math/interval_dual.h"
#include "roots/restrict.h"

namespace zs::bench {
namespace {

constexpr size_t point_count = 1024;

/// The inputs one evaluation of type T gets at point p, moving along direction d, for a box of
/// half-width h around p.
template <class T>
struct Inputs;

template <>
struct Inputs<float> {
  static std::array<float, 3> at(const glm::dvec3& p, const glm::dvec3&, double) {
    return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  }
};
template <>
struct Inputs<double> {
  static std::array<double, 3> at(const glm::dvec3& p, const glm::dvec3&, double) {
    return {p.x, p.y, p.z};
  }
};
/// Directional derivative along a ray (what march-newton uses).
template <>
struct Inputs<Dual<double, 1>> {
  using D = Dual<double, 1>;
  static std::array<D, 3> at(const glm::dvec3& p, const glm::dvec3& d, double) {
    return {D(p.x, {d.x}), D(p.y, {d.y}), D(p.z, {d.z})};
  }
};
/// Full gradient (normals, Lipschitz estimates).
template <>
struct Inputs<Dual<double, 3>> {
  using D = Dual<double, 3>;
  static std::array<D, 3> at(const glm::dvec3& p, const glm::dvec3&, double) {
    return {D::variable(p.x, 0), D::variable(p.y, 1), D::variable(p.z, 2)};
  }
};
template <>
struct Inputs<Interval<double>> {
  using I = Interval<double>;
  static std::array<I, 3> at(const glm::dvec3& p, const glm::dvec3&, double h) {
    return {I(p.x - h, p.x + h), I(p.y - h, p.y + h), I(p.z - h, p.z + h)};
  }
};
/// Value and directional-derivative enclosures over a ray segment (the interval strategy).
template <>
struct Inputs<IntervalDual<double>> {
  using I = Interval<double>;
  using ID = IntervalDual<double>;
  static std::array<ID, 3> at(const glm::dvec3& p, const glm::dvec3& d, double h) {
    auto axis = [&](double c, double dc) {
      const double a = c - h * dc, b = c + h * dc;
      return ID(I(std::min(a, b), std::max(a, b)), I(dc));
    };
    return {axis(p.x, d.x), axis(p.y, d.y), axis(p.z, d.z)};
  }
};

template <class T>
void eval_type(benchmark::State& state, size_t surface_index) {
  const Surface& s = surfaces()[surface_index];
  const expr::Tape tape = compile_surface(s);
  const std::vector<glm::dvec3> points = points_in(s.bounds, point_count, 1);
  Rng rng(2);
  // Interval boxes 1/64 of the bounds diagonal wide: a typical cell of a subdivision solver.
  const double h = s.bounds.diagonal() / 128;
  std::vector<std::array<T, 3>> inputs;
  inputs.reserve(points.size());
  for (const glm::dvec3& p : points) inputs.push_back(Inputs<T>::at(p, rng.unit_vector(), h));
  for (auto _ : state) {
    for (const auto& in : inputs) {
      T r = tape.eval<T>(in[0], in[1], in[2]);
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(inputs.size()));
  state.SetLabel(std::to_string(tape.size()) + " instr");
}

/// restrict_to_ray: one Jet<double, N> evaluation (N = the smallest instantiated size ≥ degree)
/// plus the trimming of negligible leading coefficients.
void eval_jet(benchmark::State& state, size_t surface_index) {
  const Surface& s = surfaces()[surface_index];
  const expr::Tape tape = compile_surface(s);
  const std::vector<RayQuery> rays = camera_rays(s.bounds, tape, point_count, 3);
  EvalStats stats;
  for (auto _ : state) {
    for (const RayQuery& q : rays) {
      auto p = restrict_to_ray(q, stats);
      benchmark::DoNotOptimize(p);
    }
  }
  if (stats.nonfinite > 0) state.SkipWithError("restrict_to_ray gave non-finite coefficients");
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
  state.SetLabel(std::to_string(tape.size()) + " instr, Jet<double," +
                 std::to_string(jet_size_for_degree(tape.degree())) + ">");
}

/// The gyroid of surfaces/gyroid.toml (k = 2), for the batched evaluator only: trigonometric,
/// so its lanes call libm one by one (bench/surfaces.h stays as it is, since every figure uses it).
const Surface& gyroid() {
  static const Surface s{"gyroid",
                         "sin(k*x)*cos(k*y) + sin(k*y)*cos(k*z) + sin(k*z)*cos(k*x) - level",
                         {{"k", 2.0}, {"level", 0.0}},
                         Bounds::box(glm::dvec3(-3.14159), glm::dvec3(3.14159))};
  return s;
}

/// The same points as eval_type, N at a time through eval_batch.
template <class T, int N>
void eval_batched(benchmark::State& state, const Surface& s, expr::BatchIsa isa) {
  const expr::Tape tape = compile_surface(s);
  const std::vector<glm::dvec3> points = points_in(s.bounds, point_count, 1);
  std::vector<T> x, y, z, out(points.size());
  for (const glm::dvec3& p : points) {
    x.push_back(static_cast<T>(p.x));
    y.push_back(static_cast<T>(p.y));
    z.push_back(static_cast<T>(p.z));
  }
  for (auto _ : state) {
    for (size_t i = 0; i + N <= points.size(); i += N)
      expr::eval_batch<T, N>(isa, tape.program(), &x[i], &y[i], &z[i], &out[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
  state.SetLabel(std::to_string(tape.size()) + " instr");
}

/// Scalar float/double on the gyroid, for the comparison with its batched figures.
template <class T>
void eval_scalar_surface(benchmark::State& state, const Surface& s) {
  const expr::Tape tape = compile_surface(s);
  const std::vector<glm::dvec3> points = points_in(s.bounds, point_count, 1);
  for (auto _ : state) {
    for (const glm::dvec3& p : points) {
      T r = tape.eval<T>(static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z));
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
  state.SetLabel(std::to_string(tape.size()) + " instr");
}

void register_batched() {
  std::vector<const Surface*> list;
  for (const Surface& s : surfaces()) list.push_back(&s);
  list.push_back(&gyroid());
  using BatchRunner = std::function<void(benchmark::State&, const Surface&, expr::BatchIsa)>;
  const std::vector<std::pair<std::string, BatchRunner>> kinds = {
      {"batch4", eval_batched<double, 4>},
      {"batch8", eval_batched<double, 8>},
      {"batch16", eval_batched<double, 16>},
      {"batch64", eval_batched<double, 64>},
  };
  const std::vector<std::pair<std::string, BatchRunner>> float_kinds = {
      {"batch8", eval_batched<float, 8>},
      {"batch16", eval_batched<float, 16>},
  };
  const std::vector<expr::BatchIsa> isas = expr::batch_isas();  // every Highway target this CPU runs
  for (const Surface* s : list) {
    for (expr::BatchIsa isa : isas) {
      for (const auto& [kind, run] : kinds)
        benchmark::RegisterBenchmark(
            ("eval/" + kind + "_" + to_string(isa) + "/double/" + s->name).c_str(),
            [run = run, s, isa](benchmark::State& state) { run(state, *s, isa); });
      for (const auto& [kind, run] : float_kinds)
        benchmark::RegisterBenchmark(
            ("eval/" + kind + "_" + to_string(isa) + "/float/" + s->name).c_str(),
            [run = run, s, isa](benchmark::State& state) { run(state, *s, isa); });
    }
  }
  benchmark::RegisterBenchmark("eval/double/gyroid", [](benchmark::State& state) {
    eval_scalar_surface<double>(state, gyroid());
  });
  benchmark::RegisterBenchmark("eval/float/gyroid", [](benchmark::State& state) {
    eval_scalar_surface<float>(state, gyroid());
  });
}

using Runner = std::function<void(benchmark::State&, size_t)>;

void register_all() {
  const std::vector<std::pair<const char*, Runner>> types = {
      {"float", eval_type<float>},
      {"double", eval_type<double>},
      {"dual1", eval_type<Dual<double, 1>>},
      {"dual3", eval_type<Dual<double, 3>>},
      {"interval", eval_type<Interval<double>>},
      {"interval_dual", eval_type<IntervalDual<double>>},
  };
  for (const auto& [type, run] : types)
    for (size_t i = 0; i < surfaces().size(); ++i)
      benchmark::RegisterBenchmark(
          (std::string("eval/") + type + "/" + surfaces()[i].name).c_str(),
          [run = run, i](benchmark::State& state) { run(state, i); });
  for (size_t i = 0; i < surfaces().size(); ++i) {
    const expr::Tape tape = compile_surface(surfaces()[i]);
    if (jet_size_for_degree(tape.degree()) == 0) continue;  // not a polynomial: no restriction
    benchmark::RegisterBenchmark((std::string("eval/jet/") + surfaces()[i].name).c_str(),
                                 [i](benchmark::State& state) { eval_jet(state, i); });
  }
  register_batched();
}

}  // namespace
}  // namespace zs::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // After Initialize, so --help needs no compiled surfaces; before Run, so filters see them all.
  zs::bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
