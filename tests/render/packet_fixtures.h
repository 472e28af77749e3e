// The scenes and comparisons the packet tests share (packet_test, packet_shade_test): renders
// one ray at a time against packets, compared plane by plane and bit by bit.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "roots/restrict.h"
#include "render/camera.h"
#include "render/coherent_camera.h"
#include "render/integrator.h"
#include "render/coherent_shadow.h"
#include "render/packet.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs::packet_testing {


namespace fs = std::filesystem;

// Two overlapping polynomial objects on the coherent path (Kummer, a placed torus), a sphere
// by march-bisect (no coherent source), a mirror material (reflection rays). 37×23 pixels in
// tiles of 5: every 8×1 and 4×2 block is cut at a tile edge, so packets run partly invalid.
constexpr const char* kImplicit = R"toml(
[render]
width = 37
height = 23
samples = 3
tile_size = 5
strategy = "sturm"
max_depth = 2
[camera]
eye = [3.2, 2.6, 4.3]
fov = 40
[[light]]
position = [6, 8, 7]
[[light]]
position = [-5, 3, 2]
[material.mirror]
diffuse = [0.2, 0.2, 0.3]
reflect = 0.5
[[object]]
name = "kummer"
surface = "kummer"
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.3)^2 - 2.8*(x^2 + z^2)"
bounds = { box = [[-1.3, -0.3, -1.3], [1.3, 0.3, 1.3]] }
material = "mirror"
transform = [{ rotate = { axis = [1, 0, 0], angle = 30 } }, { scale = [1.1, 0.9, 1] }, { translate = [0.4, -0.5, 0.2] }]
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 0.36"
bounds = { sphere = 0.7 }
strategy = { name = "march-bisect", step = 0.01, tolerance = 1e-9 }
transform = [{ translate = [-1.2, 0.9, 0.8] }]
)toml";

/// A mesh (a tilted quad and a floor) in front of, behind and under implicit surfaces.
constexpr const char* kMixed = R"toml(
[render]
width = 30
height = 26
samples = 2
tile_size = 7
max_depth = 1
[camera]
eye = [0.5, 1.5, 5]
target = [0, 0.3, 0]
fov = 45
[[light]]
position = [3, 6, 4]
[material.mirror]
diffuse = [0.1, 0.1, 0.1]
reflect = 0.6
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
strategy = "sturm"
material = "mirror"
[[object]]
name = "cushion"
surface = "kummer"
transform = [{ scale = 0.4 }, { translate = [1.4, 0.6, 1.2] }]
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [0, 1, 0], angle = 25 } }, { translate = [-0.7, 0.2, 1.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -1.05, 0] }]
)toml";

/// Shadows every way round under three lights (two points, one directional): an implicit ball
/// over a mesh floor, a mesh quad over an implicit cushion (textured), implicits on implicits, a
/// mirror torus (reflection rays), a fog slab (shadow-ray transmittance) and an environment.
constexpr const char* kShadows = R"toml(
[render]
width = 33
height = 27
samples = 2
tile_size = 6
max_depth = 1
[camera]
eye = [1.0, 3.2, 5.5]
target = [0, 0, 0]
fov = 50
[environment]
color = [0.2, 0.3, 0.4]
[[light]]
position = [2, 5, 3]
[[light]]
position = [-3, 4, 1]
intensity = 0.6
[[light]]
direction = [0.3, -1, -0.4]
intensity = 0.5
[material.checker]
diffuse = { texture = "checker.ppm", mapping = "triplanar", scale = 2 }
[material.mirror]
diffuse = [0.1, 0.1, 0.1]
reflect = 0.5
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 0.25"
bounds = { sphere = 0.6 }
strategy = "sturm"
transform = [{ translate = [0.6, 0.2, 0.3] }]
[[object]]
name = "cushion"
surface = "kummer"
material = "checker"
transform = [{ scale = 0.3 }, { translate = [-1.0, 0.1, 0.4] }]
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.05)^2 - 0.8*(x^2 + z^2)"
bounds = { box = [[-0.9, -0.2, -0.9], [0.9, 0.2, 0.9]] }
strategy = "sturm"
material = "mirror"
transform = [{ translate = [0.3, -0.25, -1.2] }]
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [-1.0, 1.4, 0.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -0.5, 0] }]
[[volume]]
density = "1"
bounds = { box = [[1.2, 0.8, -1], [2.2, 1.2, 2]] }
transfer = [{ density = 1, color = [0.5, 0.5, 0.5], opacity = 0.7 }]
step = 0.05
)toml";

