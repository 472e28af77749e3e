// app/view/view_frames: cached scenes, cancellation, and images or heat maps as RGBA.
#include "app/view/view_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "app/reference_strategy.h"
#include "image/film_metrics.h"
#include "image/heatmap.h"
#include "image/srgb8.h"
#include "render/stereo.h"

namespace zs {
namespace {

void put(std::vector<uint8_t>& out, size_t i, const std::array<float, 3>& linear) {
  for (int c = 0; c < 3; ++c) out[4 * i + c] = srgb8(linear[c]);
  out[4 * i + 3] = 255;
}

double log_unit(double v, double lo, double hi) {
  const double a = std::log10(lo), b = std::log10(hi);
  return b > a ? (std::log10(std::clamp(v, lo, hi)) - a) / (b - a) : 0.0;
}

/// Evaluations per pixel on a log scale from 1 to the 99th percentile, as `compare` draws them.
std::vector<uint8_t> evals_rgba(const Film& film) {
  std::vector<float> evals(film.pixel_count());
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      evals[static_cast<size_t>(y) * film.width() + x] = film.evals(x, y);
  const double hi = std::max(2.0, quantile(evals, 0.99));
  std::vector<uint8_t> out(4 * evals.size());
  for (size_t i = 0; i < evals.size(); ++i) put(out, i, viridis(log_unit(evals[i], 1, hi)));
  return out;
}

/// Depth error against the reference where both hit (log scale, as `compare`), and the hit
/// mismatches in compare's mask colours: false miss red, false hit blue, tangent orange.
std::vector<uint8_t> error_rgba(const Film& reference, const Film& run, const Scene& ref_scene) {
  const std::vector<bool> tangent = tangent_pixels(reference, view_cosines(ref_scene, reference));
  const FilmComparison m = compare_films(reference, run, tangent);
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (float e : m.depth_error)
    if (e > 0) lo = std::min(lo, static_cast<double>(e)), hi = std::max(hi, static_cast<double>(e));
  if (!(hi > 0)) lo = 1e-12, hi = 1e-11;
  lo = std::max(lo, hi * 1e-9);
  std::vector<uint8_t> out(4 * m.agreement.size());
  for (size_t i = 0; i < m.agreement.size(); ++i) {
    switch (m.agreement[i]) {
      case PixelAgreement::both_miss: put(out, i, {0.005f, 0.005f, 0.005f}); break;
      case PixelAgreement::false_miss: put(out, i, {0.8f, 0.04f, 0.04f}); break;
      case PixelAgreement::false_hit: put(out, i, {0.04f, 0.13f, 1.0f}); break;
      case PixelAgreement::tangent: put(out, i, {1.0f, 0.6f, 0.03f}); break;
      case PixelAgreement::both_hit: {
        const float e = m.depth_error[i];
        put(out, i, viridis(std::isfinite(e) ? log_unit(e, lo, hi) : 0.0));
        break;
      }
    }
  }
  return out;
}

ViewFigures figures_of(const RenderStats& s) {
  const double rays = static_cast<double>(s.primary_rays + s.shadow_rays + s.reflection_rays);
  const double evals = static_cast<double>(s.eval.evals + s.eval.gradient_evals);
  return {s.seconds * 1e3, s.setup_seconds * 1e3, s.seconds > 0 ? rays / s.seconds / 1e6 : 0.0, rays > 0 ? evals / rays : 0.0};
}

}  // namespace

CoarseSpansChoice::Way CoarseSpansChoice::next(long samples) const {
  if (samples < kMinSamples) return {};
  if (ms_[0] < 0 || ms_[1] < 0 || since_probe_ + 1 >= interval_) return {true, true};
  return {spans_, false};
}

void CoarseSpansChoice::record(bool spans, double ms) {
  ms_[spans ? 1 : 0] = ms;
  ++since_probe_;
  // A frame of the chosen way that came out slower than the other's last estimate (the view or
  // the machine's load changed): the next frame probes both again, rather than render whole
  // frames the other way on an estimate that may be hundreds of frames old. Where the two are
  // close this may probe often, and such a probe costs no more than another frame.
  if (ms_[spans ? 1 : 0] > ms_[spans ? 0 : 1]) {
    interval_ = probe_every;
    since_probe_ = interval_ - 1;  // next() probes
  }
}

void CoarseSpansChoice::record_probe(double without_ms, double with_ms) {
  const bool first = ms_[0] < 0 || ms_[1] < 0;
  const bool spans_faster = with_ms < without_ms;
  ms_[0] = without_ms;
  ms_[1] = with_ms;
  since_probe_ = 0;
  const bool kept = spans_faster == spans_;
  spans_ = spans_faster;
  if (first) return;  // the first measures: the interval is still probe_every
  // A probe that finds the chosen way still clearly faster spaces the probes out; anything
  // closer, or a change of choice, measures again soon.
  const bool clear = std::max(with_ms, without_ms) >= clear_margin * std::min(with_ms, without_ms);
  interval_ = clear && kept ? std::min(2 * interval_, max_probe_every) : probe_every;
}

std::optional<ProbeEstimate> probe_estimate(const RenderStats& stats) {
  const double n0 = stats.probe.tiles[0], n1 = stats.probe.tiles[1];
  if (!(n0 > 0 && n1 > 0)) return std::nullopt;
  const double mean0 = stats.probe.seconds[0] / n0, mean1 = stats.probe.seconds[1] / n1;
  const double spent = n0 * mean0 + n1 * mean1;
  if (!(spent > 0)) return std::nullopt;
  // The pixel loop's ms per second of tile time, times the tile time of all tiles of a kind.
  const double loop_ms = 1e3 * stats.seconds, per = loop_ms / spent * (n0 + n1);
  const double setup_ms = 1e3 * stats.setup_seconds;
  const double without_setup_ms = std::max(0.0, setup_ms - 1e3 * stats.spans_setup_seconds);
  return ProbeEstimate{without_setup_ms + per * mean0, setup_ms + per * mean1};
}

std::vector<uint8_t> film_rgba(const Film& film) {
  std::vector<uint8_t> out(4 * film.pixel_count());
  if (film.planes().srgb8) {  // the codes the pixel loop encoded, in parallel
    const uint8_t* codes = film.srgb8_bytes();
    for (size_t i = 0; i < film.pixel_count(); ++i) {
      for (int c = 0; c < 3; ++c) out[4 * i + c] = codes[3 * i + c];
      out[4 * i + 3] = 255;
    }
    return out;
  }
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const auto& c = film.rgba(x, y);
      put(out, static_cast<size_t>(y) * film.width() + x, {c[0], c[1], c[2]});
    }
  return out;
}

