// app/compare_run: the reference and the runs of `zeroset compare`; see compare_run.h.
#include "app/compare_run.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include "app/reference_strategy.h"
#include "app/stress_reference.h"
#include "core/text.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace zs {
namespace {

/// `--reference long-double`: the extremes suite's independent tracer (app/stress_reference).
constexpr const char* long_double_reference = "long-double";

/// "step=0.1,0.03,0.01" → ("step", {0.1, 0.03, 0.01}).
CompareSweep parse_sweep(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    fail(SourceLoc{"--sweep"}, fmt::format("expected OPTION=V1,V2,…, got '{}'", text));
  CompareSweep sweep{text.substr(0, eq), {}};
  size_t start = eq + 1;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    try {
      size_t used = 0;
      sweep.second.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      fail(SourceLoc{"--sweep"}, fmt::format("'{}' is not a number", item));
    }
    start = comma + 1;
  }
  return sweep;
}

std::string file_stem(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return out;
}

std::string strategies_of(const Scene& scene) {
  std::string out;
  for (const auto& o : scene.objects) out += (out.empty() ? "" : "; ") + o->strategy_label();
  return out;
}

struct Rendered {
  RenderResult result;
  std::vector<double> seconds;
};

Rendered render_repeatedly(const Scene& scene, int repeat, int threads, const Tuning& tuning,
                           const std::atomic<bool>* cancel, bool coherent = true) {
  RenderOptions options{.threads = threads, .progress = false, .coherent = coherent};
  apply_tuning(tuning, options);
  options.cancel = cancel;
  Rendered r;
  for (int k = 0; k < repeat && !r.result.stats.cancelled; ++k) {
    r.result = render(scene, options);
    r.seconds.push_back(r.result.stats.seconds);
  }
  return r;
}

/// A sweep is bad input unless some strategy has its option and every value is in the option's
/// range for each strategy that has it (as a scene's options are checked): a value out of range
/// once gave a "not run" row and exit 0.
void check_sweep(const CompareSweep& sweep,
                 const std::vector<std::string>& strategies) {
  if (sweep.first.empty()) return;
  bool any = false;
  for (const std::string& name : strategies) {
    const OptionSpec* spec = find_strategy(name)->find_option(sweep.first);
    if (!spec) continue;
    any = true;
    for (const double v : sweep.second) {
      if (!(v >= spec->min && v <= spec->max))
        fail(SourceLoc{"--sweep"}, fmt::format("option '{}' of '{}' must be in [{}, {}], got {}",
                                               sweep.first, name, spec->min, spec->max, v));
      if (spec->integer && v != std::floor(v))
        fail(SourceLoc{"--sweep"}, fmt::format("option '{}' of '{}' must be a whole number, got {}",
                                               sweep.first, name, v));
    }
  }
  if (!any)
    fail(SourceLoc{"--sweep"},
         fmt::format("none of the strategies compared has an option '{}'", sweep.first));
}

double rays_of(const RenderStats& s) {
  return static_cast<double>(s.primary_rays + s.shadow_rays + s.reflection_rays);
}

}  // namespace

CompareSweep check_compare_args(const CompareArgs& args) {
  if (args.strategies.empty()) fail(SourceLoc{"--strategies"}, "name at least one strategy");
  for (const auto& s : args.strategies)
    if (!find_strategy(s))
      fail(SourceLoc{"--strategies"},
           fmt::format("unknown strategy '{}'{}", s, did_you_mean(s, strategy_names())));
  const CompareSweep sweep = args.sweep.empty() ? CompareSweep{} : parse_sweep(args.sweep);
  check_sweep(sweep, args.strategies);
  return sweep;
}

