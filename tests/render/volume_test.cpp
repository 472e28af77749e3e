// Volumes (render/volume): marching against closed forms — Lambert–Beer through slabs, the
// midpoint rule's known error on a quadratic density, compositing order, early termination —
// and in whole renders: a grid renders like its expression, surfaces behind a volume and shadow
// rays through one are attenuated by the analytic factor.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geom/inr_reader.h"
#include "render/integrator.h"
#include "render/volume.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

const std::vector<Light> no_lights;

/// A volume of density `expression` in the box [lo, hi] with a transfer function
/// density 0 → opacity 0, density 1 → opacity `mu`, both of colour `color`.
Volume slab(const std::string& expression, const glm::dvec3& lo, const glm::dvec3& hi, double mu,
            const glm::dvec3& color, double step) {
  Volume v("slab", expr::compile(expression, SourceLoc{"test"}), Bounds::box(lo, hi),
           TransferFunction({{0, color, 0}, {1, color, mu}}), step, glm::dmat4(1.0));
  v.jitter = false;  // the midpoint rule, whose error is known exactly
  return v;
}

TEST(VolumeMarch, ConstantSlabTransmittanceIsLambertBeer) {
  const double mu = 1.7, d = 0.8;
  const std::vector<Volume> volumes = {
      slab("1", {-1, -1, -d / 2}, {1, 1, d / 2}, mu, glm::dvec3(0), 0.013)};
  const VolumeSet set(volumes, no_lights);
  VolumeStats stats;
  // Along the axis the path is d; tilted by θ it is d / cos θ.
  EXPECT_NEAR(set.transmittance({0, 0, 5}, {0, 0, -1}, 0, 100, stats), std::exp(-mu * d), 1e-12);
  const double theta = 0.3;
  const glm::dvec3 dir(std::sin(theta), 0, -std::cos(theta));
  EXPECT_NEAR(set.march({0, 0, 2}, dir, 0, 100, stats).transmittance,
              std::exp(-mu * d / std::cos(theta)), 1e-12);
  // Every step is no longer than the step asked for: ceil(d / step) samples along the axis.
  EXPECT_EQ(stats.shadow_samples, static_cast<uint64_t>(std::ceil(d / 0.013)));
  EXPECT_EQ(stats.shadow_rays, 1u);
  EXPECT_EQ(stats.rays, 1u);
  // A ray that stops short of the slab (an opaque surface in front) sees none of it.
  EXPECT_EQ(set.transmittance({0, 0, 5}, {0, 0, -1}, 0, 4.5, stats), 1.0);
  // Half way in: half the optical depth.
  EXPECT_NEAR(set.transmittance({0, 0, 5}, {0, 0, -1}, 0, 5, stats), std::exp(-mu * d / 2), 1e-12);
}

TEST(VolumeMarch, QuadraticDensityHasTheMidpointRulesError) {
  // μ(z) = μ·(1 − z²) on [−1, 1]: ∫ = 4μ/3; the midpoint rule with steps h overestimates a
  // concave integrand's integral by exactly (b − a)·h²·|f''|/24 = μ·h²/6 (f'' is constant).
  const double mu = 2;
  for (double step : {0.1, 0.05, 0.025}) {
    const std::vector<Volume> volumes = {
        slab("1 - z^2", {-1, -1, -1}, {1, 1, 1}, mu, glm::dvec3(0), step)};
    const VolumeSet set(volumes, no_lights);
    VolumeStats stats;
    const double t = set.transmittance({0.2, 0.1, 3}, {0, 0, -1}, 0, 100, stats);
    const double h = 2 / std::ceil(2 / step);
    EXPECT_NEAR(-std::log(t), mu * (4.0 / 3 + h * h / 6), 1e-12) << "step " << step;
    // The error against Lambert–Beer's exact e^(−4μ/3) is second order in the step.
    EXPECT_NEAR(t / std::exp(-mu * 4 / 3), std::exp(-mu * h * h / 6), 1e-12);
  }
}

TEST(VolumeMarch, CompositesFrontToBack) {
  // A red slab at z ∈ [0.5, 1] and a blue one at z ∈ [−1, −0.5], each letting half through:
  // the near one's colour counts (1 − ½), the far one's ½·(1 − ½).
  const double mu = std::log(2.0) / 0.5;
  const std::vector<Volume> volumes = {
      slab("1", {-1, -1, 0.5}, {1, 1, 1}, mu, {1, 0, 0}, 0.01),
      slab("1", {-1, -1, -1}, {1, 1, -0.5}, mu, {0, 0, 1}, 0.01)};
  const VolumeSet set(volumes, no_lights);
  VolumeStats stats;
  const VolumeSegment from_front = set.march({0, 0, 3}, {0, 0, -1}, 0, 100, stats);
  EXPECT_NEAR(from_front.color.r, 0.5, 1e-12);
  EXPECT_NEAR(from_front.color.b, 0.25, 1e-12);
  EXPECT_NEAR(from_front.transmittance, 0.25, 1e-12);
  const VolumeSegment from_back = set.march({0, 0, -3}, {0, 0, 1}, 0, 100, stats);
  EXPECT_NEAR(from_back.color.r, 0.25, 1e-12);
  EXPECT_NEAR(from_back.color.b, 0.5, 1e-12);
}

