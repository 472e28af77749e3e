// core/temp_files: the temporary files an atomic write has open, removed if SIGINT, SIGTERM or
// SIGHUP ends the process before the write is renamed into place, after the children this
// process started are ended (core/child_process; docs/architecture.md §4).
#pragma once

#include <string>

namespace zs {

/// Registers `path` as a temporary the signal handler removes; unregisters it when destroyed
/// (after the rename, or after the writer removed it itself). At most 64 are registered at once;
/// past that a temporary is simply not covered.
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::string& path);
  ~TempFileGuard();
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;

 private:
  void* slots_ = nullptr;  ///< the registry the slot was taken in
  int slot_ = -1;
};

/// This binary's registry, and how a dlopen'ed module (the image module, which links its own
/// copy of core) is told to use the executable's instead, so one handler sees both.
void* temp_file_registry();
void use_temp_file_registry(void* registry);

/// Installs the handler for SIGINT, SIGTERM and SIGHUP: it ends the registered child processes
/// (core/child_process: SIGTERM, a grace period, SIGKILL), unlinks every registered temporary,
/// then ends the process by the same signal with its default action (so the exit status is
/// still "killed by SIGINT"). Call once, early in main.
void remove_temp_files_on_signals();

}  // namespace zs
