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

/// Whether coarse frames use brick spans (refined frames always do, as `zeroset render`). Their
/// cost is about fixed per render — every occupied brick projected into the camera's image and
/// into each point light's 512² one, and binned — and what they save grows with
/// the camera samples and differs by surface too. Measured (bench/README.md, march-bisect, two
/// threads): in session 11, without them every surface of seven was faster up to 256² samples
/// and most at 320² (clebsch_cubic 285 against 127 ms at 512²). Since session 16's faster build,
/// with them every one of thirteen is faster from 256² (gyroid 41 against 29 fps, clebsch 36.5
/// against 32) and at 512² (clebsch 76 against 112 ms), and about half of eleven still at 160².
/// So: never below kMinSamples; from there, measured per scene and frame size — both ways on
/// the first frame, then the faster one, both again after probe_every frames (the view changes
/// as the user drags; so may the machine's load). A probe is a frame with the spans whose every
/// probe_tiles-th tile renders without them (RenderOptions::brick_spans_probe): the two kinds'
/// tile times say what each way would have cost the whole frame (probe_estimate). A frame
/// without the spans takes two or three times one with them on these surfaces (a march without
/// spans walks the grid per ray: gyroid 133 against 52 ms, one thread), so a whole one was a
/// hitch in the drag; an eighth of one is a small one. Only probes choose. Each probe that finds
/// the chosen way still clearly faster (by clear_margin) doubles the frames to the next one, up
/// to max_probe_every; one that does not, or that changes the choice, starts again from
/// probe_every. A frame of the chosen way that comes out slower than the other way's last
/// estimate makes the next frame a probe.
class CoarseSpansChoice {
 public:
  static constexpr long kMinSamples = 256L * 256;
  static constexpr int probe_every = 32;
  static constexpr int max_probe_every = 512;
  static constexpr double clear_margin = 1.25;
  /// A probe's tiles without the spans: one in this many.
  static constexpr int probe_tiles = 8;

  /// What the next coarse frame does: the spans or not, and whether it is a probe (the spans,
  /// with one tile in probe_tiles without).
  struct Way {
    bool spans = false;
    bool probe = false;
  };
  /// The next coarse frame's way, for `samples` (width · height · samples).
  Way next(long samples) const;
  /// A coarse frame's cost (setup and pixel loop, ms) with or without the spans.
  void record(bool spans, double ms);
  /// A probe's estimates of both ways' cost of the whole frame (ms, probe_estimate).
  void record_probe(double without_ms, double with_ms);
  /// The frames from one probe to the next, now.
  int probe_interval() const { return interval_; }

 private:
  double ms_[2] = {-1, -1};  ///< the latest cost without [0] and with [1] the spans
  bool spans_ = true;        ///< the way the last probe found faster: the frames' until the next
  int since_probe_ = 0;      ///< frames since the last probe (interval_ − 1: probe next)
  int interval_ = probe_every;
};

/// What a probe frame (RenderOptions::brick_spans_probe) says each way would have cost: its
/// pixel loop shared out as the two kinds' mean tile times, as if all its tiles were of the
/// one kind or of the other; its setup to the way with the spans, less the spans' build
/// (RenderStats::spans_setup_seconds) to the way without. Null without tiles of both kinds.
struct ProbeEstimate {
  double without_ms = 0, with_ms = 0;
};
std::optional<ProbeEstimate> probe_estimate(const RenderStats& stats);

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
  /// spans_choice_).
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
  /// Coarse frames' brick spans for run_'s scene at spans_key_'s size and samples.
  CoarseSpansChoice spans_choice_;
  std::string spans_key_;
};

/// The film's colour as the 8-bit sRGB RGBA a canvas shows (its codes, for a film of srgb8).
std::vector<uint8_t> film_rgba(const Film& film);

}  // namespace zs
