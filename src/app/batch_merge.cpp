// `zeroset batch merge OUT1 OUT2 … -o OUT`: the shard runs of one batch put back together into
// one results.json, one report.html and one JUnit file, as if the batch had run unsharded. The
// shards must belong to the same batch and together cover every shard exactly once.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "app/batch.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// Copies an image a shard's outcome names into the merged output, atomically.
void copy_image(const fs::path& from_dir, const fs::path& to_dir, const std::string& image) {
  if (image.empty()) return;
  const fs::path target = to_dir / image;
  fs::create_directories(target.parent_path());
  write_file_atomically(target.string(), read_file((from_dir / image).string(), kMaxImageFileBytes));
}

}  // namespace

BatchRun merge_batch_runs(const std::vector<BatchRun>& runs, const std::vector<std::string>& names) {
  if (runs.empty()) fail(SourceLoc{"batch merge"}, "give the output directories of the shards");
  BatchRun merged;
  merged.source = runs[0].source;
  merged.references = runs[0].references;
  merged.total_scenes = runs[0].total_scenes;
  merged.jobs = runs[0].jobs;
  std::map<int, std::string> shard_owner;  // shard index → the input that has it
  std::map<int, std::string> scene_owner;
  int shard_count = 0;
  for (size_t r = 0; r < runs.size(); ++r) {
    const BatchRun& run = runs[r];
    const SourceLoc here{names[r]};
    if (run.source != merged.source || run.total_scenes != merged.total_scenes)
      fail(here, fmt::format("is a run of '{}' ({} scenes), not of '{}' ({} scenes) like {}",
                             run.source, run.total_scenes, merged.source, merged.total_scenes,
                             names[0]));
    for (const Shard& s : run.shards) {
      if (shard_count == 0) shard_count = s.count;
      if (s.count != shard_count)
        fail(here, fmt::format("holds shard {}/{}, but {} was split into {} shards", s.index,
                               s.count, names[0], shard_count));
      if (const auto [it, inserted] = shard_owner.emplace(s.index, names[r]); !inserted)
        fail(here, fmt::format("shard {}/{} is also in {}", s.index, s.count, it->second));
    }
    for (const BatchOutcome& o : run.scenes) {
      if (const auto [it, inserted] = scene_owner.emplace(o.index, names[r]); !inserted)
        fail(here, fmt::format("scene '{}' is also in {}", o.name, it->second));
      merged.scenes.push_back(o);
    }
    merged.seconds += run.seconds;
    merged.update = merged.update || run.update;
  }
  for (int i = 0; i < shard_count; ++i)
    if (!shard_owner.count(i))
      fail(SourceLoc{"batch merge"},
           fmt::format("shard {}/{} is missing: give the output directory of every shard", i,
                       shard_count));
  for (int i = 0; i < shard_count; ++i) merged.shards.push_back({i, shard_count});
  std::sort(merged.scenes.begin(), merged.scenes.end(),
            [](const BatchOutcome& a, const BatchOutcome& b) { return a.index < b.index; });
  if (static_cast<int>(merged.scenes.size()) != merged.total_scenes)
    fail(SourceLoc{"batch merge"}, fmt::format("the shards hold {} scenes, the batch has {}",
                                               merged.scenes.size(), merged.total_scenes));
  return merged;
}

int run_batch_merge(const BatchMergeArgs& args) {
  std::vector<BatchRun> runs;
  for (const std::string& input : args.inputs) {
    const fs::path results = fs::path(input) / "results.json";
    if (!fs::exists(results))
      fail(SourceLoc{input}, "no results.json here: not the output directory of a batch run");
    runs.push_back(read_results_json(results.string()));
  }
  const BatchRun merged = merge_batch_runs(runs, args.inputs);
  const fs::path out(args.output);
  fs::create_directories(out);
  for (size_t r = 0; r < runs.size(); ++r)
    for (const BatchOutcome& o : runs[r].scenes)
      for (const std::string* image : {&o.result_image, &o.reference_image, &o.difference_image})
        copy_image(args.inputs[r], out, *image);
  const std::string junit = args.junit.value_or((out / "junit.xml").string());
  write_batch_outputs(merged, out.string(), junit);
  return report_batch_summary(merged, out.string());
}

}  // namespace zs
