// `zeroset batch`: render every scene of a directory or manifest (or one shard of them), compare
// each with its reference image, optionally update the references, and write results.json,
// report.html and JUnit XML (issue 7).
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "app/batch.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"
#include "core/temp_files.h"
#include "image/compare.h"
#include "image/image_backend.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

namespace fs = std::filesystem;
using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point start) {
  return std::chrono::duration<double>(clock::now() - start).count();
}

/// What renders where: the output directory and the references.
struct BatchPlaces {
  fs::path output;
  fs::path references;
};

std::string percent_text(long n, long of) {
  return fmt::format("{:.3g} %", of > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(of) : 0.0);
}

/// Why a comparison failed, in the words of the thresholds it broke.
std::string failure_message(const CompareResult& c, const CompareThresholds& t) {
  std::string why;
  if (c.max_error > t.hard_fail)
    why = fmt::format("max error {:.6g} is above hardfail {:.6g}", c.max_error, t.hard_fail);
  else
    why = fmt::format("{} of {} pixels ({}) differ by more than fail {:.6g}, {} % allowed",
                      c.failing_pixels, c.pixels, percent_text(c.failing_pixels, c.pixels), t.fail,
                      t.fail_percent);
  return why + fmt::format("; max error {:.6g}, mean error {:.6g}", c.max_error, c.mean_error);
}

std::string warning_message(const CompareResult& c, const CompareThresholds& t) {
  if (c.max_error > t.hard_warn)
    return fmt::format("max error {:.6g} is above hardwarn {:.6g}", c.max_error, t.hard_warn);
  return fmt::format("{} pixels ({}) differ by more than warn {:.6g}, {} % allowed",
                     c.warning_pixels, percent_text(c.warning_pixels, c.pixels), t.warn,
                     t.warn_percent);
}

/// Renders one scene and compares it with its reference. Never throws for the scene's own
/// faults: they become an error outcome with the message.
BatchOutcome run_scene(const BatchScene& scene, const BatchPlaces& places, int threads,
                       const Tuning& tuning) {
  BatchOutcome o;
  o.name = scene.name;
  o.file = scene.file;
  o.index = scene.index;
  o.thresholds = scene.thresholds;
  const std::string png = scene.name + ".png";
  const auto start = clock::now();
  try {
    std::vector<std::string> warnings;  // a .jsurf's warnings do not fail a batch
    SceneDesc desc = read_any_scene_file(scene.file, warnings);
    SceneOverrides overrides = scene.overrides;
    apply_tuning(tuning, overrides);
    const Scene built = build_scene(std::move(desc), overrides);
    // The result is a PNG: no depth, normal or work planes to fill.
    RenderOptions options{.threads = threads, .planes = FilmPlanes::colour_only()};
    apply_tuning(tuning, options);
    const RenderResult rendered = render(built, options);
    o.render_seconds = seconds_since(start);
    o.width = rendered.film.width();
    o.height = rendered.film.height();
    o.result_image = "images/result/" + png;
    const fs::path result = places.output / o.result_image;
    write_image(result.string(), rendered.film);

    const fs::path reference = places.references / png;
    if (!fs::exists(reference)) {
      o.status = BatchStatus::missing_reference;
      o.message = fmt::format("no reference image {}", reference.string());
      return o;
    }
    o.reference_image = "images/reference/" + png;
    write_file_atomically((places.output / o.reference_image).string(),
                          read_file(reference.string(), kMaxImageFileBytes));
    o.compare = compare_images(result.string(), reference.string(), scene.thresholds, threads);
    if (!o.compare.size_matches) {
      const LoadedImage ref = read_image_values(reference.string());
      o.status = BatchStatus::fail;
      o.message = fmt::format("the result is {}×{} but the reference {} is {}×{}", o.width,
                              o.height, reference.string(), ref.width, ref.height);
      return o;
    }
    o.difference_image = "images/difference/" + png;
    write_difference_image(result.string(), reference.string(),
                           (places.output / o.difference_image).string(), batch_difference_gain,
                           threads);
    if (!o.compare.passed) {
      o.status = BatchStatus::fail;
      o.message = failure_message(o.compare, scene.thresholds);
    } else if (o.compare.warned) {
      o.status = BatchStatus::warn;
      o.message = warning_message(o.compare, scene.thresholds);
    } else {
      o.status = BatchStatus::pass;
    }
  } catch (const Error& e) {
    o.status = BatchStatus::error;
    o.message = e.report();
  } catch (const std::exception& e) {
    o.status = BatchStatus::error;
    o.message = std::string("error: ") + e.what();
  }
  if (o.render_seconds == 0) o.render_seconds = seconds_since(start);
  return o;
}

