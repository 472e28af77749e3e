// A render fills only the film planes it is asked for (RenderOptions::planes), and leaving planes
// out changes no colour bit: the planes are outputs, never inputs of the shading.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/file.h"
#include "image/image_io.h"
#include "image/srgb8.h"
#include "render/integrator.h"
#include "render/stereo.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

// A torus (sturm: coherent camera rays) and a ball, two lights: hits, misses and shadows.
constexpr const char* kScene = R"toml(
[render]
width = 48
height = 32
samples = 2
tile_size = 8
strategy = "sturm"
[camera]
eye = [1, 2, 5]
fov = 45
[[light]]
position = [3, 4, 5]
[[light]]
direction = [1, -1, -0.5]
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 1 - 0.09)^2 - 4*(x^2 + z^2)"
bounds = { box = [[-1.5, -0.5, -1.5], [1.5, 0.5, 1.5]] }
[[object]]
name = "ball"
equation = "(x - 1)^2 + (y - 0.6)^2 + z^2 - 0.25"
bounds = { box = [[0.4, 0, -0.6], [1.6, 1.2, 0.6]] }
)toml";

bool same_bits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

/// render() makes its film without filling it (Film::Fill::unset) and relies on writing every
/// pixel of every plane it holds: each pixel here is either a miss, exactly the background with
/// alpha 0, depth +inf and no normal, or a hit, alpha 1, finite depth and a unit normal. An
/// unwritten pixel would read as zeros or as the heap's leftovers, neither of which fits.
/// Several sizes, so tiles and packets end inside the image as well as on its edge.
TEST(FilmPlanes, RenderWritesEveryPixelOfEveryPlane) {
  for (int size : {31, 64, 97}) {
    SCOPED_TRACE(size);
    std::string text = kScene;
    text.replace(text.find("width = 48"), 10, "width = " + std::to_string(size));
    text.replace(text.find("height = 32"), 11, "height = " + std::to_string(size));
    text.replace(text.find("samples = 2"), 11, "samples = 1\nbackground = [0.2, 0.3, 0.4]");
    const Scene scene = build_scene(parse_scene_text(text, "film.toml"));
    const RenderResult r = render(scene, RenderOptions{.threads = 2});
    int hits = 0, misses = 0;
    for (int y = 0; y < r.film.height(); ++y)
      for (int x = 0; x < r.film.width(); ++x) {
        const auto c = r.film.rgba(x, y);
        const auto n = r.film.normal(x, y);
        if (c[3] == 0) {
          ++misses;
          EXPECT_EQ(c[0], 0.2f) << x << "," << y;
          EXPECT_EQ(c[1], 0.3f) << x << "," << y;
          EXPECT_EQ(c[2], 0.4f) << x << "," << y;
          EXPECT_TRUE(std::isinf(r.film.depth(x, y))) << x << "," << y;
          EXPECT_EQ(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 0) << x << "," << y;
        } else {
          ++hits;
          EXPECT_EQ(c[3], 1) << x << "," << y;
          EXPECT_TRUE(std::isfinite(r.film.depth(x, y))) << x << "," << y;
          EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1, 1e-5) << x << "," << y;
        }
        EXPECT_GE(r.film.evals(x, y), 0) << x << "," << y;
      }
    EXPECT_GT(hits, size * size / 10);
    EXPECT_GT(misses, size * size / 10);
  }
}