/// One implicit surface alone, and meshes alone (whose shadow packets Embree traces coherent,
/// EmbreeScene::occluded_packet).
constexpr const char* kAlone = R"toml(
[render]
width = 31
height = 21
samples = 2
tile_size = 8
[camera]
eye = [3.0, 3.5, 5.0]
fov = 45
[[light]]
position = [4, 6, 2]
[[light]]
direction = [-0.4, -1, -0.2]
intensity = 0.7
[[object]]
name = "kummer"
surface = "kummer"
)toml";
constexpr const char* kMeshesAlone = R"toml(
[render]
width = 29
height = 23
samples = 2
tile_size = 8
[camera]
eye = [0.5, 3.5, 5]
target = [-0.5, 0, 0]
fov = 50
[[light]]
position = [2, 5, 3]
[[light]]
direction = [0.3, -1, -0.4]
intensity = 0.5
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [-1.0, 1.4, 0.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -0.5, 0] }]
)toml";

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_packet_" + std::to_string(getpid()));
  Scratch() {
    fs::create_directories(dir);
    std::ofstream(dir / "quad.off") << "OFF\n4 1 0\n-0.6 -0.6 0\n0.6 -0.6 0\n0.6 0.6 0\n-0.6 0.6 0\n4 0 1 2 3\n";
    std::ofstream(dir / "floor.off") << "OFF\n4 2 0\n-4 0 4\n4 0 4\n4 0 -4\n-4 0 -4\n3 0 1 2\n3 0 2 3\n";
    std::ofstream(dir / "checker.ppm") << "P3\n2 2\n255\n250 40 40  40 40 250\n40 250 40  250 250 40\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  Scene scene(const char* text) const {
    return build_scene(parse_scene_text(text, (dir / "scene.toml").string()));
  }
};

/// The Sturm strategy's root hint (the previous ray's root, render/coherent_camera) makes a
/// root's last bits depend on the order rays are traced in, which a packet shape changes; the
/// bit-for-bit comparisons run without it (Hints::off), RootHintsKeepTheHits with it.
enum class Hints { on, off };

inline RenderResult render_with(const Scene& scene, Hints hints, PacketShape shape, int threads,
                                bool packet_shadows = true, FilmPlanes planes = FilmPlanes::all(),
                                Traversal traversal = Traversal::automatic) {
  RenderOptions options;
  options.traversal = traversal;
  options.threads = threads;
  options.packets = shape;
  options.packet_shadows = packet_shadows ? PacketShading::on : PacketShading::off;
  options.planes = planes;
  options.root_hints = hints == Hints::on;
  return render(scene, options);
}

/// With root hints, as a render runs unless told otherwise.
inline RenderResult render_with(const Scene& scene, PacketShape shape, int threads,
                                bool packet_shadows = true, FilmPlanes planes = FilmPlanes::all()) {
  return render_with(scene, Hints::on, shape, threads, packet_shadows, planes);
}

inline bool same_bits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

/// Pixels where any plane (colour, alpha, depth, normal, work) differs in any bit.
inline int differing_pixels(const Film& a, const Film& b) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      bool same = true;
      for (int c = 0; c < 4; ++c) same = same && same_bits(a.rgba(x, y)[c], b.rgba(x, y)[c]);
      for (int c = 0; c < 3; ++c) same = same && same_bits(a.normal(x, y)[c], b.normal(x, y)[c]);
      same = same && same_bits(a.depth(x, y), b.depth(x, y)) &&
             same_bits(a.evals(x, y), b.evals(x, y)) &&
             same_bits(a.unresolved(x, y), b.unresolved(x, y)) &&
             same_bits(a.steps(x, y), b.steps(x, y));
      if (!same) ++n;
    }
  return n;
}

inline void expect_same_render(const RenderResult& single, const RenderResult& packets,
                        const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(differing_pixels(single.film, packets.film), 0);
  EXPECT_EQ(packets.stats.primary_rays, single.stats.primary_rays);
  EXPECT_EQ(packets.stats.hits, single.stats.hits);
  EXPECT_EQ(packets.stats.shadow_rays, single.stats.shadow_rays);
  EXPECT_EQ(packets.stats.reflection_rays, single.stats.reflection_rays);
  EXPECT_EQ(packets.stats.eval.coherent, single.stats.eval.coherent);
  EXPECT_EQ(packets.stats.eval.evals, single.stats.eval.evals);
  EXPECT_EQ(packets.stats.eval.gradient_evals, single.stats.eval.gradient_evals);
  EXPECT_EQ(packets.stats.eval.steps, single.stats.eval.steps);
  EXPECT_EQ(packets.stats.eval.shadow_restrictions, single.stats.eval.shadow_restrictions);
  EXPECT_EQ(packets.stats.singular_normals, single.stats.singular_normals);
  EXPECT_EQ(packets.stats.volumes.shadow_samples, single.stats.volumes.shadow_samples);
  EXPECT_GT(packets.stats.camera_packets, 0u);
}

inline const PacketShape kShapes[] = {{8, 1}, {4, 2}, {2, 2}, {1, 8}, {2, 1}};

}  // namespace zs::packet_testing
