// render/integrator: the image loop — TBB over tiles, deterministic stratified samples per
// pixel, per-tile statistics merged in tile order. Same scene → same bytes, any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/stats.h"
#include "image/film.h"
#include "render/camera.h"
#include "render/packet.h"
#include "render/packet_shade.h"
#include "render/volume.h"
#include "scene/scene.h"

namespace zs {

/// How to run a render (not what to render: that is the scene).
struct RenderOptions {
  int threads = 0;        ///< 0: all cores
  bool progress = false;  ///< draw a progress bar on stderr
  /// Camera rays take the coherent restriction (render/coherent_camera) where a polynomial
  /// strategy serves the object; false: one Jet restriction per ray (compare's reference).
  bool coherent = true;
  /// Shadow rays take their light's line-pencil restriction (render/coherent_shadow) where a
  /// polynomial strategy serves the object; false (or coherent false): one Jet per ray.
  bool coherent_shadows = true;
  /// The film planes to fill besides colour (Film): what the caller will read.
  FilmPlanes planes = FilmPlanes::all();
  /// Camera rays traced as Embree packets of this pixel block (render/packet), each lane
  /// finding what a single ray finds; {0, 0}: one rtcIntersect1 per ray.
  PacketShape packets{8, 1};
  /// A packet's hits shaded together, each light's shadow rays as one Embree packet
  /// (render/packet_shade), with the bits shading ray by ray gives; or each lane alone.
  PacketShading packet_shadows = PacketShading::automatic;
  /// Coherent restrictions start from the previous ray's root (render/coherent_camera).
  bool root_hints = true;
  /// Camera rays, and shadow rays toward point lights, of objects with bricks march the spans
  /// of their tile of the camera's or the light's image (render/brick_spans), not runs of their
  /// own walk of the grid.
  bool brick_spans = true;
  /// The share of the spans' default budgets (CameraBrickSpans, LightBrickSpans) they are
  /// binned within: their build is paid by every render, finer tiles save few steps. The
  /// view's coarse frames take a quarter (app/view/view_frames).
  double brick_spans_share = 1;
  /// 2: a point light's spans project the grid's 2 × 2 × 2 nodes, not its bricks (an eighth of
  /// the lattice points, shadow rays that march a little more). The view's coarse frames take
  /// it: the lights follow the camera, so every frame builds them again (app/view/view_frames).
  int light_spans_node = 1;
  /// With brick_spans: one tile in this many (0: none), spread over the image in a diagonal
  /// pattern, renders without the spans, its camera and shadow rays walking the grid
  /// themselves, each of its pixels as a render without them makes it. RenderStats::probe gives
  /// each kind's tile time: the view measures both ways on one coarse
  /// frame (app/view/view_frames).
  int brick_spans_probe = 0;
  /// A packet's camera rays search an object together where its strategy has a wide path
  /// (roots/march_wide: the march-* strategies), with the hits and counts of one by one.
  bool wide = true;
  /// Embree's device configuration, e.g. "isa=avx2" (empty: Embree's defaults).
  std::string embree_config{};
  /// Implicit objects outside Embree where they are few (accel/object_list; no Embree at all
  /// without meshes), or as Embree user geometry (measuring that path). The same hits.
  Traversal traversal = Traversal::automatic;
  /// Checked before each tile: once it reads true the remaining tiles are skipped and the
  /// result says `cancelled` (zeroset view drops a frame a newer request supersedes). Null: none.
  const std::atomic<bool>* cancel = nullptr;
};

/// A probe's tiles (RenderOptions::brick_spans_probe) rendered without [0] and with [1] the
/// spans, and the wall time each kind's tiles took, summed over the threads.
struct SpansProbe {
  int tiles[2] = {0, 0};
  double seconds[2] = {0, 0};
  SpansProbe& operator+=(const SpansProbe& other);
};

/// What a render cost and found.
struct RenderStats {
  double seconds = 0;            ///< wall time of the pixel loop
  double setup_seconds = 0;      ///< building the acceleration structure
  double cpu_seconds = 0;        ///< CPU time of the whole process (all threads) during the
                                 ///< pixel loop: on a loaded machine, the cost of the work
  double device_seconds = 0;     ///< of setup_seconds: creating the Embree device
  int threads = 0;               ///< worker threads the pixel loop ran on
  size_t mesh_prototypes = 0;    ///< triangle scenes built (one per distinct mesh file)
  bool embree = false;           ///< whether an Embree scene traced the rays (EmbreeScene)
  bool texture_system = false;   ///< whether an OpenImageIO TextureSystem was started
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t reflection_rays = 0;
  uint64_t hits = 0;             ///< primary rays that hit a surface
  uint64_t misses = 0;
  uint64_t singular_normals = 0;
  uint64_t clamped_radiance = 0; ///< colour channels the film made finite (film_radiance)
  int shadow_pencils = 0;        ///< light × object pairs whose shadow rays had a line pencil
  uint64_t camera_packets = 0;   ///< Embree packets of camera rays (0: traced one by one)
  uint64_t shadow_packets = 0;   ///< Embree packets of shadow rays (0: packets shaded lane by lane)
  bool cancelled = false;        ///< RenderOptions::cancel stopped it: the film is incomplete
  SpansProbe probe;  ///< with RenderOptions::brick_spans_probe
  /// Of setup_seconds: building the camera's and the lights' brick spans, the longer of the
  /// two. They are built side by side, the camera's before its restrictions and the lights'
  /// after their pencils, so setup less this is only about what a render without them sets up.
  double spans_setup_seconds = 0;
  EvalStats eval;                     ///< all objects together
  std::vector<EvalStats> per_object;  ///< indexed like the scene's objects
  VolumeStats volumes;                ///< ray marching through [[volume]]s
};

/// The largest |radiance| a film channel holds: float-representable with room for the sums of
/// 1024 samples, so that no input, however extreme, paints an Inf or NaN pixel.
inline constexpr double kMaxFilmRadiance = 1e30;

struct RenderResult {
  Film film;
  RenderStats stats;
};

/// Renders `scene` into a film of the scene's size.
RenderResult render(const Scene& scene, const RenderOptions& options = {});
/// Renders `scene` as `camera` sees it (a stereo eye, see render/stereo).
RenderResult render(const Scene& scene, const Camera& camera, const RenderOptions& options = {});

/// Whether tile (column, row) is one of RenderOptions::brick_spans_probe's tiles without the
/// spans, one in `every` (> 0): those whose column + 3·row is a multiple of it, one in `every`
/// of each row and each column where `every` has no factor 3 (the view's is 8).
bool spans_probe_tile(int column, int row, int every);

/// Sample k of n in the unit square: a Hammersley point set shifted to be centred, so one
/// sample sits at the pixel centre and n = 4 gives four rooks.
void sample_offset(int k, int n, double& sx, double& sy);

}  // namespace zs
