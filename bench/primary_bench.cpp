// zs_bench_primary: the issue-8 figures — whole renders of catalogue surfaces at 1024², 1 sample,
// sturm, shading and shadow rays included, with and without the camera rays' coherent
// restriction (render/coherent_camera), on 1 and 2 threads. Names:
// primary/<surface>/<coherent|jet>/threads:<n>. Mrays_s counts primary + shadow rays per second
// of the pixel loop; setup_ms is the Embree build plus the coherent restriction's precomputation.
#include <benchmark/benchmark.h>

#include <string>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs::bench {
namespace {

std::string scene_of(const std::string& surface) {
  return "[render]\nwidth = 1024\nheight = 1024\nsamples = 1\nstrategy = \"sturm\"\n"
         "[[light]]\nposition = [6, 8, 7]\n[[object]]\nsurface = \"" + surface + "\"\n";
}

void primary(benchmark::State& state, const std::string& surface, bool coherent) {
  const Scene scene = build_scene(parse_scene_text(scene_of(surface), "bench:" + surface + ".toml"));
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.coherent = coherent;
  double rays = 0, seconds = 0, setup = 0;
  for (auto _ : state) {
    RenderResult result = render(scene, options);
    benchmark::DoNotOptimize(result.film);
    const RenderStats& st = result.stats;
    rays += static_cast<double>(st.primary_rays + st.shadow_rays + st.reflection_rays);
    seconds += st.seconds;
    setup += st.setup_seconds;
  }
  state.counters["Mrays_s"] = benchmark::Counter(seconds > 0 ? rays / seconds * 1e-6 : 0);
  state.counters["setup_ms"] = benchmark::Counter(1e3 * setup / static_cast<double>(state.iterations()));
}

#define ZS_PRIMARY(SURFACE)                                                               \
  BENCHMARK_CAPTURE(primary, SURFACE##_coherent, std::string(#SURFACE), true)             \
      ->Name("primary/" #SURFACE "/coherent")->ArgName("threads")->Arg(1)->Arg(2)          \
      ->UseRealTime()->Unit(benchmark::kMillisecond);                                     \
  BENCHMARK_CAPTURE(primary, SURFACE##_jet, std::string(#SURFACE), false)                 \
      ->Name("primary/" #SURFACE "/jet")->ArgName("threads")->Arg(1)->Arg(2)               \
      ->UseRealTime()->Unit(benchmark::kMillisecond);
ZS_PRIMARY(kummer)
ZS_PRIMARY(barth_sextic)
ZS_PRIMARY(chmutov_octic)
#undef ZS_PRIMARY

}  // namespace
}  // namespace zs::bench
