// `zeroset batch` and the processes it starts: a scene whose worker runs past its time limit is
// stopped (SIGTERM, or SIGKILL when it ignores that) and fails as timed out while the others
// pass; SIGTERM or SIGINT to the batch itself ends every worker, leaves no temporary file and
// ends the batch by that signal. The hang is fault injection (ZS_BATCH_HANG_SCENE: the worker
// stops with its image's temporary open and says so on stderr, so each test knows it got there).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "batch_fixture.h"

namespace zs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Batch;
using test::CommandResult;
using test::results;
using test::scene;
using test::slurp;
using clock = std::chrono::steady_clock;

/// Every file or directory under `dir` whose name starts with '.': the temporaries of atomic
/// writes (.NAME.tmp.PID.N), the hang's temporary and the batch's .worker.*.json files.
std::vector<fs::path> hidden_files(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().rfind('.', 0) == 0) found.push_back(entry.path());
  return found;
}

/// The pids of the running processes whose command line names `out` as a worker result's
/// directory: the workers of the batch writing to `out`, whoever their parent is now.
std::vector<pid_t> workers_writing_to(const fs::path& out) {
  std::vector<pid_t> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = slurp(entry.path() / "cmdline");
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    std::string state = slurp(entry.path() / "stat");
    const auto paren = state.rfind(')');
    const bool zombie = paren != std::string::npos && state.size() > paren + 2 && state[paren + 2] == 'Z';
    if (!zombie && cmdline.find("--worker-result " + (out / ".worker.").string()) != std::string::npos)
      pids.push_back(std::stoi(name));
  }
  return pids;
}

/// Kills what a failed test left running, so that a hung worker does not outlive the test.
void kill_all(const std::vector<pid_t>& pids) {
  for (pid_t pid : pids) kill(pid, SIGKILL);
}

/// A manifest of the committed scenes `tiny` (limited to `timeout` seconds) and
/// `cat_sphere_closed_form` (the default limit), with their references.
fs::path two_scene_manifest(const fs::path& dir, double timeout) {
  const fs::path manifest = dir / "manifest.toml";
  std::ofstream(manifest) << "references = \"" << (dir / "references").string() << "\"\n"
                          << "[[scene]]\nfile = \"scenes/tiny.toml\"\ntimeout = " << timeout
                          << "\n[[scene]]\nfile = \"scenes/cat_sphere_closed_form.toml\"\n";
  return manifest;
}

class BatchSignals : public Batch {
 protected:
  fs::path manifest(double timeout) {
    if (!fs::exists(dir_ / "scenes")) {
      scenes({"tiny", "cat_sphere_closed_form"});
      references({"tiny", "cat_sphere_closed_form"});
    }
    return two_scene_manifest(dir_, timeout);
  }
};

// The hanging scene's worker is stopped at its limit (3 s from its start: long enough, even on a
// loaded machine, to reach the hang, which its own stderr line proves) and the batch goes on.
TEST_F(BatchSignals, AWorkerPastTheSceneTimeoutIsStoppedAndTheSceneFailsAsTimedOut) {
  const fs::path out = dir_ / "out";
  const auto start = clock::now();
  // timeout(1) only bounds a batch that would wait for ever (the defect this guards against).
  const CommandResult r = test::run_shell(
      "env ZS_BATCH_HANG_SCENE=tiny timeout -s KILL 60 " + std::string(ZS_BINARY) + " batch " +
      manifest(3).string() + " -o " + out.string() + " --jobs 2 2>&1");
  const double seconds = std::chrono::duration<double>(clock::now() - start).count();
  const std::vector<pid_t> left = workers_writing_to(out);
  kill_all(left);
  EXPECT_EQ(left, std::vector<pid_t>{});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("hangs (ZS_BATCH_HANG_SCENE)"), std::string::npos) << r.output;
  EXPECT_LT(seconds, 60) << "the limit is 3 s and the grace 2 s";
  ASSERT_TRUE(fs::exists(out / "results.json"));
  const json j = results(out);
  ASSERT_EQ(j.at("scenes").size(), 2u);
  const json& tiny = scene(j, "tiny");
  EXPECT_EQ(tiny.at("status"), "error");
  const std::string message = tiny.at("message");
  EXPECT_EQ(message.rfind("timed out", 0), 0u) << message;
  EXPECT_NE(message.find("timeout of 3 s"), std::string::npos) << message;
  EXPECT_NE(message.find("stopped (SIGTERM)"), std::string::npos) << message;
  EXPECT_GE(tiny.at("render_seconds").get<double>(), 3.0);
  EXPECT_EQ(scene(j, "cat_sphere_closed_form").at("status"), "pass");
  EXPECT_NE(slurp(out / "junit.xml").find("timed out"), std::string::npos);
  EXPECT_EQ(hidden_files(out), std::vector<fs::path>{});
}

