// app/compare_command: `zeroset compare` — the runs measured by app/compare_run, then their
// images, heat maps, masks and the report (app/compare_report) written into the directory.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/compare_report.h"
#include "app/compare_run.h"
#include "image/heatmap.h"
#include "image/image_backend.h"
#include "image/image_io.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {

namespace fs = std::filesystem;

int run_compare(const CompareArgs& args) {
  preload_image_backend();  // OpenImageIO loads in the background (image/image_backend.h)
  check_compare_args(args);
  fs::create_directories(args.output);
  check_writable((fs::path(args.output) / "report.png").string());

  const SceneDesc desc = read_scene_file(args.scene);
  CompareOutcome outcome = measure_comparison(args, desc, /*log=*/true);
  CompareSetup& setup = outcome.setup;
  std::vector<CompareRun>& runs = outcome.runs;
  const std::vector<Film>& films = outcome.films;
  const Film& ref_film = outcome.reference;
  setup.reference_image = "reference.png";
  write_image((fs::path(args.output) / setup.reference_image).string(), ref_film);

  // Heat maps share one scale across runs, so colours compare between them.
  double evals_hi = 1, depth_lo = std::numeric_limits<double>::infinity(), depth_hi = 0;
  for (const auto& run : runs) {
    if (!run.error.empty()) continue;
    evals_hi = std::max(evals_hi, run.metrics.evals_per_pixel_p99);
    for (float e : run.metrics.depth_error)
      if (e > 0) depth_lo = std::min(depth_lo, static_cast<double>(e)), depth_hi = std::max(depth_hi, static_cast<double>(e));
  }
  if (!(depth_hi > 0)) depth_lo = 1e-12, depth_hi = 1e-11;
  depth_lo = std::max(depth_lo, depth_hi * 1e-9);
  setup.evals_scale_hi = evals_hi;
  setup.depth_error_scale_lo = depth_lo;
  setup.depth_error_scale_hi = depth_hi;

  const std::vector<std::array<float, 3>> palette = {
      {0.005f, 0.005f, 0.005f}, {0.22f, 0.22f, 0.22f}, {0.8f, 0.04f, 0.04f},
      {0.04f, 0.13f, 1.0f}, {1.0f, 0.6f, 0.03f}};
  const int w = ref_film.width(), h = ref_film.height();
  for (size_t i = 0; i < runs.size(); ++i) {
    CompareRun& run = runs[i];
    if (!run.error.empty()) continue;
    const fs::path dir(args.output);
    run.image = run.file_stem + ".png";
    run.evals_map = run.file_stem + "_evals.png";
    run.depth_error_map = run.file_stem + "_depth_error.png";
    run.mismatch_mask = run.file_stem + "_mismatch.png";
    write_image((dir / run.image).string(), films[i]);
    std::vector<float> evals(films[i].pixel_count());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) evals[static_cast<size_t>(y) * w + x] = films[i].evals(x, y);
    write_heatmap((dir / run.evals_map).string(), evals, w, h, {1, evals_hi, true}, "evals/pixel");
    write_heatmap((dir / run.depth_error_map).string(), run.metrics.depth_error, w, h,
                  {depth_lo, depth_hi, true}, "depth error");
    std::vector<int> classes(run.metrics.agreement.size());
    for (size_t k = 0; k < classes.size(); ++k) classes[k] = static_cast<int>(run.metrics.agreement[k]);
    write_mask((dir / run.mismatch_mask).string(), classes, w, h, palette);
  }
  write_compare_report(args.output, setup, runs);
  fmt::print(stderr, "compare: wrote {}/report.html (reference: {})\n", args.output, setup.reference);
  return 0;
}

}  // namespace zs