CompareOutcome measure_comparison(const CompareArgs& args, const SceneDesc& desc, bool log,
                                  const std::atomic<bool>* cancel) {
  const CompareSweep sweep = check_compare_args(args);
  const auto cancelled = [cancel] { return cancel && cancel->load(); };
  SceneOverrides base;
  base.width = args.width;
  base.height = args.height;
  // One sample per pixel unless asked: the comparison is of root finders, pixel by pixel.
  base.samples = args.samples.value_or(1);
  base.precision = args.precision;
  apply_tuning(args.tuning, base);

  // The reference: a strategy's render, or the extremes suite's long-double tracer.
  CompareSetup setup;
  Film ref_film;
  std::vector<bool> tangent;
  if (args.reference == long_double_reference) {
    const Scene reference_scene = build_scene(desc, base);
    if (!reference_scene.meshes.empty() || !reference_scene.volumes.empty())
      fail(SourceLoc{args.scene}, "--reference long-double traces implicit objects only; this scene has meshes or volumes");
    ReferenceRender reference = reference_render(reference_scene);
    tangent = tangent_pixels(reference.film, reference.view_cosines);
    ref_film = std::move(reference.film);
    // Its image shows the reference's normals (it does not shade).
    for (int y = 0; y < ref_film.height(); ++y)
      for (int x = 0; x < ref_film.width(); ++x)
        if (std::isfinite(ref_film.depth(x, y))) {
          const auto& n = ref_film.normal(x, y);
          ref_film.rgba(x, y) = {0.5f + 0.5f * n[0], 0.5f + 0.5f * n[1], 0.5f + 0.5f * n[2], 1.0f};
        }
    setup.threads = args.threads.value_or(tbb::this_task_arena::max_concurrency());
    setup.reference = "long-double";
    setup.reference_method = fmt::format(
        "the extremes suite's tracer, independent of the renderer's rays, Embree and root finders: "
        "{} long-double samples per ray, dips searched for root pairs, bisection to the last bit "
        "(its image shows normals, so PSNR against it means nothing)",
        reference_samples);
  } else {
    SceneOverrides reference_overrides = base;
    reference_overrides.strategy = args.reference.empty() ? default_reference(desc) : args.reference;
    const Scene reference_scene = build_scene(desc, reference_overrides);
    // The reference restricts every ray by its own Jet evaluation: camera rays' coherent
    // restriction is one of the things a comparison measures.
    Rendered reference =
        render_repeatedly(reference_scene, 1, args.threads.value_or(0), args.tuning, cancel,
                          /*coherent=*/false);
    tangent = tangent_pixels(reference.result.film, view_cosines(reference_scene, reference.result.film));
    ref_film = std::move(reference.result.film);
    setup.threads = reference.result.stats.threads;
    setup.reference = strategies_of(reference_scene);
  }

  setup.scene = args.scene;
  setup.width = ref_film.width();
  setup.height = ref_film.height();
  setup.samples = *base.samples;
  setup.repeat = args.repeat;

  std::vector<CompareRun> runs;
  std::vector<Film> films;
  for (const std::string& strategy : args.strategies) {
    if (cancelled()) break;
    const StrategyInfo* info = find_strategy(strategy);
    std::vector<std::optional<double>> values{std::nullopt};
    if (!sweep.first.empty() && info->find_option(sweep.first))
      values.assign(sweep.second.begin(), sweep.second.end());
    for (const auto& value : values) {
      if (cancelled()) break;
      CompareRun run;
      run.label = value ? fmt::format("{} {}={}", strategy, sweep.first, *value) : strategy;
      run.file_stem = file_stem(run.label);
      SceneOverrides overrides = base;
      overrides.strategy = strategy;
      if (value) overrides.strategy_options[sweep.first] = *value;
      try {
        const Scene scene = build_scene(desc, overrides);
        run.strategy = strategies_of(scene);
        Rendered r = render_repeatedly(scene, args.repeat, args.threads.value_or(0), args.tuning, cancel);
        if (r.result.stats.cancelled) break;  // an incomplete film measures nothing
        run.seconds = r.seconds;
        std::vector<double> sorted = r.seconds;
        std::sort(sorted.begin(), sorted.end());
        run.median_seconds = sorted[sorted.size() / 2];
        run.min_seconds = sorted.front();
        run.max_seconds = sorted.back();
        run.rays = rays_of(r.result.stats);
        run.evaluations = static_cast<double>(r.result.stats.eval.evals + r.result.stats.eval.gradient_evals);
        run.metrics = compare_films(ref_film, r.result.film, tangent);
        films.push_back(std::move(r.result.film));
      } catch (const Error& e) {
        run.error = e.message();
        films.emplace_back();
      }
      if (log)
        fmt::print(stderr, "compare: {}: {}\n", run.label,
                   run.error.empty() ? fmt::format("{:.1f} ms", run.median_seconds * 1e3) : run.error);
      runs.push_back(std::move(run));
    }
  }

  return {std::move(setup), std::move(ref_film), std::move(runs), std::move(films)};
}

}  // namespace zs
