// image/image_module: image_backend() for the zeroset executable, which does not link
// OpenImageIO: dlopen()s the module zeroset-oiio.so (src/image/oiio/) on first use, or on a
// background thread from preload_image_backend() so that the ~0.4 s of relocating OpenImageIO's
// ~260 libraries overlaps parsing, scene building and rendering. See image_backend.h.
#include <dlfcn.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <mutex>
#include <string>
#include <system_error>

#include "core/error.h"
#include "core/temp_files.h"
#include "image/image_backend.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

constexpr const char* module_name = "zeroset-oiio.so";

struct Loaded {
  const ImageBackend* backend = nullptr;
  std::string path;   ///< the file loaded (or tried)
  std::string error;  ///< why it failed, "" on success
  double seconds = 0;
};

/// Where the module is: $ZEROSET_IMAGE_MODULE if set; else beside the executable (build trees),
/// else ../lib/zeroset/ from it (the `cmake --install` layout).
std::string module_path() {
  if (const char* forced = std::getenv("ZEROSET_IMAGE_MODULE"); forced && *forced) return forced;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return module_name;  // the dynamic loader's search path is all that is left
  const fs::path beside = exe.parent_path() / module_name;
  const fs::path installed = exe.parent_path().parent_path() / "lib" / "zeroset" / module_name;
  if (!fs::exists(beside, ec) && fs::exists(installed, ec)) return installed.string();
  return beside.string();
}

Loaded load() {
  const auto start = std::chrono::steady_clock::now();
  Loaded out;
  out.path = module_path();
  // RTLD_NOW: a missing symbol is an error here, not a crash in the middle of a render.
  // RTLD_LOCAL: OpenImageIO's libraries stay out of the global symbol scope.
  void* handle = dlopen(out.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    out.error = why ? why : "dlopen failed";
  } else {
    using Version = int (*)();
    using Get = const ImageBackend* (*)();
    const auto version = reinterpret_cast<Version>(dlsym(handle, "zeroset_image_backend_version"));
    const auto get = reinterpret_cast<Get>(dlsym(handle, "zeroset_image_backend"));
    if (!version || !get) {
      const char* why = dlerror();
      out.error = why ? why : "the entry points are missing";
    } else if (version() != kImageBackendVersion) {
      out.error = "built for image backend version " + std::to_string(version()) +
                  ", this zeroset needs " + std::to_string(kImageBackendVersion);
    } else {
      using Share = void (*)(void*);
      if (const auto share = reinterpret_cast<Share>(dlsym(handle, "zeroset_use_temp_files")))
        share(temp_file_registry());  // one signal handler removes its temporaries too
      out.backend = get();
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

struct State {
  std::once_flag started;
  std::shared_future<Loaded> loaded;
  std::mutex mutex;
  double waited = 0;
};

State& state() {
  static State s;
  return s;
}

void start(std::launch policy) {
  State& s = state();
  std::call_once(s.started, [&] { s.loaded = std::async(policy, load).share(); });
}

}  // namespace

void preload_image_backend() { start(std::launch::async); }

void settle_image_backend() {
  State& s = state();
  using namespace std::chrono_literals;
  // s.loaded is set by start() on the thread that called it, main's here; a deferred load
  // (no preload, never used) is left unrun.
  if (s.loaded.valid() && s.loaded.wait_for(0s) != std::future_status::deferred) s.loaded.wait();
}

const ImageBackend& image_backend() {
  // Without a preload, load on this thread (deferred: run by the first get()).
  start(std::launch::deferred);
  State& s = state();
  const auto before = std::chrono::steady_clock::now();
  const std::shared_future<Loaded> future = s.loaded;  // a copy per caller: safe across threads
  const Loaded& loaded = future.get();
  {
    const std::lock_guard lock(s.mutex);
    s.waited += std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  }
  if (!loaded.backend)
    throw Error(SourceLoc{loaded.path},
                "cannot load zeroset's image module (OpenImageIO), needed to read or write "
                "images: " + loaded.error);
  return *loaded.backend;
}

double image_backend_wait_seconds() {
  State& s = state();
  const std::lock_guard lock(s.mutex);
  return s.waited;
}

double image_backend_load_seconds() {
  State& s = state();
  if (!s.loaded.valid()) return 0;  // (valid() before any start: nothing loaded yet)
  using namespace std::chrono_literals;
  const std::shared_future<Loaded> future = s.loaded;
  if (future.wait_for(0s) != std::future_status::ready) return 0;
  return future.get().seconds;
}

}  // namespace zs
