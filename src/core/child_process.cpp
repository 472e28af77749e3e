#include "core/child_process.h"

#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"

extern char** environ;

namespace zs {
namespace {

/// A slot is free (0), reserved by a start in progress (-1), or holds a running child's pid.
/// Fixed storage: the signal handler may touch only what needs no allocation and no lock.
constexpr int kSlots = 256;
std::atomic<pid_t> child_slots[kSlots];
/// Starts in progress (between reserving a slot and registering the pid), and whether a signal
/// is ending this process: the handler sets `ending` first, then waits for `starting` to drain,
/// so that it sees every child (a start that began after `ending` was set does not spawn).
std::atomic<int> starting{0};
std::atomic<bool> ending{false};

sigset_t ending_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  return set;
}

void sleep_for_microseconds(long us) {
  timespec t{us / 1'000'000, (us % 1'000'000) * 1000};
  while (nanosleep(&t, &t) < 0 && errno == EINTR) {
  }
}

/// The signal handler is ending the process (and reaps the children itself): the thread that
/// finds this out has nothing left to do but wait for the end, which the handler brings.
[[noreturn]] void wait_for_the_end() {
  for (;;) pause();
}

}  // namespace

ChildProcess::ChildProcess(const std::string& path, const std::vector<std::string>& argv) {
  std::vector<std::string> words = argv;
  std::vector<char*> args;
  for (std::string& w : words) args.push_back(w.data());
  args.push_back(nullptr);

  // A SIGCHLD ignored (inherited across exec) makes the kernel reap children itself, and no
  // wait could see how one ended: this process wants its children's statuses.
  struct sigaction chld {};
  if (sigaction(SIGCHLD, nullptr, &chld) == 0 && chld.sa_handler == SIG_IGN) signal(SIGCHLD, SIG_DFL);

  // While this thread starts the child it blocks the ending signals, so the handler runs in
  // another thread and can wait for this start to register its pid. The child gets an empty mask.
  const sigset_t block = ending_signals();
  sigset_t old;
  pthread_sigmask(SIG_BLOCK, &block, &old);
  ++starting;
  int error = 0;
  if (ending.load()) {
    error = ECANCELED;
  } else {
    for (int i = 0; i < kSlots && slot_ < 0; ++i) {
      pid_t expected = 0;
      if (child_slots[i].compare_exchange_strong(expected, -1)) slot_ = i;
    }
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    error = posix_spawn(&pid_, path.c_str(), nullptr, &attr, args.data(), environ);
    posix_spawnattr_destroy(&attr);
    if (slot_ >= 0) child_slots[slot_].store(error == 0 ? pid_ : 0);
    if (error != 0) slot_ = -1;
  }
  --starting;
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (error == ECANCELED) wait_for_the_end();
  if (error != 0)
    throw Error(SourceLoc{path}, fmt::format("cannot start a process: {}", std::strerror(error)),
                ErrorKind::runtime);
  running_ = true;
}

ChildProcess::~ChildProcess() {
  if (running_) terminate();
}

void ChildProcess::reaped() {
  running_ = false;
  if (slot_ >= 0) child_slots[slot_].store(0);
  slot_ = -1;
}

std::optional<int> ChildProcess::wait_for(double seconds) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  // Polled, so that a time limit needs no timer signal: 1 ms doubling to 10 ms, which adds at
  // most 10 ms to a scene and costs ~100 wake-ups a second while a child runs.
  long pause_us = 1000;
  for (;;) {
    siginfo_t info{};
    // WNOWAIT: the child stays a zombie, so its pid cannot be reused before it is unregistered.
    const int r = waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT);
    if (r == 0 && info.si_pid == pid_) {
      if (slot_ >= 0) child_slots[slot_].store(0);
      slot_ = -1;
      int status = 0;
      pid_t got;
      while ((got = waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
      }
      if (got < 0 && ending.load()) wait_for_the_end();  // the signal handler reaped it first
      if (got < 0) status = W_EXITCODE(255, 0);
      reaped();
      return status;
    }
    if (r < 0 && errno == EINTR) continue;
    if (ending.load()) wait_for_the_end();
    if (r < 0) {  // reaped by someone else: how it ended is lost
      reaped();
      return W_EXITCODE(255, 0);
    }
    if (seconds > 0 &&
        std::chrono::duration<double>(clock::now() - start).count() >= seconds)
      return std::nullopt;
    sleep_for_microseconds(pause_us);
    pause_us = std::min(2 * pause_us, 10'000L);
  }
}

int ChildProcess::terminate(double grace) {
  kill(pid_, SIGTERM);
  if (const auto status = wait_for(grace)) return *status;
  kill(pid_, SIGKILL);
  killed_ = true;
  return *wait_for(0);
}

void end_child_processes_for_signal() {
  ending.store(true);
  // A start in another thread registers its pid within microseconds (this thread is not one of
  // them: a starting thread blocks the signals). Bounded, in case a start is stuck.
  for (int i = 0; starting.load() > 0 && i < 1000; ++i) sleep_for_microseconds(1000);
  pid_t pids[kSlots];
  int n = 0;
  for (int i = 0; i < kSlots; ++i) {
    const pid_t pid = child_slots[i].load();
    if (pid > 0) {
      pids[n++] = pid;
      kill(pid, SIGTERM);  // the child's own handler removes its temporaries
    }
  }
  const long step_us = 10'000;
  for (long waited = 0; n > 0 && waited < static_cast<long>(kChildGraceSeconds * 1e6);
       waited += step_us) {
    int alive = 0;
    for (int i = 0; i < n; ++i) {
      int status = 0;
      const pid_t r = waitpid(pids[i], &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) pids[alive++] = pids[i];  // still running
    }
    n = alive;
    if (n > 0) sleep_for_microseconds(step_us);
  }
  for (int i = 0; i < n; ++i) {
    kill(pids[i], SIGKILL);
    int status = 0;
    while (waitpid(pids[i], &status, 0) < 0 && errno == EINTR) {
    }
  }
}

}  // namespace zs
