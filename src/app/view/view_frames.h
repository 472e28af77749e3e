// app/view/view_frames: the frames of `zeroset view` — rendered in-process by render/ with the
// built scene kept while only the camera or the size changes, at most one render at a time, a
// newer frame cancelling the one in flight; shaded images or heat maps as 8-bit RGBA.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "app/tuning.h"
#include "app/view/view_session.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace zs {

/// The live figures of a frame.
struct ViewFigures {
  double ms = 0;             ///< the pixel loop's wall time
  double setup_ms = 0;       ///< before it: acceleration structure, coherent restrictions
  double mrays_per_s = 0;    ///< all rays (camera, shadow, reflection) per second, millions
  double evals_per_ray = 0;  ///< field evaluations (point and gradient) per ray
};

struct ViewFrame {
  bool superseded = false;  ///< a newer frame cancelled this one: no image
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< width·height·4, sRGB-encoded, rows from the top
  ViewFigures figures;
};

class ViewRenderer {
 public:
  ViewRenderer(int threads, Tuning tuning) : threads_(threads), tuning_(std::move(tuning)) {}

  /// The request's frame. Starting it cancels the frame in flight (which then returns
  /// superseded); a bad strategy or value for this scene throws ViewRequestError.
  ViewFrame frame(const ViewScene& scene, const ViewRequest& request);

  /// The request's full render, not cancelled by frames (they wait for it), only by stop().
  RenderResult render_full(const ViewScene& scene, const ViewRequest& request);

  /// Cancels what is rendering and every later render (the server is stopping).
  void stop();

 private:
  /// The built scene for `request`, rebuilt only when its objects change (parameters,
  /// strategy, shadows); the camera and size are set on it. Call with render_mutex_ held.
  const Scene& scene_for(const ViewScene& scene, const ViewRequest& request, bool reference);
  /// The options of a frame; `coarse`: the request of a coarse frame (brick spans by
  /// coarse_frame_brick_spans).
  RenderOptions options(const std::atomic<bool>* cancel, const ViewRequest* coarse = nullptr) const;

  int threads_;
  Tuning tuning_;
  std::mutex flag_mutex_;                     ///< guards current_
  std::shared_ptr<std::atomic<bool>> current_;  ///< the cancel flag of the newest frame
  std::atomic<bool> stopping_{false};          ///< stop() was called
  std::mutex render_mutex_;                   ///< one render at a time; guards the caches
  struct Cached {
    std::string key;
    std::optional<Scene> scene;
  };
  Cached run_, reference_;
};

/// Whether a coarse frame of width × height pixels at `samples` uses brick spans (refined frames
/// always do, as `zeroset render`): their cost is about fixed per render — every occupied brick
/// projected into the camera's image and into each point light's 512² one, 45–110 ms here — and
/// what they save grows with the camera samples. Measured (march-bisect, 2 threads, seven
/// catalogue surfaces, bench/README.md): off is faster up to 320², mixed at 448², on is faster
/// at 512² on every surface (kummer 216 against 267 ms); so on from 448² samples.
inline constexpr long kCoarseBrickSpansMinSamples = 448L * 448;
bool coarse_frame_brick_spans(int width, int height, int samples);

/// Linear colour to the 8-bit sRGB RGBA a canvas shows.
std::vector<uint8_t> film_rgba(const Film& film);

}  // namespace zs