RenderOptions ViewRenderer::options(const std::atomic<bool>* cancel, const ViewRequest* coarse) const {
  RenderOptions o;
  o.threads = threads_;
  o.progress = false;
  o.planes = FilmPlanes::colour_only();
  // Brick spans project every occupied brick into the image once per render: on a coarse
  // frame that may cost more than it saves (--tune brick_spans decides over this). Where they
  // are used, a quarter of their budget bins them: tiles one size coarser, a quarter of the
  // binning, a few more steps (bench/README.md, "zeroset view", session 16); the lights'
  // spans project the grid's 2 × 2 × 2 nodes, which cost the shadow rays fewer steps than the
  // projections they save (session 17).
  if (coarse) {
    const CoarseSpansChoice::Way way =
        spans_choice_.next(static_cast<long>(coarse->width) * coarse->height * coarse->samples);
    o.brick_spans = way.spans;
    o.brick_spans_probe = way.probe ? CoarseSpansChoice::probe_tiles : 0;
    o.brick_spans_share = 0.25;
    o.light_spans_node = 2;
  }
  apply_tuning(tuning_, o);  // --tune brick_spans chooses the way, and then no frame probes
  o.cancel = cancel;
  return o;
}

const Scene& ViewRenderer::scene_for(const ViewScene& scene, const ViewRequest& request,
                                     bool reference) {
  SceneDesc desc = request_scene(scene, request);
  SceneOverrides overrides;
  apply_tuning(tuning_, overrides);
  if (reference) overrides.strategy = default_reference(desc);
  else overrides.strategy = request.strategy;
  // What build_scene makes of the objects depends on these alone; camera and size are set on
  // the built scene (set_scene_camera keeps the default lights with the camera).
  std::string key = fmt::format("{}\n{}\n{}\n", scene.label, overrides.strategy.value_or(""),
                                request.shadows);
  for (const ObjectDesc& o : desc.objects)
    for (const auto& [name, v] : o.params) key += fmt::format("{}={:a};", name, v.value);
  Cached& cached = reference ? reference_ : run_;
  if (!cached.scene || cached.key != key) {
    cached.scene.reset();
    try {
      cached.scene.emplace(build_scene(desc, overrides));
    } catch (const Error& e) {
      throw ViewRequestError(e.message());
    }
    cached.key = key;
  }
  Scene& s = *cached.scene;
  s.desc.render.width = request.width;
  s.desc.render.height = request.height;
  s.desc.render.samples = request.samples;
  set_scene_camera(s, request.camera);
  return s;
}

