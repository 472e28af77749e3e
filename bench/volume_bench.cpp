// zs_bench_volume: ray marching through volumes (render/volume), one ray per pixel of a 128×128
// view through the volume's centre: the field exp(−k·|f|) around Kummer's quartic (an
// expression, emission and lit) and a 64³ voxel grid of the same field (trilinear), at the
// step as written and at half and a quarter of it. Names: volume/<field>/<shading>/step_div:<n>.
//
// Counters: Msamples_s = density samples per second, in millions; samples_per_ray. Time per
// iteration is all 16384 rays on the calling thread.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include <glm/geometric.hpp>

#include "render/volume.h"
#include "scene/scene.h"

namespace zs::bench {
namespace {

constexpr const char* kummer_field =
    "exp(-2.5*abs((x^2 + y^2 + z^2 - 1.14^2)^2 - (3*1.14^2 - 1)/(3 - 1.14^2)"
    " * (1 - z - sqrt(2)*x) * (1 - z + sqrt(2)*x) * (1 + z + sqrt(2)*y) * (1 + z - sqrt(2)*y)))";

TransferFunction transfer() {
  return TransferFunction({{0.1, {0.1, 0.3, 1.0}, 0},
                           {0.5, {0.2, 0.5, 1.2}, 0.8},
                           {0.85, {1.2, 0.55, 0.15}, 2.5},
                           {1.0, {1.3, 0.95, 0.5}, 9}});
}

std::shared_ptr<const VoxelGrid> sampled_grid(const expr::Tape& f) {
  auto grid = std::make_shared<VoxelGrid>();
  grid->nx = grid->ny = grid->nz = 64;
  const double cell = 3.4 / 64;
  for (int k = 0; k < 64; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const glm::dvec3 p = -1.7 + cell * (glm::dvec3(i, j, k) + 0.5);
        grid->values.push_back(static_cast<float>(f.eval(p.x, p.y, p.z)));
      }
  return grid;
}

void march(benchmark::State& state, bool grid, bool lit) {
  const double step = 0.008 / static_cast<double>(state.range(0));
  const expr::Tape f = expr::compile(kummer_field, SourceLoc{"bench"});
  std::vector<Volume> volumes;
  if (grid)
    volumes.emplace_back("grid", sampled_grid(f), Bounds::box(glm::dvec3(-1.7), glm::dvec3(1.7)),
                         transfer(), step, glm::dmat4(1.0));
  else
    volumes.emplace_back("expression", f, Bounds::sphere(1.7), transfer(), step, glm::dmat4(1.0));
  volumes.back().lit = lit;
  const std::vector<Light> lights = {{false, {4, 8, 7}, {0, -1, 0}, glm::dvec3(0.95)}};
  const VolumeSet set(volumes, lights);
  const glm::dvec3 eye(0, 0, 6);
  VolumeStats stats;
  for (auto _ : state) {
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) {
        const glm::dvec3 d = glm::normalize(glm::dvec3((x + 0.5) / 64 - 1, 1 - (y + 0.5) / 64, -3.4));
        benchmark::DoNotOptimize(set.march(eye, d, 0, INFINITY, stats));
      }
  }
  state.counters["Msamples_s"] =
      benchmark::Counter(static_cast<double>(stats.samples) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["samples_per_ray"] =
      static_cast<double>(stats.samples) / static_cast<double>(std::max<uint64_t>(stats.rays, 1));
}

void expression_emission(benchmark::State& s) { march(s, false, false); }
void expression_lit(benchmark::State& s) { march(s, false, true); }
void grid_emission(benchmark::State& s) { march(s, true, false); }
void grid_lit(benchmark::State& s) { march(s, true, true); }

BENCHMARK(expression_emission)->Name("volume/expression/emission")->ArgName("step_div")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(expression_lit)->Name("volume/expression/lit")->ArgName("step_div")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(grid_emission)->Name("volume/grid/emission")->ArgName("step_div")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(grid_lit)->Name("volume/grid/lit")->ArgName("step_div")->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zs::bench
