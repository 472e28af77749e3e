// The scenes of a batch: a directory's scene files, or a manifest that lists scenes with
// per-scene overrides and thresholds; and the deterministic split into shards.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <system_error>

#include <fmt/format.h>

#include "app/batch.h"
#include "core/error.h"
#include "core/file.h"
#include "core/text.h"
#include "roots/root_finder.h"
#include "scene/toml_reader.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// A threshold: a finite number ≥ 0.
void read_threshold(TableReader& table, std::string_view key, double& value, bool percent) {
  const auto v = table.number(key);
  if (!v) return;
  if (v->value < 0 || (percent && v->value > 100))
    fail(v->loc, fmt::format("'{}' must be {}, got {}", key,
                             percent ? "a percentage in [0, 100]" : "at least 0", v->value));
  value = v->value;
}

int read_pixels(TableReader& table, std::string_view key) {
  const auto v = table.integer(key);
  if (v->value < 1 || v->value > 16384)
    fail(v->loc, fmt::format("'{}' must be in [1, 16384], got {}", key, v->value));
  return static_cast<int>(v->value);
}

/// The keys a manifest's [defaults] and each [[scene]] share: overrides and thresholds.
void read_settings(TableReader& table, BatchScene& scene) {
  if (table.get("size")) {
    if (table.get("width") || table.get("height"))
      fail(table.key_loc("size"), "give 'size' or 'width'/'height', not both");
    scene.overrides.width = scene.overrides.height = read_pixels(table, "size");
  }
  if (table.get("width")) scene.overrides.width = read_pixels(table, "width");
  if (table.get("height")) scene.overrides.height = read_pixels(table, "height");
  if (const auto samples = table.integer("samples")) {
    if (samples->value < 1 || samples->value > 1024)
      fail(samples->loc, fmt::format("'samples' must be in [1, 1024], got {}", samples->value));
    scene.overrides.samples = static_cast<int>(samples->value);
  }
  if (const auto strategy = table.string("strategy")) {
    if (!find_strategy(strategy->value))
      fail(table.doc().string_contents_loc(*table.get("strategy")),
           fmt::format("unknown strategy '{}'{}", strategy->value,
                       did_you_mean(strategy->value, strategy_names())));
    scene.overrides.strategy = strategy->value;
  }
  if (const auto precision = table.string("precision")) {
    if (precision->value != "float" && precision->value != "double")
      fail(table.doc().string_contents_loc(*table.get("precision")),
           fmt::format("'precision' must be \"float\" or \"double\", got \"{}\"{}", precision->value,
                       did_you_mean(precision->value, {"float", "double"})));
    scene.overrides.precision = precision->value;
  }
  if (const auto timeout = table.number("timeout")) {
    if (!(timeout->value >= 0 && timeout->value <= kMaxSceneTimeout))
      fail(timeout->loc, fmt::format("'timeout' must be in [0, {}] seconds (0: no limit), got {}",
                                     kMaxSceneTimeout, timeout->value));
    scene.timeout = timeout->value;
  }
  CompareThresholds& t = scene.thresholds;
  read_threshold(table, "fail", t.fail, false);
  read_threshold(table, "failpercent", t.fail_percent, true);
  read_threshold(table, "hardfail", t.hard_fail, false);
  read_threshold(table, "warn", t.warn, false);
  read_threshold(table, "warnpercent", t.warn_percent, true);
  read_threshold(table, "hardwarn", t.hard_warn, false);
}

/// A name usable as the reference's file name: not empty, no '/', not hidden, no control
/// characters.
void check_name(const std::string& name, const SourceLoc& loc) {
  const bool ok = !name.empty() && name[0] != '.' &&
                  std::none_of(name.begin(), name.end(), [](char c) {
                    return c == '/' || static_cast<unsigned char>(c) < 0x20;
                  });
  if (!ok)
    fail(loc, fmt::format("scene name '{}' cannot name a reference file: no '/', no leading '.'",
                          name));
}

BatchPlan read_directory(const fs::path& dir, const BatchScene& defaults) {
  BatchPlan plan;
  plan.source = dir.string();
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) fail(SourceLoc{dir.string()}, "no scene files (*.toml) in this directory");
  for (const fs::path& file : files) {
    BatchScene scene = defaults;
    scene.name = file.stem().string();
    check_name(scene.name, SourceLoc{file.string()});
    scene.file = file.string();
    scene.index = static_cast<int>(plan.scenes.size());
    plan.scenes.push_back(std::move(scene));
  }
  return plan;
}

