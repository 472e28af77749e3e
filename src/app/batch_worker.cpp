// app/batch_worker: each scene of a batch rendered in a process of its own — this executable
// again, with the batch's own command line and --worker-scene — so that a scene that crashes
// the renderer (a stack overflow, an abort in a library) fails alone and the batch goes on.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "app/batch.h"
#include "core/error.h"
#include "core/temp_files.h"

extern char** environ;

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

}  // namespace

BatchOutcome run_scene_in_worker(const BatchScene& scene, const std::vector<std::string>& command,
                                 const std::string& output_dir, int threads) {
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
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error(SourceLoc{"/proc/self/exe"}, "cannot find the executable to run a worker: " +
                                                       ec.message(), ErrorKind::runtime);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0)
    throw Error(SourceLoc{self.string()},
                fmt::format("cannot start a worker process: {}", std::strerror(spawned)),
                ErrorKind::runtime);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  BatchOutcome outcome = failed;
  try {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(result)) {
      BatchRun run = read_results_json(result);
      if (run.scenes.size() == 1) outcome = std::move(run.scenes.front());
      else outcome.message = "the scene's worker process wrote no outcome";
    } else {
      outcome.message = death_message(status);
    }
  } catch (const Error& e) {
    outcome.message = "the scene's worker process wrote an unreadable outcome: " + e.report();
  }
  fs::remove(result, ec);
  return outcome;
}

}  // namespace zs
