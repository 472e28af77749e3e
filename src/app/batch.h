// app/batch: the data of `zeroset batch` — the scenes of a batch (from a directory or a
// manifest), how each came out against its reference, and a run's whole record as results.json
// holds it, so that `zeroset batch merge` can put shard runs back together.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "image/compare.h"
#include "scene/scene.h"

namespace zs {

/// How long a scene's worker may run unless --scene-timeout or the manifest says otherwise:
/// ten minutes, far beyond any scene of tests/scenes (< 1 s) yet short enough that a hung scene
/// cannot stall a nightly run (docs/batch.md).
inline constexpr double kDefaultSceneTimeout = 600;
/// The largest time limit accepted: a week.
inline constexpr double kMaxSceneTimeout = 7 * 24 * 3600;

/// One scene of a batch, with what the manifest (or the command line) set for it.
struct BatchScene {
  std::string name;  ///< unique in the batch; the reference is `<references>/<name>.png`
  std::string file;  ///< the scene file, as a path the program can open
  int index = 0;     ///< position in the whole batch (before sharding), from 0
  SceneOverrides overrides;
  CompareThresholds thresholds;
  double timeout = kDefaultSceneTimeout;  ///< seconds its worker may run (0: no limit)
};

/// The whole batch as read, before sharding.
struct BatchPlan {
  std::string source;      ///< the directory or manifest given
  std::string references;  ///< the references directory ("" when none was given anywhere)
  std::vector<BatchScene> scenes;
};

/// The difference image shows |result − reference| times this (values as stored, clamped).
constexpr int batch_difference_gain = 16;

/// How a scene came out.
enum class BatchStatus { pass, warn, fail, missing_reference, error };

/// "pass", "warn", "fail", "missing-reference", "error".
const char* status_name(BatchStatus status);
/// The inverse of status_name; nullopt for any other text.
std::optional<BatchStatus> parse_status(const std::string& name);

/// The outcome of one scene.
struct BatchOutcome {
  std::string name;
  std::string file;
  int index = 0;
  BatchStatus status = BatchStatus::error;
  std::string message;  ///< why it failed or errored; empty when it passed
  CompareThresholds thresholds;
  CompareResult compare;  ///< meaningful for pass, warn and fail
  int width = 0, height = 0;
  double render_seconds = 0;  ///< scene build and render, not the comparison
  bool updated = false;       ///< --update wrote its reference
  /// Paths relative to the output directory ("" when not written).
  std::string result_image, reference_image, difference_image;
};

/// `--shard I/N`: this run is shard `index` of `count` (0 ≤ index < count).
struct Shard {
  int index = 0;
  int count = 1;
};

/// One batch run (or a merge of shard runs), as results.json records it.
struct BatchRun {
  std::string source;
  std::string references;
  int total_scenes = 0;              ///< in the whole batch, every shard together
  std::vector<Shard> shards;         ///< the shards this record covers, by index
  std::vector<BatchOutcome> scenes;  ///< sorted by index
  double seconds = 0;                ///< wall time (the sum over shards for a merge)
  int jobs = 1;
  bool update = false;
};

/// Counts per status.
struct BatchCounts {
  int pass = 0, warn = 0, fail = 0, missing = 0, error = 0;
  int total() const { return pass + warn + fail + missing + error; }
};
BatchCounts count_outcomes(const std::vector<BatchOutcome>& outcomes);

/// Exit codes of `zeroset batch`: 0 every scene passed (or warned); 3 some differed from or
/// lacked a reference (and --update did not write it); 4 some scene could not be read or
/// rendered. Bad command lines and manifests keep the program's 2, failures of the batch itself 1.
constexpr int batch_exit_differences = 3;
constexpr int batch_exit_errors = 4;
int batch_exit_code(const BatchRun& run);

/// The thresholds a scene gets unless the command line or its manifest says otherwise.
CompareThresholds default_batch_thresholds();

// batch_manifest.cpp

/// Every *.toml directly in `dir` (not in subdirectories), sorted by name, or the scenes a
/// manifest lists in its order; `defaults` holds the command line's thresholds and overrides,
/// which a manifest's entries refine. Throws an input zs::Error at file:line:col for a bad
/// manifest (unknown keys with "did you mean").
BatchPlan read_batch_plan(const std::string& dir_or_manifest, const BatchScene& defaults);

/// Parses "I/N" (0 ≤ I < N); throws an input zs::Error at "--shard" otherwise.
Shard parse_shard(const std::string& text);

/// The scenes of shard `shard`: those whose index ≡ shard.index (mod shard.count) — balanced
/// to within one scene and stable for the same batch.
std::vector<BatchScene> select_shard(const std::vector<BatchScene>& scenes, const Shard& shard);

// batch_results.cpp

/// results.json text of a run (stable key order; times are the only values that vary).
std::string results_json(const BatchRun& run);
/// Reads a results.json written by results_json; throws an input zs::Error naming the file.
BatchRun read_results_json(const std::string& path);
/// Writes `dir`/results.json, `dir`/report.html and `junit`, each atomically.
void write_batch_outputs(const BatchRun& run, const std::string& dir, const std::string& junit);
/// Prints the counts and where the report is; returns batch_exit_code(run).
int report_batch_summary(const BatchRun& run, const std::string& dir);

// batch_worker.cpp

/// Runs `command` (the batch's own command line, argv[0] first) again as this executable with
/// `--worker-scene INDEX --worker-result FILE --worker-threads N`, waits for it, and returns the
/// outcome it wrote; a worker that crashes, is killed or exits without one gives an error
/// outcome saying how it ended, and so does one that cannot be started. A worker still running
/// after scene.timeout seconds is stopped (SIGTERM; SIGKILL after core/child_process's grace,
/// then its temporaries are removed) and its outcome is an error that says "timed out".
BatchOutcome run_scene_in_worker(const BatchScene& scene, const std::vector<std::string>& command,
                                 const std::string& output_dir, int threads);

// batch_merge.cpp

/// The shard runs `runs` (read from the directories `names`, for messages) as one run: the same
/// batch, every shard exactly once, scenes in batch order. Throws an input zs::Error otherwise.
BatchRun merge_batch_runs(const std::vector<BatchRun>& runs, const std::vector<std::string>& names);

// batch_report.cpp, junit.cpp

/// The self-contained report.html of a run (images are linked from `images/`).
std::string batch_report_html(const BatchRun& run);
/// JUnit XML (testsuites/testsuite/testcase with failure, error and system-out) as Jenkins and
/// GitLab read it.
std::string junit_xml(const BatchRun& run);

}  // namespace zs