TEST(FilmPlanes, ColourOnlyKeepsEveryColourBitAndReadsAsMisses) {
  const Scene scene = build_scene(parse_scene_text(kScene, "planes.toml"));
  const RenderResult all = render(scene, RenderOptions{.threads = 2});
  const RenderResult colour =
      render(scene, RenderOptions{.threads = 2, .planes = FilmPlanes::colour_only()});
  ASSERT_EQ(colour.film.planes(), FilmPlanes::colour_only());
  ASSERT_EQ(all.film.planes(), FilmPlanes::all());
  int differing = 0, hits = 0, worked = 0;
  for (int y = 0; y < all.film.height(); ++y) {
    for (int x = 0; x < all.film.width(); ++x) {
      if (std::memcmp(&all.film.rgba(x, y), &colour.film.rgba(x, y), sizeof(float) * 4) != 0)
        ++differing;
      // The full film has the planes; the colour-only one reads as a miss with no work.
      if (std::isfinite(all.film.depth(x, y))) ++hits;
      if (all.film.evals(x, y) > 0) ++worked;
      EXPECT_EQ(colour.film.depth(x, y), std::numeric_limits<float>::infinity());
      EXPECT_EQ(colour.film.normal(x, y), (std::array<float, 3>{0, 0, 0}));
      EXPECT_EQ(colour.film.evals(x, y), 0.0f);
      EXPECT_EQ(colour.film.unresolved(x, y), 0.0f);
      EXPECT_EQ(colour.film.steps(x, y), 0.0f);
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(hits, 0);
  EXPECT_GT(worked, 0);
  // The counters do not depend on the planes either.
  EXPECT_EQ(all.stats.eval.evals, colour.stats.eval.evals);
  EXPECT_EQ(all.stats.shadow_rays, colour.stats.shadow_rays);
  EXPECT_EQ(all.stats.hits, colour.stats.hits);
}

TEST(FilmPlanes, DepthAndNormalOnlyMatchTheFullFilm) {
  // What an EXR output asks for: depth and normal, bit for bit as in a full film.
  const Scene scene = build_scene(parse_scene_text(kScene, "planes.toml"));
  FilmPlanes exr = FilmPlanes::colour_only();
  exr.depth = exr.normal = true;
  const RenderResult all = render(scene, RenderOptions{.threads = 1});
  const RenderResult some = render(scene, RenderOptions{.threads = 2, .planes = exr});
  int differing = 0;
  for (int y = 0; y < all.film.height(); ++y)
    for (int x = 0; x < all.film.width(); ++x) {
      const auto& n = all.film.normal(x, y);
      const auto& m = some.film.normal(x, y);
      if (!same_bits(all.film.depth(x, y), some.film.depth(x, y)) || !same_bits(n[0], m[0]) ||
          !same_bits(n[1], m[1]) || !same_bits(n[2], m[2]))
        ++differing;
      EXPECT_EQ(some.film.evals(x, y), 0.0f);
    }
  EXPECT_EQ(differing, 0);
}

TEST(FilmPlanes, StereoPairKeepsThePlanesOfItsEyes) {
  Scene scene = build_scene(parse_scene_text(kScene, "planes.toml"));
  scene.desc.camera.stereo = CameraDesc::Stereo{0.2, 5, false, {}};
  const RenderResult all = render_view(scene, RenderOptions{.threads = 2});
  const RenderResult colour =
      render_view(scene, RenderOptions{.threads = 2, .planes = FilmPlanes::colour_only()});
  ASSERT_EQ(all.film.width(), 2 * scene.desc.render.width);
  EXPECT_EQ(colour.film.planes(), FilmPlanes::colour_only());
  int differing = 0, hits = 0;
  for (int y = 0; y < all.film.height(); ++y)
    for (int x = 0; x < all.film.width(); ++x) {
      if (std::memcmp(&all.film.rgba(x, y), &colour.film.rgba(x, y), sizeof(float) * 4) != 0)
        ++differing;
      if (std::isfinite(all.film.depth(x, y))) ++hits;
    }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(hits, 0);
}

/// A PNG render's film (FilmPlanes::srgb8) holds the 8-bit codes of the colour and nothing
/// else: each pixel's code is the definition's (srgb8_exact: clamp, sRGB curve, round) of the
/// linear film's colour, in linear and in display shading space, and the PNG written from it is
/// the PNG written from the linear film, byte for byte.
TEST(FilmPlanes, Srgb8FilmHoldsTheCodesOfTheLinearColour) {
  for (const char* space : {"linear", "display"}) {
    SCOPED_TRACE(space);
    std::string text = kScene;
    text.replace(text.find("samples = 2"), 11,
                 std::string("samples = 2\nshading_space = \"") + space + "\"");
    const Scene scene = build_scene(parse_scene_text(text, "planes.toml"));
    const RenderResult linear =
        render(scene, RenderOptions{.threads = 2, .planes = FilmPlanes::colour_only()});
    const RenderResult codes =
        render(scene, RenderOptions{.threads = 2, .planes = FilmPlanes::srgb8_only()});
    ASSERT_EQ(codes.film.planes(), FilmPlanes::srgb8_only());
    int differing = 0, bright = 0;
    for (int y = 0; y < linear.film.height(); ++y)
      for (int x = 0; x < linear.film.width(); ++x)
        for (int k = 0; k < 3; ++k) {
          const uint8_t code = codes.film.srgb8(x, y)[static_cast<size_t>(k)];
          if (code != srgb8_exact(linear.film.rgba(x, y)[static_cast<size_t>(k)])) ++differing;
          if (code > 128) ++bright;
        }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(bright, 0);
    EXPECT_EQ(codes.stats.hits, linear.stats.hits);
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const std::string from_linear = (dir / "zs_film_planes_linear.png").string();
    const std::string from_codes = (dir / "zs_film_planes_codes.png").string();
    write_image(from_linear, linear.film);
    write_image(from_codes, codes.film);
    EXPECT_EQ(read_file(from_linear, 1 << 20), read_file(from_codes, 1 << 20));
    std::filesystem::remove(from_linear);
    std::filesystem::remove(from_codes);
  }
}

/// With a strategy that restricts nothing once per image (march-bisect: no coherent camera
/// restriction, no shadow pencils), every evaluation and step belongs to some pixel's rays, so
/// the work planes add up to the render's counters — packets or single rays, and with the steps
/// plane alone (FilmPlanes::work(): a film with any work plane counts the work).
TEST(FilmPlanes, WorkPlanesAddUpToTheCounters) {
  SceneOverrides march;
  march.strategy = "march-bisect";
  const Scene scene = build_scene(parse_scene_text(kScene, "planes.toml"), march);
  FilmPlanes steps_only = FilmPlanes::colour_only();
  steps_only.steps = true;
  for (const PacketShape packets : {PacketShape{8, 1}, PacketShape{0, 0}})
    for (const FilmPlanes& planes : {FilmPlanes::all(), steps_only}) {
      SCOPED_TRACE(std::to_string(packets.width) + (planes.evals ? " all planes" : " steps only"));
      const RenderResult r =
          render(scene, RenderOptions{.threads = 2, .planes = planes, .packets = packets});
      double evals = 0, steps = 0;
      for (int y = 0; y < r.film.height(); ++y)
        for (int x = 0; x < r.film.width(); ++x) {
          evals += r.film.evals(x, y);
          steps += r.film.steps(x, y);
        }
      EXPECT_GT(r.stats.eval.steps, 0u);
      EXPECT_EQ(steps, static_cast<double>(r.stats.eval.steps));
      if (planes.evals) {
        EXPECT_EQ(evals, static_cast<double>(r.stats.eval.evals + r.stats.eval.gradient_evals));
      }
    }
}

}  // namespace
}  // namespace zs
