// `zeroset stress [-o DIR]`: every case of the extremes suite (app/stress_cases) with every
// strategy in float and double against its long-double reference; writes stress.md/.json.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "app/commands.h"
#include "app/stress_report.h"
#include "core/text.h"
#include "image/image_backend.h"

namespace zs {
namespace {

/// `word` as a shell reads it back: as is when it holds only safe characters, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                            "0123456789-_./,=:+@%") == std::string::npos;
  if (safe) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ",") + item;
  return out;
}

}  // namespace

std::string stress_command_line(const StressArgs& args) {
  std::string out = "zeroset stress -o " + shell_word(args.output);
  if (!args.cases.empty()) out += " --case " + shell_word(joined(args.cases));
  if (!args.strategies.empty()) out += " --strategies " + shell_word(joined(args.strategies));
  if (args.size != StressArgs{}.size) out += fmt::format(" --size {}", args.size);
  if (args.threads) out += fmt::format(" --threads {}", *args.threads);
  if (!args.tune.empty()) out += " --tune " + shell_word(args.tune);
  return out;
}

int run_stress(const StressArgs& args) {
  preload_image_backend();  // OpenImageIO loads in the background (image/image_backend.h)
  const auto start = std::chrono::steady_clock::now();
  const std::vector<StressCase> all = stress_cases();
  std::vector<const StressCase*> cases;
  if (args.cases.empty()) {
    for (const auto& c : all) cases.push_back(&c);
  } else {
    std::vector<std::string> ids;
    for (const auto& c : all) ids.push_back(c.id);
    for (const auto& id : args.cases) {
      const StressCase* c = find_stress_case(all, id);
      if (!c) fail(SourceLoc{"--case"}, fmt::format("unknown case '{}'{}", id, did_you_mean(id, ids)));
      cases.push_back(c);
    }
  }
  std::vector<std::string> strategies = args.strategies;
  if (strategies.empty()) strategies = strategy_names();
  for (const auto& s : strategies)
    if (!find_strategy(s))
      fail(SourceLoc{"--strategies"}, fmt::format("unknown strategy '{}'{}", s, did_you_mean(s, strategy_names())));
  std::filesystem::create_directories(args.output);

  // The reference and the renders share the thread limit.
  const int threads = args.threads.value_or(0) > 0 ? *args.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));

  StressSetup setup;
  setup.command = stress_command_line(args);
  setup.size = args.size;
  setup.threads = threads;
  setup.strategies = strategies;
  setup.precisions = {"float", "double"};
  std::vector<StressRow> rows;
  for (const StressCase* c : cases) {
    StressRow row;
    row.c = c;
    row.reference = make_stress_reference(*c, args.size);
    if (c->mesh_only) {
      row.cells.push_back(run_stress_cell(*c, row.reference, args.size, "", "", threads, args.tuning));
    } else {
      for (const auto& precision : setup.precisions)
        for (const auto& s : strategies) row.cells.push_back(run_stress_cell(*c, row.reference, args.size, s, precision, threads, args.tuning));
    }
    long mismatches = 0, nonfinite = 0;
    double seconds = row.reference.seconds;
    for (auto& cell : row.cells) {
      mismatches += cell.mismatches();
      nonfinite += cell.nonfinite_pixels;
      seconds += cell.seconds;
      cell.result = {};  // the table needs the numbers only
    }
    fmt::print(stderr, "stress: {:24} {:6.1f} s  mismatches {:6}  NaN/Inf pixels {}\n", c->id, seconds, mismatches, nonfinite);
    rows.push_back(std::move(row));
  }
  setup.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_stress_report(args.output, setup, rows);
  fmt::print(stderr, "stress: wrote {0}/stress.md and {0}/stress.json ({1:.0f} s)\n", args.output, setup.seconds);
  return 0;
}

}  // namespace zs