void print_outcome(const BatchOutcome& o, size_t done, size_t total) {
  std::string numbers;
  if (o.status == BatchStatus::pass || o.status == BatchStatus::warn ||
      (o.status == BatchStatus::fail && o.compare.size_matches))
    numbers = fmt::format("  max {:.4g} mean {:.4g} failing {}", o.compare.max_error,
                          o.compare.mean_error, o.compare.failing_pixels);
  std::fprintf(stderr, "batch: [%zu/%zu] %-32s %-17s %6.2f s%s\n", done, total, o.name.c_str(),
               status_name(o.status), o.render_seconds, numbers.c_str());
  if (o.status != BatchStatus::pass && !o.message.empty())
    std::fprintf(stderr, "       %s\n", o.message.c_str());
}

/// Runs the scenes `jobs` at a time, each in a worker process of its own (app/batch_worker) on
/// threads/jobs threads, so that the batch never runs more than `threads` threads and a scene
/// that crashes fails alone. Outcomes come back in the scenes' order, and each image depends
/// only on its scene (renders are deterministic for any thread count).
std::vector<BatchOutcome> run_scenes(const std::vector<BatchScene>& scenes,
                                     const BatchPlaces& places, int jobs, int threads,
                                     const std::vector<std::string>& command) {
  std::vector<BatchOutcome> outcomes(scenes.size());
  std::atomic<size_t> next{0};
  size_t done = 0;
  std::mutex print;
  const int per_scene = std::max(1, threads / jobs);
  auto worker = [&] {
    for (size_t i; (i = next++) < scenes.size();) {
      outcomes[i] = run_scene_in_worker(scenes[i], command, places.output.string(), per_scene);
      const std::lock_guard lock(print);
      print_outcome(outcomes[i], ++done, scenes.size());
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return outcomes;
}

/// Fault injection for the tests (tests/app/batch_test.cpp): the worker hangs as a renderer
/// stuck while writing its image would, with the image's temporary open (registered as an atomic
/// write registers it, named as core/file names it). ZS_BATCH_HANG_IGNORING_TERM=1 makes it
/// ignore SIGTERM too, as a worker the batch can only SIGKILL.
[[noreturn]] void hang_for_a_test(const BatchPlaces& places) {
  const fs::path temporary =
      places.output / "images" / "result" / fmt::format(".hang.png.tmp.{}.0", getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file) std::fclose(file);
  static TempFileGuard guard(temporary.string());
  std::fprintf(stderr, "batch: worker %d hangs (ZS_BATCH_HANG_SCENE)\n", static_cast<int>(getpid()));
  if (const char* ignore = std::getenv("ZS_BATCH_HANG_IGNORING_TERM"); ignore && *ignore == '1')
    std::signal(SIGTERM, SIG_IGN);
  for (;;) pause();
}

/// The worker's side: render the scene of index `index` alone and write its outcome.
int run_worker(const BatchPlan& plan, const BatchPlaces& places, const BatchArgs& args) {
  const auto scene = std::find_if(plan.scenes.begin(), plan.scenes.end(),
                                  [&](const BatchScene& s) { return s.index == *args.worker_scene; });
  if (scene == plan.scenes.end())
    fail(SourceLoc{"--worker-scene"}, fmt::format("the batch has no scene {}", *args.worker_scene));
  // Fault injection for the tests (tests/app/batch_test.cpp): the worker of this scene dies as a
  // stack overflow would, which is what a batch must survive.
  if (const char* crash = std::getenv("ZS_BATCH_CRASH_SCENE"); crash && scene->name == crash)
    std::raise(SIGSEGV);
  if (const char* hang = std::getenv("ZS_BATCH_HANG_SCENE"); hang && scene->name == hang)
    hang_for_a_test(places);
  const int threads = std::max(1, args.worker_threads);
  // Embree's BVH builds run in the same TBB: capped to the render's share too.
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism,
                                static_cast<size_t>(threads));
  BatchRun run;
  run.scenes = {run_scene(*scene, places, threads, args.tuning)};
  write_file_atomically(args.worker_result, results_json(run));
  return 0;
}

/// --update: the result becomes the reference for each scene that failed or had none, written
/// atomically; other references are not touched. Returns the paths written.
std::vector<std::string> update_references(std::vector<BatchOutcome>& outcomes,
                                           const BatchPlaces& places) {
  std::vector<std::string> written;
  for (BatchOutcome& o : outcomes) {
    if (o.status != BatchStatus::fail && o.status != BatchStatus::missing_reference) continue;
    const fs::path reference = places.references / (o.name + ".png");
    write_file_atomically(reference.string(), read_file((places.output / o.result_image).string(), kMaxImageFileBytes));
    o.updated = true;
    written.push_back(reference.string());
  }
  return written;
}

}  // namespace