ViewFrame ViewRenderer::frame(const ViewScene& scene, const ViewRequest& request) {
  auto mine = std::make_shared<std::atomic<bool>>(false);
  {
    const std::lock_guard lock(flag_mutex_);
    if (current_) current_->store(true);
    current_ = mine;
    if (stopping_) mine->store(true);
  }
  const std::lock_guard lock(render_mutex_);
  ViewFrame frame;
  if (mine->load()) {
    frame.superseded = true;
    return frame;
  }
  const Scene& run_scene = scene_for(scene, request, false);
  const ViewRequest* coarse = request.coarse ? &request : nullptr;
  if (coarse) {
    // Measured per scene, size, samples and heat map (the planes cost too); not per camera.
    const std::string key = fmt::format("{}{}x{}x{} {}", run_.key, request.width, request.height,
                                        request.samples, static_cast<int>(request.heat));
    if (key != spans_key_) spans_choice_ = {}, spans_key_ = key;
  }
  RenderOptions o = options(mine.get(), coarse);
  // A shaded frame's sRGB codes are made by the pixel loop's threads, as a PNG render's are,
  // not one by one after it (a stereo pair is put together from linear films).
  if (request.heat == Heat::none && !run_scene.desc.camera.stereo) o.planes.srgb8 = true;
  if (request.heat == Heat::evals) o.planes.evals = true;
  if (request.heat == Heat::error) o.planes = FilmPlanes::all();
  RenderResult run = render_view(run_scene, o);
  if (run.stats.cancelled) {
    frame.superseded = true;
    return frame;
  }
  if (coarse) {
    const auto probe = o.brick_spans_probe > 0 ? probe_estimate(run.stats) : std::nullopt;
    if (probe) spans_choice_.record_probe(probe->without_ms, probe->with_ms);
    else spans_choice_.record(o.brick_spans, 1e3 * (run.stats.seconds + run.stats.setup_seconds));
  }
  frame.width = run.film.width();
  frame.height = run.film.height();
  frame.figures = figures_of(run.stats);
  if (request.heat == Heat::none) {
    frame.rgba = film_rgba(run.film);
  } else if (request.heat == Heat::evals) {
    frame.rgba = evals_rgba(run.film);
  } else {
    // The reference as compare renders it: one Jet restriction per ray.
    const Scene& ref_scene = scene_for(scene, request, true);
    RenderOptions ro = options(mine.get(), coarse);
    ro.planes = FilmPlanes::all();
    ro.coherent = false;
    RenderResult reference = render_view(ref_scene, ro);
    if (reference.stats.cancelled) {
      frame.superseded = true;
      return frame;
    }
    frame.rgba = error_rgba(reference.film, run.film, ref_scene);
  }
  return frame;
}

RenderResult ViewRenderer::render_full(const ViewScene& scene, const ViewRequest& request) {
  const std::lock_guard lock(render_mutex_);
  return render_view(scene_for(scene, request, false), options(&stopping_));
}

void ViewRenderer::stop() {
  const std::lock_guard lock(flag_mutex_);
  stopping_ = true;
  if (current_) current_->store(true);
}

}  // namespace zs
