// app/batch_worker: each scene of a batch rendered in a process of its own — this executable
// again, with the batch's own command line and --worker-scene — so that a scene that crashes
// the renderer (a stack overflow, an abort in a library) fails alone and the batch goes on; one
// that runs past the scene's time limit is stopped (SIGTERM, then SIGKILL) and fails alone too.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "app/batch.h"
#include "core/child_process.h"
#include "core/error.h"
#include "core/temp_files.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// Why a worker that wrote no outcome ended, in words.
std::string death_message(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return fmt::format("the scene's worker process died of signal {} ({}){}", sig,
                       strsignal(sig), WCOREDUMP(status) ? ", core dumped" : "");
  }
  if (WIFEXITED(status))
    return fmt::format("the scene's worker process exited with code {} and no outcome",
                       WEXITSTATUS(status));
  return "the scene's worker process ended abnormally";
}

/// Removes the temporaries of an atomic write (core/file: `.NAME.tmp.PID.N`) that process `pid`
/// left in the places a worker writes: the output directory and its images/ subdirectories.
void remove_temporaries_of(pid_t pid, const std::string& output_dir) {
  const std::string mark = fmt::format(".tmp.{}.", pid);
  const fs::path out(output_dir);
  for (const fs::path& dir : {out, out / "images" / "result", out / "images" / "reference",
                              out / "images" / "difference"}) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.size() > 1 && name[0] == '.' && name.find(mark) != std::string::npos)
        fs::remove(entry.path(), ec);
    }
  }
}

}  // namespace

BatchOutcome run_scene_in_worker(const BatchScene& scene, const std::vector<std::string>& command,
                                 const std::string& output_dir, int threads) {
  const double timeout = scene.timeout;
  BatchOutcome failed;
  failed.name = scene.name;
  failed.file = scene.file;
  failed.index = scene.index;
  failed.thresholds = scene.thresholds;
  failed.status = BatchStatus::error;

  const std::string result =
      (fs::path(output_dir) / fmt::format(".worker.{}.{}.json", getpid(), scene.index)).string();
  const TempFileGuard guard(result);  // a Ctrl-C of the batch leaves no worker file behind
  std::vector<std::string> words = command;
  words.insert(words.end(), {"--worker-scene", std::to_string(scene.index), "--worker-result",
                             result, "--worker-threads", std::to_string(threads)});

  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) {
    failed.message = "cannot find the executable to run a worker: " + ec.message();
    return failed;
  }
  const auto start = std::chrono::steady_clock::now();
  std::optional<ChildProcess> worker;
  try {
    worker.emplace(self.string(), words);
  } catch (const Error& e) {
    failed.message = "cannot start a worker process: " + e.report();
    return failed;
  }
  std::optional<int> status = worker->wait_for(timeout);
  BatchOutcome outcome = failed;
  if (!status) {
    worker->terminate();
    outcome.render_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.message = fmt::format(
        "timed out: the scene's worker process ran longer than the scene timeout of {} s "
        "(--scene-timeout, or 'timeout' in a manifest) and was {}",
        timeout, worker->killed() ? "killed (SIGKILL)" : "stopped (SIGTERM)");
    // A worker that had to be SIGKILLed could not remove its own temporaries.
    if (worker->killed()) remove_temporaries_of(worker->pid(), output_dir);
    fs::remove(result, ec);
    return outcome;
  }
  try {
    if (WIFEXITED(*status) && WEXITSTATUS(*status) == 0 && fs::exists(result)) {
      BatchRun run = read_results_json(result);
      if (run.scenes.size() == 1) outcome = std::move(run.scenes.front());
      else outcome.message = "the scene's worker process wrote no outcome";
    } else {
      outcome.message = death_message(*status);
    }
  } catch (const Error& e) {
    outcome.message = "the scene's worker process wrote an unreadable outcome: " + e.report();
  }
  fs::remove(result, ec);
  return outcome;
}

}  // namespace zs