TEST(VolumeMarch, OverlappingVolumesAddTheirOpacities) {
  // Two slabs overlapping on z ∈ [0, 0.5]: there μ1 + μ2, and the colour is μ-weighted.
  const std::vector<Volume> volumes = {
      slab("1", {-1, -1, 0}, {1, 1, 1}, 1.0, {1, 0, 0}, 0.02),
      slab("1", {-1, -1, -1}, {1, 1, 0.5}, 3.0, {0, 1, 0}, 0.05)};
  const VolumeSet set(volumes, no_lights);
  VolumeStats stats;
  const VolumeSegment s = set.march({0, 0, 2}, {0, 0, -1}, 0, 100, stats);
  // Optical depth: 1·0.5 (red alone) + 4·0.5 (both) + 3·1 (green alone).
  EXPECT_NEAR(s.transmittance, std::exp(-(0.5 + 2 + 3)), 1e-12);
  // Red: first alone (1 − e^−0.5), then a quarter of what the overlap absorbs.
  const double red = (1 - std::exp(-0.5)) + std::exp(-0.5) * 0.25 * (1 - std::exp(-2));
  EXPECT_NEAR(s.color.r, red, 1e-12);
}

TEST(VolumeMarch, StopsOnceNearlyOpaque) {
  const std::vector<Volume> volumes = {slab("1", {-1, -1, -1}, {1, 1, 1}, 50, {1, 1, 1}, 0.01)};
  const VolumeSet set(volumes, no_lights);
  VolumeStats stats;
  const VolumeSegment s = set.march({0, 0, 3}, {0, 0, -1}, 0, 100, stats);
  EXPECT_EQ(s.transmittance, 0);  // what lies behind is dropped
  EXPECT_EQ(stats.early_terminations, 1u);
  // α_acc passes 0.999 when 50·t > ln 1000, t ≈ 0.138: 14 of the 200 steps.
  EXPECT_EQ(stats.samples, static_cast<uint64_t>(std::ceil(std::log(1000.0) / 50 / 0.01)));
  EXPECT_GT(s.color.r, 0.999);
  EXPECT_LE(s.color.r, 1.0);
}

TEST(VolumeMarch, StepDoublingIsZeroForConstantsAndShrinksWithTheStep) {
  double previous = 0;
  for (double step : {0.2, 0.1, 0.05}) {
    const std::vector<Volume> volumes = {
        slab("0.5 + 0.5*z", {-1, -1, -1}, {1, 1, 1}, 3, {1, 0.5, 0.2}, step)};
    const VolumeSet set(volumes, no_lights);
    VolumeStats stats;
    set.march({0, 0, 3}, {0, 0, -1}, 0, 100, stats);
    EXPECT_GT(stats.doubling_max, 0);
    if (previous > 0) {
      EXPECT_LT(stats.doubling_max, 0.6 * previous) << "step " << step;
    }
    previous = stats.doubling_max;
  }
  const std::vector<Volume> constant = {slab("1", {-1, -1, -1}, {1, 1, 1}, 3, {1, 1, 1}, 0.1)};
  VolumeStats stats;
  VolumeSet(constant, no_lights).march({0, 0, 3}, {0, 0, -1}, 0, 100, stats);
  EXPECT_NEAR(stats.doubling_max, 0, 1e-12);
}

// Whole renders: eye (0, 0, 5) looking down −z, 41 × 41 pixels, one sample at each centre, so
// pixel (20, 20) looks straight down the axis.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_volume_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  RenderResult render_text(const std::string& text) const {
    return render(build_scene(parse_scene_text(text, (dir / "scene.toml").string())));
  }
};

const std::string header = R"toml(
[render]
width = 41
height = 41
samples = 1
background = [0.2, 0.4, 0.6]
[camera]
eye = [0, 0, 5]
fov = 40
)toml";

const std::string plane = R"toml(
[material.matte]
diffuse = [0.8, 0.7, 0.6]
ambient = [0, 0, 0]
[[object]]
name = "plane"
equation = "z + 1"
bounds = { box = [[-3, -3, -1.5], [3, 3, -0.5]] }
material = "matte"
)toml";

float red(const RenderResult& r, int x, int y) { return r.film.rgba(x, y)[0]; }