int run_batch(const BatchArgs& args) {
  // The worker compares images: OpenImageIO loads in the background (image/image_backend.h).
  if (args.worker_scene) preload_image_backend();
  const auto start = clock::now();
  BatchScene defaults;
  defaults.thresholds = default_batch_thresholds();
  CompareThresholds& t = defaults.thresholds;
  if (args.fail) t.fail = *args.fail;
  if (args.fail_percent) t.fail_percent = *args.fail_percent;
  if (args.hard_fail) t.hard_fail = *args.hard_fail;
  if (args.warn) t.warn = *args.warn;
  if (args.warn_percent) t.warn_percent = *args.warn_percent;
  if (args.hard_warn) t.hard_warn = *args.hard_warn;
  if (args.scene_timeout) {
    // CLI11's range lets NaN through.
    if (!(*args.scene_timeout >= 0 && *args.scene_timeout <= kMaxSceneTimeout))
      fail(SourceLoc{"--scene-timeout"},
           fmt::format("must be in [0, {}] seconds (0: no limit)", kMaxSceneTimeout));
    defaults.timeout = *args.scene_timeout;
  }
  const Shard shard = args.shard ? parse_shard(*args.shard) : Shard{};
  const BatchPlan plan = read_batch_plan(args.input, defaults);

  BatchPlaces places;
  places.output = args.output;
  const std::string references = args.references.value_or(plan.references);
  if (references.empty())
    fail(SourceLoc{"--references"},
         "give the references directory with --references DIR (or 'references' in a manifest)");
  places.references = references;
  if (!args.update && fs::exists(places.references) && !fs::is_directory(places.references))
    fail(SourceLoc{references}, "the references path is not a directory");
  if (args.worker_scene) return run_worker(plan, places, args);
  for (const char* sub : {"images/result", "images/reference", "images/difference"})
    fs::create_directories(places.output / sub);
  if (args.update) fs::create_directories(places.references);
  const std::string junit = args.junit.value_or((places.output / "junit.xml").string());
  check_writable((places.output / "images" / "result" / "check.png").string());

  const std::vector<BatchScene> scenes = select_shard(plan.scenes, shard);
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = args.threads.value_or(hardware);
  int jobs = std::min<int>(args.jobs, static_cast<int>(std::max<size_t>(1, scenes.size())));
  if (jobs > threads) {
    std::fprintf(stderr, "batch: --jobs %d on %d threads: running %d scenes at a time\n", args.jobs,
                 threads, threads);
    jobs = threads;
  }
  std::fprintf(stderr, "batch: %zu of %zu scenes (shard %d/%d), %d at a time on %d threads\n",
               scenes.size(), plan.scenes.size(), shard.index, shard.count, jobs, threads);

  BatchRun run;
  run.source = plan.source;
  run.references = places.references.string();
  run.total_scenes = static_cast<int>(plan.scenes.size());
  run.shards = {shard};
  run.jobs = jobs;
  run.update = args.update;
  run.scenes = run_scenes(scenes, places, jobs, threads, args.command_line);
  if (args.update) {
    const std::vector<std::string> written = update_references(run.scenes, places);
    for (const std::string& path : written) std::printf("updated %s\n", path.c_str());
    std::fprintf(stderr, "batch: updated %zu reference(s)\n", written.size());
  }
  run.seconds = seconds_since(start);
  write_batch_outputs(run, places.output.string(), junit);
  return report_batch_summary(run, places.output.string());
}

}  // namespace zs
