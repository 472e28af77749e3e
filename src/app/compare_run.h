// app/compare_run: what `zeroset compare` measures before it writes a file — the reference
// render and each strategy's runs against it — shared by the compare command (which then
// writes images and the report) and the Python module's compare() (src/python/).
#pragma once

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/compare_report.h"
#include "image/film.h"
#include "scene/scene_desc.h"

namespace zs {

/// The reference, the runs and their films, as the report describes them.
struct CompareOutcome {
  CompareSetup setup;  ///< reference_image left empty: only the command writes images
  Film reference;      ///< the long-double reference shows its normals as colour
  std::vector<CompareRun> runs;
  std::vector<Film> films;  ///< per run, an empty film where the run could not be made
};

/// "step=0.1,0.03" → ("step", {0.1, 0.03}); an empty text gives an empty sweep.
using CompareSweep = std::pair<std::string, std::vector<double>>;

/// Checks the strategies and the sweep of `args` (input errors at --strategies, --sweep) and
/// returns the parsed sweep.
CompareSweep check_compare_args(const CompareArgs& args);

/// Renders the reference and every run of `args` over `desc` (check_compare_args first). `log`:
/// a line per run on stderr. `cancel` (may be null) stops between renders and inside them; the
/// outcome then holds the runs finished so far.
CompareOutcome measure_comparison(const CompareArgs& args, const SceneDesc& desc, bool log,
                                  const std::atomic<bool>* cancel = nullptr);

}  // namespace zs
