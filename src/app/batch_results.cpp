// results.json: the machine-readable record of a batch run, written by every run and read back
// by `zeroset batch merge` (nlohmann::json both ways). JSON has no infinity: an infinite value
// (the PSNR of identical images, an unset hard threshold) is written as null and read back as +inf.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "app/batch.h"
#include "core/error.h"
#include "core/file.h"

namespace zs {
namespace {

using nlohmann::ordered_json;

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

double number_of(const ordered_json& j) {
  return j.is_null() ? std::numeric_limits<double>::infinity() : j.get<double>();
}

ordered_json thresholds_json(const CompareThresholds& t) {
  return {{"fail", number(t.fail)},         {"failpercent", number(t.fail_percent)},
          {"hardfail", number(t.hard_fail)}, {"warn", number(t.warn)},
          {"warnpercent", number(t.warn_percent)}, {"hardwarn", number(t.hard_warn)}};
}

CompareThresholds thresholds_of(const ordered_json& j) {
  CompareThresholds t;
  t.fail = number_of(j.at("fail"));
  t.fail_percent = number_of(j.at("failpercent"));
  t.hard_fail = number_of(j.at("hardfail"));
  t.warn = number_of(j.at("warn"));
  t.warn_percent = number_of(j.at("warnpercent"));
  t.hard_warn = number_of(j.at("hardwarn"));
  return t;
}

ordered_json outcome_json(const BatchOutcome& o) {
  ordered_json j = {{"name", o.name},
                    {"file", o.file},
                    {"index", o.index},
                    {"status", status_name(o.status)},
                    {"message", o.message},
                    {"width", o.width},
                    {"height", o.height},
                    {"render_seconds", o.render_seconds},
                    {"updated", o.updated},
                    {"thresholds", thresholds_json(o.thresholds)}};
  if (o.status == BatchStatus::pass || o.status == BatchStatus::warn ||
      o.status == BatchStatus::fail) {
    const CompareResult& c = o.compare;
    j["compare"] = {{"size_matches", c.size_matches},     {"max_error", c.max_error},
                    {"mean_error", c.mean_error},         {"psnr", number(c.psnr)},
                    {"failing_pixels", c.failing_pixels}, {"warning_pixels", c.warning_pixels},
                    {"pixels", c.pixels}};
  }
  j["images"] = {{"result", o.result_image},
                 {"reference", o.reference_image},
                 {"difference", o.difference_image}};
  return j;
}

BatchOutcome outcome_of(const ordered_json& j, const std::string& path) {
  BatchOutcome o;
  o.name = j.at("name").get<std::string>();
  o.file = j.at("file").get<std::string>();
  o.index = j.at("index").get<int>();
  const auto status = parse_status(j.at("status").get<std::string>());
  if (!status)
    fail(SourceLoc{path}, "scene '" + o.name + "' has an unknown status '" +
                              j.at("status").get<std::string>() + "'");
  o.status = *status;
  o.message = j.at("message").get<std::string>();
  o.width = j.at("width").get<int>();
  o.height = j.at("height").get<int>();
  o.render_seconds = j.at("render_seconds").get<double>();
  o.updated = j.at("updated").get<bool>();
  o.thresholds = thresholds_of(j.at("thresholds"));
  if (j.contains("compare")) {
    const ordered_json& c = j.at("compare");
    o.compare.size_matches = c.at("size_matches").get<bool>();
    o.compare.max_error = c.at("max_error").get<double>();
    o.compare.mean_error = c.at("mean_error").get<double>();
    o.compare.psnr = number_of(c.at("psnr"));
    o.compare.failing_pixels = c.at("failing_pixels").get<long>();
    o.compare.warning_pixels = c.at("warning_pixels").get<long>();
    o.compare.pixels = c.at("pixels").get<long>();
    o.compare.passed = o.status != BatchStatus::fail;
    o.compare.warned = o.status == BatchStatus::warn;
  }
  const ordered_json& images = j.at("images");
  o.result_image = images.at("result").get<std::string>();
  o.reference_image = images.at("reference").get<std::string>();
  o.difference_image = images.at("difference").get<std::string>();
  return o;
}

}  // namespace

std::string results_json(const BatchRun& run) {
  ordered_json shards = ordered_json::array();
  for (const Shard& s : run.shards) shards.push_back({{"index", s.index}, {"count", s.count}});
  ordered_json scenes = ordered_json::array();
  for (const BatchOutcome& o : run.scenes) scenes.push_back(outcome_json(o));
  const BatchCounts c = count_outcomes(run.scenes);
  const ordered_json j = {
      {"format", "zeroset-batch-results"},
      {"version", 1},
      {"source", run.source},
      {"references", run.references},
      {"total_scenes", run.total_scenes},
      {"shards", shards},
      {"update", run.update},
      {"jobs", run.jobs},
      {"seconds", run.seconds},
      {"counts",
       {{"pass", c.pass}, {"warn", c.warn}, {"fail", c.fail}, {"missing-reference", c.missing},
        {"error", c.error}}},
      {"scenes", scenes}};
  return j.dump(2) + "\n";
}

BatchRun read_results_json(const std::string& path) {
  const std::string text = read_file(path, std::size_t{256} << 20, "the results file");
  try {
    const ordered_json j = ordered_json::parse(text);
    if (j.value("format", "") != "zeroset-batch-results")
      fail(SourceLoc{path}, "not a zeroset batch results file (no \"format\": "
                            "\"zeroset-batch-results\")");
    if (j.at("version").get<int>() != 1)
      fail(SourceLoc{path}, "unsupported results version " + j.at("version").dump());
    BatchRun run;
    run.source = j.at("source").get<std::string>();
    run.references = j.at("references").get<std::string>();
    run.total_scenes = j.at("total_scenes").get<int>();
    for (const auto& s : j.at("shards"))
      run.shards.push_back({s.at("index").get<int>(), s.at("count").get<int>()});
    run.update = j.at("update").get<bool>();
    run.jobs = j.at("jobs").get<int>();
    run.seconds = j.at("seconds").get<double>();
    for (const auto& s : j.at("scenes")) run.scenes.push_back(outcome_of(s, path));
    return run;
  } catch (const nlohmann::json::exception& e) {
    fail(SourceLoc{path}, std::string("malformed results file: ") + e.what());
  }
}

void write_batch_outputs(const BatchRun& run, const std::string& dir, const std::string& junit) {
  const std::filesystem::path out(dir);
  write_file_atomically((out / "results.json").string(), results_json(run));
  write_file_atomically((out / "report.html").string(), batch_report_html(run));
  write_file_atomically(junit, junit_xml(run));
}

int report_batch_summary(const BatchRun& run, const std::string& dir) {
  const BatchCounts c = count_outcomes(run.scenes);
  std::fprintf(stderr,
               "batch: %d scenes: %d pass, %d warn, %d fail, %d missing reference, %d error "
               "(%.1f s) -> %s\n",
               c.total(), c.pass, c.warn, c.fail, c.missing, c.error, run.seconds,
               (std::filesystem::path(dir) / "report.html").string().c_str());
  return batch_exit_code(run);
}

}  // namespace zs
