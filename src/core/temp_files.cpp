#include "core/temp_files.h"

#include "core/child_process.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace zs {
namespace {

/// A slot is free (0), being filled (1) or holds a live path (2). Fixed storage, because the
/// handler may only touch what needs no allocation and no lock (async-signal-safe: unlink).
struct Slot {
  std::atomic<int> state{0};
  char path[4096]{};
};
constexpr int kSlots = 64;
// Zero at load (.bss), not written by a start-up constructor: that loop touched all 64 pages
// (256 KiB), 64 page faults of every process (bench/HISTORY.md, "Issue 16, session 11").
constinit Slot own_slots[kSlots];
std::atomic<Slot*> registry{own_slots};

void on_signal(int sig) {
  // Children first: each removes its own temporaries when SIGTERM ends it (core/child_process).
  end_child_processes_for_signal();
  Slot* slots = registry.load();
  for (int i = 0; i < kSlots; ++i) {
    Slot& slot = slots[i];
    if (slot.state.load(std::memory_order_acquire) == 2) ::unlink(slot.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void* temp_file_registry() { return registry.load(); }
void use_temp_file_registry(void* slots) { registry.store(static_cast<Slot*>(slots)); }

TempFileGuard::TempFileGuard(const std::string& path) {
  if (path.size() >= sizeof(Slot::path)) return;
  Slot* slots = registry.load();
  slots_ = slots;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acquire)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(2, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

TempFileGuard::~TempFileGuard() {
  if (slot_ >= 0) static_cast<Slot*>(slots_)[slot_].state.store(0, std::memory_order_release);
}

void remove_temp_files_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  // One handler run at a time: a second signal waits (and finds the process gone).
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, sig);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal the parent set to be ignored (nohup, a shell's background job) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace zs