TEST(VolumeRender, SurfaceBehindAVolumeIsAttenuatedByTheAnalyticFactor) {
  const Scratch scratch;
  // The light comes from the side, so its shadow rays miss the slab.
  const std::string light = "[[light]]\ndirection = [-1, 0, -0.2]\n";
  const std::string fog = R"toml(
[[volume]]
density = "1"
bounds = { box = [[-0.5, -0.5, 0], [0.5, 0.5, 0.5]] }
transfer = [{ density = 1, color = [0, 0, 0], opacity = 2 }]
step = 0.01
)toml";
  const RenderResult clear = scratch.render_text(header + plane + light);
  const RenderResult foggy = scratch.render_text(header + plane + light + fog);
  ASSERT_GT(red(clear, 20, 20), 0.01f);
  // Straight down the axis the slab is 0.5 thick: e^(−2·0.5).
  EXPECT_NEAR(red(foggy, 20, 20) / red(clear, 20, 20), std::exp(-1.0), 1e-5);
  // A corner pixel's ray misses the slab: the same colour, bit for bit.
  EXPECT_EQ(red(foggy, 1, 1), red(clear, 1, 1));
  // The background seen past the slab's side is attenuated too (the ray leaves it sideways).
  EXPECT_EQ(foggy.stats.volumes.shadow_rays, 0u);
  EXPECT_GT(foggy.stats.volumes.rays, 0u);
}

TEST(VolumeRender, ShadowRaysSeeTheTransmittance) {
  const Scratch scratch;
  // The light shines along (−1, 0, −1)/√2; from the plate's centre its shadow ray crosses the
  // slab z ∈ [1, 1.2] at x ∈ [2, 2.2] over a path of 0.2·√2, while camera rays (x = 0) miss it.
  const std::string light = "[[light]]\ndirection = [-1, 0, -1]\n";
  const std::string blocker = R"toml(
[[volume]]
density = "1"
bounds = { box = [[1, -2, 1], [5, 2, 1.2]] }
transfer = [{ density = 1, color = [0, 0, 0], opacity = 3 }]
step = 0.005
)toml";
  const RenderResult lit = scratch.render_text(header + plane + light);
  const RenderResult shaded = scratch.render_text(header + plane + light + blocker);
  ASSERT_GT(red(lit, 20, 20), 0.01f);
  EXPECT_NEAR(red(shaded, 20, 20) / red(lit, 20, 20), std::exp(-3 * 0.2 * std::sqrt(2.0)), 1e-5);
  EXPECT_GT(shaded.stats.volumes.shadow_rays, 0u);
}

TEST(VolumeRender, GridRendersLikeItsExpression) {
  const Scratch scratch;
  // exp(−3r²) sampled at the voxel centres of a 40³ grid over [−1, 1]³ (cell 0.05).
  VoxelGrid grid;
  grid.nx = grid.ny = grid.nz = 40;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const glm::dvec3 p = -1.0 + 0.05 * (glm::dvec3(i, j, k) + 0.5);
        grid.values.push_back(static_cast<float>(std::exp(-3 * glm::dot(p, p))));
      }
  std::ofstream(scratch.dir / "blob.inr", std::ios::binary) << format_inr(grid);
  const std::string common = R"toml(
bounds = { box = [[-1, -1, -1], [1, 1, 1]] }
step = 0.01
transfer = [{ density = 0, color = [0.2, 0.5, 1], opacity = 0 },
            { density = 1, color = [1, 0.6, 0.2], opacity = 6 }]
)toml";
  const RenderResult from_grid =
      scratch.render_text(header + "[[volume]]\ngrid = \"blob.inr\"\n" + common);
  const RenderResult from_expression =
      scratch.render_text(header + "[[volume]]\ndensity = \"exp(-3*(x^2 + y^2 + z^2))\"\n" + common);
  double worst = 0, sum = 0;
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(from_grid.film.rgba(x, y)[c] - from_expression.film.rgba(x, y)[c]);
        worst = std::max(worst, d);
        sum += d;
      }
  // Trilinear interpolation errs by about cell²/8·|f''| ≈ 2e-3 in density.
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(sum / (41 * 41 * 3), 2e-3);
  // And the blob is there: the centre is far from the background.
  EXPECT_GT(red(from_grid, 20, 20), 0.5f);
}

TEST(VolumeRender, JitteredLitVolumesAreTheSameForAnyThreadCount) {
  const Scratch scratch;
  const std::string text = header + plane + R"toml(
[[volume]]
density = "exp(-4*abs(x^2 + y^2 + z^2 - 0.5))"
bounds = { sphere = 1.2 }
shading = "lit"
transfer = [{ density = 0.2, opacity = 0 }, { density = 1, color = [1, 0.6, 0.3], opacity = 8 }]
)toml";
  const Scene scene = build_scene(parse_scene_text(text, (scratch.dir / "scene.toml").string()));
  RenderOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const RenderResult a = render(scene, one), b = render(scene, two);
  EXPECT_EQ(a.stats.volumes.samples, b.stats.volumes.samples);
  EXPECT_GT(a.stats.volumes.samples, 0u);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) ASSERT_EQ(a.film.rgba(x, y), b.film.rgba(x, y)) << x << ", " << y;
}

TEST(VolumeRender, ASceneWithoutVolumesMarchesNothing) {
  const Scratch scratch;
  const RenderResult r = scratch.render_text(header + plane);
  EXPECT_EQ(r.stats.volumes.rays, 0u);
  EXPECT_EQ(r.stats.volumes.samples, 0u);
  EXPECT_EQ(r.stats.volumes.shadow_rays, 0u);
}

}  // namespace
}  // namespace zs