BatchPlan read_manifest(const fs::path& path, const BatchScene& defaults) {
  const TomlDocument doc(read_file(path.string(), kMaxTextFileBytes, "the manifest"),
                         path.string());
  const fs::path base = path.parent_path();
  TableReader root(doc, doc.root(), "the manifest");
  BatchPlan plan;
  plan.source = path.string();
  if (const auto references = root.string("references"))
    plan.references = (base / references->value).lexically_normal().string();
  BatchScene common = defaults;
  if (const toml::table* table = root.table("defaults")) {
    TableReader reader(doc, *table, "[defaults]");
    read_settings(reader, common);
    reader.reject_unknown();
  }
  const toml::node* list = root.get("scene");
  root.reject_unknown();
  if (!list) fail(SourceLoc{path.string()}, "the manifest lists no scenes: add [[scene]] tables");
  const toml::array* scenes = list->as_array();
  if (!scenes) fail(doc.loc(*list), "'scene' must be an array of tables: write [[scene]]");
  std::map<std::string, SourceLoc> names;
  for (const toml::node& node : *scenes) {
    TableReader reader(doc, read_table(doc, node, "[[scene]]"), "[[scene]]");
    const auto file = reader.string("file");
    if (!file) fail(reader.loc(), "[[scene]] needs 'file', the scene file to render");
    BatchScene scene = common;
    scene.file = (base / file->value).lexically_normal().string();
    const auto name = reader.string("name");
    scene.name = name ? name->value : fs::path(file->value).stem().string();
    const SourceLoc name_loc = name ? name->loc : file->loc;
    check_name(scene.name, name_loc);
    if (const auto [it, inserted] = names.emplace(scene.name, name_loc); !inserted)
      fail(name_loc, fmt::format("scene name '{}' is used twice (first at {}); set 'name'",
                                 scene.name, it->second.to_string()));
    read_settings(reader, scene);
    reader.reject_unknown();
    scene.index = static_cast<int>(plan.scenes.size());
    plan.scenes.push_back(std::move(scene));
  }
  if (plan.scenes.empty()) fail(doc.loc(*list), "the manifest lists no scenes");
  return plan;
}

}  // namespace

BatchPlan read_batch_plan(const std::string& dir_or_manifest, const BatchScene& defaults) {
  const fs::path path(dir_or_manifest);
  std::error_code error;
  if (fs::is_directory(path, error)) return read_directory(path, defaults);
  if (!fs::exists(path, error))
    fail(SourceLoc{dir_or_manifest}, "no such directory or manifest");
  return read_manifest(path, defaults);
}

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard shard;
  const auto number = [&](size_t from, size_t to, int& out) {
    const auto [end, ec] = std::from_chars(text.data() + from, text.data() + to, out);
    return ec == std::errc() && end == text.data() + to && to > from;
  };
  if (slash == std::string::npos || !number(0, slash, shard.index) ||
      !number(slash + 1, text.size(), shard.count) || shard.count < 1 || shard.index < 0 ||
      shard.index >= shard.count)
    fail(SourceLoc{"--shard"},
         fmt::format("--shard must be I/N with 0 <= I < N (e.g. 0/3), got '{}'", text));
  return shard;
}

std::vector<BatchScene> select_shard(const std::vector<BatchScene>& scenes, const Shard& shard) {
  std::vector<BatchScene> out;
  for (const BatchScene& scene : scenes)
    if (scene.index % shard.count == shard.index) out.push_back(scene);
  return out;
}

CompareThresholds default_batch_thresholds() {
  CompareThresholds t;
  t.fail = 2.5 / 255;  // more than two 8-bit steps fails
  t.fail_percent = 0;
  t.warn = 0.5 / 255;  // any step warns
  t.warn_percent = 0;
  return t;
}

BatchCounts count_outcomes(const std::vector<BatchOutcome>& outcomes) {
  BatchCounts c;
  for (const BatchOutcome& o : outcomes) {
    switch (o.status) {
      case BatchStatus::pass: ++c.pass; break;
      case BatchStatus::warn: ++c.warn; break;
      case BatchStatus::fail: ++c.fail; break;
      case BatchStatus::missing_reference: ++c.missing; break;
      case BatchStatus::error: ++c.error; break;
    }
  }
  return c;
}

int batch_exit_code(const BatchRun& run) {
  bool differences = false, errors = false;
  for (const BatchOutcome& o : run.scenes) {
    if (o.status == BatchStatus::error) errors = true;
    if ((o.status == BatchStatus::fail || o.status == BatchStatus::missing_reference) && !o.updated)
      differences = true;
  }
  return errors ? batch_exit_errors : differences ? batch_exit_differences : 0;
}

const char* status_name(BatchStatus status) {
  switch (status) {
    case BatchStatus::pass: return "pass";
    case BatchStatus::warn: return "warn";
    case BatchStatus::fail: return "fail";
    case BatchStatus::missing_reference: return "missing-reference";
    case BatchStatus::error: return "error";
  }
  return "error";
}

std::optional<BatchStatus> parse_status(const std::string& name) {
  for (BatchStatus s : {BatchStatus::pass, BatchStatus::warn, BatchStatus::fail,
                        BatchStatus::missing_reference, BatchStatus::error})
    if (name == status_name(s)) return s;
  return std::nullopt;
}

}  // namespace zs
