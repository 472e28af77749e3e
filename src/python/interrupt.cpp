// python/interrupt: a render on its own thread while the caller's thread, the one Python runs
// signal handlers in, watches for Ctrl-C; see bindings.h.
#include <chrono>
#include <exception>
#include <future>

#include "python/bindings.h"

namespace zs::python {

void run_interruptible(const std::function<void(const std::atomic<bool>*)>& work) {
  using namespace std::chrono_literals;
  std::atomic<bool> cancel{false};
  std::future<void> done;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    done = std::async(std::launch::async, [&work, &cancel] { work(&cancel); });
    // Python runs signal handlers only in the main thread, between bytecodes: a render that
    // holds the caller here would never see Ctrl-C unless this loop asks for it. 50 ms: a
    // prompt stop for a person, a negligible cost to the render.
    while (done.wait_for(50ms) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        cancel = true;
        break;
      }
    }
    if (interrupted) done.wait();  // the pixel loop stops at its next tile
  }
  if (interrupted) {
    try {
      done.get();
    } catch (...) {
      // The signal's exception is the one to raise: whatever the cancelled work threw is moot.
    }
    throw py::error_already_set();
  }
  done.get();
}

}  // namespace zs::python
