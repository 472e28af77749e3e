#include "app/stress_cases.h"

#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <glm/mat4x4.hpp>

#include "math/transform.h"

namespace zs {
namespace {

/// "[x, y, z]" with every digit a double has (TOML reads it back exactly).
std::string vec(double x, double y, double z) { return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x, y, z); }

std::string camera(const std::string& eye, const std::string& target, double fov = 40,
                   const std::string& up = "[0, 1, 0]") {
  return fmt::format("[camera]\neye = {}\ntarget = {}\nup = {}\nfov = {}\n", eye, target, up, fov);
}

std::string ortho_camera(const std::string& eye, const std::string& target, double height) {
  return fmt::format("[camera]\neye = {}\ntarget = {}\nprojection = \"orthographic\"\nheight = {:.17g}\n",
                     eye, target, height);
}

std::string light(const std::string& position) { return fmt::format("[[light]]\nposition = {}\n", position); }

std::string object(const std::string& name, const std::string& equation, const std::string& bounds,
                   const std::string& extra = "") {
  return fmt::format("[[object]]\nname = \"{}\"\nequation = \"{}\"\nbounds = {}\n{}", name, equation,
                     bounds, extra);
}

std::string box(double lx, double ly, double lz, double hx, double hy, double hz) {
  return fmt::format("{{ box = [{}, {}] }}", vec(lx, ly, lz), vec(hx, hy, hz));
}

// The torus-and-sphere pair of the offset and scale rows: a torus about the y axis (R = s,
// r = 0.35 s) and a ball above its hole that shades part of it; everything scales with s.
std::string pair_objects(double s, const std::string& extra = "") {
  const std::string torus = fmt::format(
      "(x^2 + y^2 + z^2 + {0:.17g}^2 - {1:.17g}^2)^2 - 4*{0:.17g}^2*(x^2 + z^2)", s, 0.35 * s);
  const std::string ball = fmt::format("x^2 + (y - {:.17g})^2 + z^2 - {:.17g}^2", 0.8 * s, 0.45 * s);
  return object("torus", torus, box(-1.4 * s, -0.4 * s, -1.4 * s, 1.4 * s, 0.4 * s, 1.4 * s), extra) +
         object("ball", ball, box(-0.5 * s, 0.3 * s, -0.5 * s, 0.5 * s, 1.3 * s, 0.5 * s), extra);
}

StressCase offset_case(int exponent) {
  const double c = std::pow(10.0, exponent);
  StressCase k;
  k.id = fmt::format("offset-1e{}", exponent);
  k.group = "offset";
  k.title = fmt::format("torus + ball, scene and camera translated by 1e{} (each axis)", exponent);
  k.offset = c;
  // The eye is not on a float grid point, so rounding the ray to float shows.
  k.toml = camera(vec(c + 2.31, c + 2.97, c + 4.73), vec(c, c + 0.2, c)) + light(vec(c + 4, c + 5, c + 6)) +
           pair_objects(1, fmt::format("transform = [{{ translate = {} }}]\n", vec(c, c, c)));
  return k;
}

StressCase scale_case(int exponent) {
  const double s = std::pow(10.0, exponent);
  StressCase k;
  k.id = fmt::format("scale-1e{}", exponent);
  k.group = "scale";
  k.title = fmt::format("torus + ball with every length (equation, bounds, camera, light) × 1e{}", exponent);
  k.scale = s;
  k.toml = camera(vec(2.31 * s, 2.97 * s, 4.73 * s), vec(0, 0.2 * s, 0)) + light(vec(4 * s, 5 * s, 6 * s)) +
           pair_objects(s);
  return k;
}

StressCase simple(std::string id, std::string group, std::string title, std::string toml) {
  StressCase k;
  k.id = std::move(id);
  k.group = std::move(group);
  k.title = std::move(title);
  k.toml = std::move(toml);
  return k;
}

/// Replaces the first object's bounds by `bounds` (no scene file may write a zero-volume box).
void replace_bounds(Scene& scene, const Bounds& bounds) {
  const ImplicitObject& old = *scene.objects.at(0);
  const StrategyInfo* info = old.strategy;
  StrategyContext context;
  context.bounds_diagonal = bounds.diagonal();
  context.box_lo = bounds.lo;
  context.box_hi = bounds.hi;
  context.field = &old.field();
  context.precision = old.precision;
  std::shared_ptr<const RootFinder> finder = info->create(old.strategy_options, context);
  auto object = std::make_unique<ImplicitObject>(old.name(), old.field(), bounds, finder,
                                                 old.strategy_label());
  object->strategy = old.strategy;
  object->strategy_options = old.strategy_options;
  object->precision = old.precision;
  scene.objects[0] = std::move(object);
}

void add_mesh(Scene& scene, std::shared_ptr<const TriangleMesh> mesh, const glm::dmat4& world_from_object) {
  MeshObject m;
  m.name = "mesh";
  m.mesh = std::move(mesh);
  m.world_from_object = world_from_object;
  m.normal_to_world = normal_matrix(world_from_object);
  scene.meshes.push_back(std::move(m));
}

StressCase mesh_case(std::string id, std::string title, std::string toml, std::string reference_toml,
                     std::function<void(Scene&)> modify) {
  StressCase k = simple(std::move(id), "mesh", std::move(title), std::move(toml));
  k.reference_toml = std::move(reference_toml);
  k.modify = std::move(modify);
  k.mesh_only = true;
  return k;
}

}  // namespace