// A worker that ignores SIGTERM is SIGKILLed after the grace period, and the batch removes the
// temporary it could not remove itself.
TEST_F(BatchSignals, AWorkerThatIgnoresSigtermIsKilledAndItsTemporaryRemoved) {
  const fs::path out = dir_ / "out";
  const CommandResult r = test::run_shell(
      "env ZS_BATCH_HANG_SCENE=tiny ZS_BATCH_HANG_IGNORING_TERM=1 timeout -s KILL 60 " +
      std::string(ZS_BINARY) + " batch " + manifest(3).string() + " -o " + out.string() +
      " --jobs 2 2>&1");
  const std::vector<pid_t> left = workers_writing_to(out);
  kill_all(left);
  EXPECT_EQ(left, std::vector<pid_t>{});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("hangs (ZS_BATCH_HANG_SCENE)"), std::string::npos) << r.output;
  const json j = results(out);
  const std::string message = scene(j, "tiny").at("message");
  EXPECT_NE(message.find("killed (SIGKILL)"), std::string::npos) << message;
  EXPECT_GE(scene(j, "tiny").at("render_seconds").get<double>(), 3.0 + 2.0);  // limit + grace
  EXPECT_EQ(scene(j, "cat_sphere_closed_form").at("status"), "pass");
  EXPECT_EQ(hidden_files(out), std::vector<fs::path>{});
}

/// Starts the batch of `manifest` writing to `out` with the hang injected, stdout and stderr to
/// `log`; returns its pid.
pid_t start_batch(const fs::path& manifest, const fs::path& out, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    // A background job's shell may have set SIGINT to be ignored, which the batch would keep.
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    setenv("ZS_BATCH_HANG_SCENE", "tiny", 1);
    if (!freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(126);
    execl(ZS_BINARY, ZS_BINARY, "batch", manifest.c_str(), "-o", out.c_str(), "--jobs", "2",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// Waits up to `seconds` for `pid` to end; its wait status, or nullopt.
std::optional<int> wait_for(pid_t pid, double seconds) {
  const auto start = clock::now();
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    if (std::chrono::duration<double>(clock::now() - start).count() > seconds) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// The batch is sent the signal once the hanging worker holds its temporary (and the other
// worker may be anywhere in its scene): no worker survives it, no temporary is left, and the
// batch ends by that signal (a shell sees 128 + the signal's number).
void expect_signal_ends_the_workers(const fs::path& manifest, const fs::path& dir, int sig) {
  const fs::path out = dir / "out", log = dir / "log";
  const pid_t batch = start_batch(manifest, out, log);
  ASSERT_GT(batch, 0);
  bool hanging = false;
  for (int i = 0; i < 600 && !hanging; ++i) {  // up to 60 s for a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    hanging = slurp(log).find("hangs (ZS_BATCH_HANG_SCENE)") != std::string::npos;
  }
  const std::vector<pid_t> workers = workers_writing_to(out);
  if (!hanging) {
    kill(batch, SIGKILL);
    waitpid(batch, nullptr, 0);
    kill_all(workers);
  }
  ASSERT_TRUE(hanging) << slurp(log);
  EXPECT_GE(workers.size(), 1u);
  EXPECT_FALSE(hidden_files(out).empty()) << "the hanging worker's temporary is there";

  kill(batch, sig);
  const std::optional<int> status = wait_for(batch, 30);
  if (!status) {
    kill(batch, SIGKILL);
    waitpid(batch, nullptr, 0);
    kill_all(workers_writing_to(out));
  }
  ASSERT_TRUE(status) << "the batch did not end";
  EXPECT_TRUE(WIFSIGNALED(*status) && WTERMSIG(*status) == sig) << "status " << *status;
  const std::vector<pid_t> left = workers_writing_to(out);
  kill_all(left);
  EXPECT_EQ(left, std::vector<pid_t>{}) << slurp(log);
  EXPECT_EQ(hidden_files(out), std::vector<fs::path>{});
}

TEST_F(BatchSignals, SigtermToTheBatchEndsItsWorkersAndLeavesNoTemporary) {
  expect_signal_ends_the_workers(manifest(0), dir_, SIGTERM);
}

TEST_F(BatchSignals, SigintToTheBatchAloneEndsItsWorkersToo) {
  expect_signal_ends_the_workers(manifest(0), dir_, SIGINT);
}

TEST_F(BatchSignals, BadTimeoutsAreLocatedErrors) {
  const fs::path m = manifest(-1);
  CommandResult r = test::run("batch " + m.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(m.string() + ":4:11: error: 'timeout' must be in [0, 604800] seconds"),
            std::string::npos)
      << r.output;
  for (const char* bad : {"nan", "-1", "1e9"}) {
    r = test::run("batch " + manifest(1).string() + " -o " + (dir_ / "out").string() +
                  " --scene-timeout " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--scene-timeout"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace zs
