// core/child_process: a process this one starts (a batch's scene workers), waited for with a
// time limit, and ended — by a timeout, or by the SIGINT/SIGTERM/SIGHUP handler of
// core/temp_files before this process goes — so that no child outlives its parent
// (docs/architecture.md §4).
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace zs {

/// How long a child sent SIGTERM may take to remove its own temporaries and end before SIGKILL.
inline constexpr double kChildGraceSeconds = 2.0;

/// One child process. While it runs it is registered (fixed slots, 256; past that a child is
/// not covered), and the signal handler sends it SIGTERM, waits up to kChildGraceSeconds,
/// SIGKILLs it if it is still there and reaps it, before the temporaries are removed and the
/// signal ends this process.
class ChildProcess {
 public:
  /// Starts `path` with `argv` (argv[0] first) and this process's environment, with no signal
  /// blocked (and SIGCHLD set back to its default if it was ignored, so statuses are kept). Throws a runtime zs::Error naming `path` when it cannot be started, or when this
  /// process is already ending by a signal.
  ChildProcess(const std::string& path, const std::vector<std::string>& argv);
  /// Ends the child as terminate() does if it still runs.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }

  /// Waits until the child ends or `seconds` pass (0: no limit). Returns its wait status
  /// (waitpid's; exit code 255 if something else reaped it), or nullopt when the time ran out
  /// and it still runs.
  std::optional<int> wait_for(double seconds);

  /// Sends SIGTERM, waits up to `grace` seconds, then SIGKILL; returns the wait status. Whether
  /// SIGKILL was needed is in killed().
  int terminate(double grace = kChildGraceSeconds);
  bool killed() const { return killed_; }

 private:
  void reaped();
  pid_t pid_ = -1;
  int slot_ = -1;
  bool running_ = false;
  bool killed_ = false;
};

/// For the signal handler only (async-signal-safe): stops new children from starting, then ends
/// every registered child as ChildProcess::terminate does.
void end_child_processes_for_signal();

}  // namespace zs