TriangleMesh sphere_mesh(int rings, int segments, double radius) {
  TriangleMesh mesh;
  // Vertices on the sphere; the poles are single vertices.
  mesh.positions.emplace_back(0.0f, static_cast<float>(radius), 0.0f);
  for (int i = 1; i < rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      mesh.positions.emplace_back(static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
                                  static_cast<float>(radius * std::cos(theta)),
                                  static_cast<float>(-radius * std::sin(theta) * std::sin(phi)));
    }
  }
  mesh.positions.emplace_back(0.0f, static_cast<float>(-radius), 0.0f);
  const auto ring = [&](int i, int j) { return static_cast<uint32_t>(1 + (i - 1) * segments + (j % segments)); };
  const auto south = static_cast<uint32_t>(mesh.positions.size() - 1);
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { mesh.indices.insert(mesh.indices.end(), {a, b, c}); };
  for (int j = 0; j < segments; ++j) {
    tri(0, ring(1, j), ring(1, j + 1));
    tri(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  }
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  return mesh;
}

TriangleMesh grid_mesh_with_junk(int n, int junk) {
  TriangleMesh mesh;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      mesh.positions.emplace_back(static_cast<float>(-1 + 2.0 * j / n), static_cast<float>(-1 + 2.0 * i / n), 0.0f);
  auto at = [n](int i, int j) { return static_cast<uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto bad = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(nan, 0.0f, 0.5f);
  mesh.positions.emplace_back(inf, -inf, 0.5f);
  mesh.positions.emplace_back(0.3f, 0.3f, nan);
  for (int k = 0; k < junk; ++k) {
    const uint32_t a = at(k % n, (7 * k) % n), b = at((k + 1) % n, (3 * k) % n);
    switch (k % 4) {
      case 0: mesh.indices.insert(mesh.indices.end(), {a, a, b}); break;            // repeated index
      case 1: mesh.indices.insert(mesh.indices.end(), {a, b, a}); break;
      case 2: mesh.indices.insert(mesh.indices.end(), {a, bad + (k / 4) % 3, b}); break;  // NaN / inf corner
      default: mesh.indices.insert(mesh.indices.end(), {bad, bad + 1, bad + 2}); break;
    }
  }
  return mesh;
}

std::vector<StressCase> stress_cases() {
  std::vector<StressCase> cases;
  for (int e = 2; e <= 8; ++e) cases.push_back(offset_case(e));
  for (int e = -6; e <= 6; e += 2) cases.push_back(scale_case(e));

  // Tangent and grazing rays. Orthographic views of W = 2m + 1 pixels with height h·(2m+1)/m
  // put the outermost pixel centres exactly at ±h/2: those rays touch the surface.
  const std::string sphere = "x^2 + y^2 + z^2 - 1";
  cases.push_back(simple("tangent-sphere", "tangent", "unit sphere, orthographic: edge rows and columns exactly tangent",
                         ortho_camera("[0, 0, 6]", "[0, 0, 0]", 2.0 * 49 / 24) +
                             object("sphere", sphere, "{ sphere = 1.5 }")));
  cases.push_back(simple("tangent-torus", "tangent", "torus seen edge-on: the top row of rays touches the tube (double roots)",
                         ortho_camera("[1, 0, 6]", "[1, 0, 0]", 0.7 * 49 / 24) +
                             object("torus", "(x^2 + y^2 + z^2 + 1 - 0.35^2)^2 - 4*(x^2 + z^2)",
                                    box(-1.4, -0.4, -1.4, 1.4, 0.4, 1.4))));
  cases.push_back(simple("silhouette-sphere", "tangent", "unit sphere in perspective: a silhouette grazed at every angle",
                         camera("[0.3, 0.2, 3.1]", "[0, 0, 0]", 45) + object("sphere", sphere, "{ sphere = 1.2 }")));
  cases.push_back(simple("asymptote-hyperbolic", "tangent", "x·y = 0.02 seen along x: rays run along the asymptotic plane y = 0",
                         camera("[6, 0.05, 0.4]", "[0, 0, 0]") +
                             object("hyperbolic", "x*y - 0.02", box(-2, -2, -2, 2, 2, 2))));
  cases.push_back(simple("axis-cylinder", "tangent", "cylinder x² + y² = 1 seen along its axis: the t² term vanishes",
                         camera("[0, 0, 6]", "[0, 0, 0]") + object("cylinder", "x^2 + y^2 - 1", box(-2, -2, -2, 2, 2, 2))));

  // Singular points: the centre pixel's ray passes through the singular point.
  cases.push_back(simple("cone-apex", "singular", "double cone x² + y² = z²: the centre ray meets the apex",
                         camera("[3, 1.3, 4]", "[0, 0, 0]") +
                             object("cone", "x^2 + y^2 - z^2", "{ sphere = 2 }")));
  cases.push_back(simple("whitney-umbrella", "singular", "Whitney umbrella x² = y²z: pinch point at the centre, a singular line",
                         camera("[3.78, 2.37, 2.6]", "[0, 0, 0]", 40, "[0, 0, 1]") +
                             "[[object]]\nsurface = \"whitney_umbrella\"\n"));
  cases.push_back(simple("cayley-node", "singular", "Cayley cubic: the centre ray meets the node (1, 1, −1)",
                         camera("[4, 3.5, 2.5]", "[1, 1, -1]") + "[[object]]\nsurface = \"cayley_cubic\"\n"));
  cases.push_back(simple("kummer-node", "singular", "Kummer quartic (μ = 1.3): the centre ray meets the node (0.8307, 0, −1)",
                         camera("[3.2, 1.9, -4.1]", "[0.830662386, 0, -1]") + "[[object]]\nsurface = \"kummer\"\n"));

  // High degree.
  for (const char* id : {"chmutov_octic", "endrass_octic", "barth_decic", "sarti_dodecic"})
    cases.push_back(simple(std::string("degree-") + id, "degree", fmt::format("catalogue surface {}", id),
                           fmt::format("[[object]]\nsurface = \"{}\"\n", id)));
  cases.push_back(simple("degree-16", "degree", "(x² + y² + z² − 1)⁸ = 10⁻³: degree 16, two shells close to a root of multiplicity 8",
                         camera("[2.31, 2.97, 4.73]", "[0, 0, 0]") +
                             object("shells", "(x^2 + y^2 + z^2 - 1)^8 - 0.001", "{ sphere = 1.6 }")));
  cases.push_back(simple("coefficients-1e12", "degree", "10¹²·(x² + y² + z² − 1) + 10⁻¹²·(x⁸ + y⁸ + z⁸): coefficients 24 decades apart",
                         camera("[2.31, 2.97, 4.73]", "[0, 0, 0]") +
                             object("sphere", "1e12*(x^2 + y^2 + z^2 - 1) + 1e-12*(x^8 + y^8 + z^8)",
                                    "{ sphere = 1.5 }")));

  // Fields that overflow or are undefined over part of the bounds.
  {
    // Orthographic along −x: every ray runs through the bounds to x = −10¹⁰, where x⁴⁰ is inf
    // in double (and beyond |x| ≈ 9 in float). The reference traces the same zero set in bounds
    // that end where it does (|x| ≤ 1), so its samples are not spread over 10¹⁰.
    const std::string view = ortho_camera("[30, 0.1, 0.2]", "[0, 0.1, 0.2]", 3);
    StressCase k = simple("overflow-x40", "undefined", "x⁴⁰ + y² + z² = 1 in bounds reaching |x| = 10¹⁰: f overflows to inf",
                          view + object("x40", "x^40 + y^2 + z^2 - 1", box(-1e10, -2, -2, 1e10, 2, 2)));
    k.reference_toml = view + object("x40", "x^40 + y^2 + z^2 - 1", box(-1.01, -2, -2, 1.01, 2, 2));
    cases.push_back(std::move(k));
  }
  cases.push_back(simple("log-negative", "undefined", "y² + z² = −log x: log of x ≤ 0 is NaN over half the bounds",
                         camera("[-3, 2, 5]", "[0, 0, 0]") +
                             object("log", "y^2 + z^2 + log(x)", box(-2, -2, -2, 2, 2, 2))));
  cases.push_back(simple("pole-1/x", "undefined", "1/x − y: a sign change across the pole x = 0 that is no root",
                         camera("[0.5, 1, 6]", "[0, 0, 0]") +
                             object("pole", "1/x - y", box(-2, -2, -2, 2, 2, 2))));
  cases.push_back(simple("sqrt-negative", "undefined", "√(1 − x² − y²) = z: NaN outside the unit cylinder",
                         camera("[2, 3, 4]", "[0, 0, 0]") +
                             object("dome", "sqrt(1 - x^2 - y^2) - z", box(-2, -2, -2, 2, 2, 2))));

  // Camera and light vectors at the edges of double (issue 21): each once normalised to NaN and
  // aborted Embree; normalised at their own scale now, they must render like any other view.
  cases.push_back(simple("eye-1e-200-from-target", "camera", "eye 1e-200 from its target, a ball at distance 4 beyond it",
                         camera("[0, 0, 1e-200]", "[0, 0, 0]", 40) + light("[2, 5, 6]") +
                             object("ball", "x^2 + y^2 + (z + 4)^2 - 1", "{ sphere = 5.2 }")));
  cases.push_back(simple("up-1e-170", "camera", "up = [1e-170, 1e-170, 0]: a cross product of 1e-170, squared below double's range",
                         camera("[0.3, 0.2, 4]", "[0, 0, 0]", 40, "[1e-170, 1e-170, 0]") + light("[2, 5, 6]") +
                             object("ball", sphere, "{ sphere = 1.2 }")));
  cases.push_back(simple("light-direction-1e-300", "camera", "a directional light [1e-300, -1e-300, -1e-300]: its squared length underflows",
                         camera("[0.3, 0.2, 4]", "[0, 0, 0]", 40) +
                             "[[light]]\ndirection = [1e-300, -1e-300, -1e-300]\n" +
                             object("ball", sphere, "{ sphere = 1.2 }")));

  // Rays starting inside.
  cases.push_back(simple("camera-inside-object", "inside", "camera inside a ball of radius 2 (f < 0 at every ray origin)",
                         camera("[0.3, 0.2, 0.5]", "[0, 0, -1]", 60) + light("[0, 1, 0]") +
                             object("ball", "x^2 + y^2 + z^2 - 4", "{ sphere = 2.5 }")));
  cases.push_back(simple("camera-inside-bounds", "inside", "camera inside a torus's bounds, outside the torus",
                         camera("[0, 0.25, 1.9]", "[0, 0, -1]", 70) +
                             object("torus", "(x^2 + y^2 + z^2 + 1 - 0.35^2)^2 - 4*(x^2 + z^2)", box(-3, -3, -3, 3, 3, 3))));
  {
    StressCase k = simple("zero-volume-bounds", "inside", "unit sphere with bounds flattened to the box z ∈ [0, 0] (set in code)",
                          camera("[0.3, 0.4, 6]", "[0, 0, 0]") + object("sphere", sphere, "{ sphere = 1.5 }"));
    k.modify = [](Scene& s) { replace_bounds(s, Bounds::box({-1.5, -1.5, 0}, {1.5, 1.5, 0})); };
    k.modify_reference = k.modify;
    cases.push_back(std::move(k));
  }
  cases.push_back(simple("empty-bounds", "inside", "unit sphere with bounds that hold none of it",
                         camera("[0.3, 0.4, 6]", "[0, 0, 0]") + object("sphere", sphere, box(1.5, 1.5, -0.5, 2.5, 2.5, 0.5))));

  // Meshes, generated here (no big files in the repository); the reference is the surface
  // they tessellate, traced as an implicit.
  const std::string view = camera("[0.3, 0.4, 3.2]", "[0, 0, 0]");
  cases.push_back(mesh_case("mesh-1e6-triangles", "unit sphere as 1,000,000 triangles (500 rings × 1000 segments)", view,
                            view + object("sphere", sphere, "{ sphere = 1.5 }"), [](Scene& s) {
                              add_mesh(s, std::make_shared<const TriangleMesh>(sphere_mesh(500, 1000, 1)), glm::dmat4(1));
                            }));
  cases.push_back(mesh_case("mesh-degenerate-nan", "grid plane with 600 degenerate triangles and NaN/inf vertices (loaded as a file is)",
                            camera("[0.4, -0.7, 2.5]", "[0, 0, 0]"),
                            camera("[0.4, -0.7, 2.5]", "[0, 0, 0]") + object("plane", "z", box(-1, -1, -0.5, 1, 1, 0.5)),
                            [](Scene& s) {
                              TriangleMesh m = grid_mesh_with_junk(40, 600);
                              finish_mesh(m, "generated grid");
                              add_mesh(s, std::make_shared<const TriangleMesh>(std::move(m)), glm::dmat4(1));
                            }));
  {
    const double r = 1e6;
    const std::string huge = camera(vec(0.3 * r, 0.4 * r, 3.2 * r), "[0, 0, 0]");
    cases.push_back(mesh_case("mesh-huge-radius", "sphere of radius 10⁶ as 20,000 triangles, seen from 3·10⁶",
                              huge, huge + object("sphere", "x^2 + y^2 + z^2 - 1e12", "{ sphere = 1.5e6 }"), [r](Scene& s) {
                                add_mesh(s, std::make_shared<const TriangleMesh>(sphere_mesh(100, 100, r)), glm::dmat4(1));
                              }));
    const double c = 1e6;
    const std::string far = camera(vec(c + 0.3, c + 0.4, c + 3.2), vec(c, c, c));
    cases.push_back(mesh_case("mesh-offset-1e6", "unit sphere as 20,000 triangles translated by 10⁶ (each axis), camera with it",
                              far,
                              far + object("sphere", sphere, "{ sphere = 1.5 }",
                                           fmt::format("transform = [{{ translate = {} }}]\n", vec(c, c, c))),
                              [c](Scene& s) {
                                add_mesh(s, std::make_shared<const TriangleMesh>(sphere_mesh(100, 100, 1)),
                                         translation(glm::dvec3(c)));
                              }));
  }
  return cases;
}

const StressCase* find_stress_case(const std::vector<StressCase>& cases, const std::string& id) {
  for (const auto& c : cases)
    if (c.id == id) return &c;
  return nullptr;
}

}  // namespace zs
