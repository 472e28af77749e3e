// Tests for scene/catalog: every entry of surfaces/ loads, compiles with its defaults, states its
// degree truly, and has bounds that hold its surface; and scene files refer to entries by id,
// with parameter overrides checked against the entry's ranges at the place they are written.
#include "scene/catalog.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "expr/expr.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

const std::string scene_path = "scene.toml";

// --- every entry ---------------------------------------------------------------------------

class CatalogEntryTest : public ::testing::TestWithParam<std::string> {};

TEST(Catalog, HasAtLeastFortyEntries) {
  const auto ids = catalog_ids();
  EXPECT_GE(ids.size(), 40u) << "catalog directory: " << catalog_dir();
  for (const char* id :
       {"sphere",           "ellipsoid",     "torus",         "double_cone",   "cayley_cubic",
        "clebsch_cubic",    "roman_surface", "kummer",        "tanglecube",    "dupin_cyclide",
        "whitney_umbrella", "hunt",          "togliatti",     "barth_sextic",  "heart",
        "klein_bottle",     "labs_septic",   "chmutov_octic", "endrass_octic", "barth_decic",
        "sarti_dodecic",    "gyroid",        "rounded_box",   "capsule",       "smooth_union"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << "missing entry " << id;
}

TEST_P(CatalogEntryTest, LoadsAndCompilesWithDefaults) {
  const CatalogEntry entry = load_catalog_entry(GetParam(), SourceLoc{"test"});
  EXPECT_EQ(entry.id, GetParam());
  EXPECT_FALSE(entry.name.empty());
  EXPECT_FALSE(entry.source.empty());
  EXPECT_NE(entry.bounds.kind, BoundsDesc::Kind::none);
  ASSERT_TRUE(entry.camera.has_value()) << "every entry recommends a camera";
  ASSERT_TRUE(entry.material.has_value()) << "every entry recommends a material";
  // Two lines: what is special about the surface.
  EXPECT_EQ(std::count(entry.description.begin(), entry.description.end(), '\n'), 1)
      << entry.description;
  EXPECT_EQ(entry.equation.loc.file, entry.path);
  const expr::Params params = resolve_params(entry);
  for (const auto& [name, param] : entry.params) EXPECT_EQ(params.at(name), param.default_value);
  for (const auto& [name, expression] : entry.derived) EXPECT_TRUE(std::isfinite(params.at(name)));
  const expr::Tape tape = expr::compile(entry.equation.value, entry.equation.loc, params);
  EXPECT_FALSE(tape.empty());
}

TEST_P(CatalogEntryTest, StatedDegreeIsTheDetectedOne) {
  const CatalogEntry entry = load_catalog_entry(GetParam(), SourceLoc{"test"});
  const expr::Tape tape =
      expr::compile(entry.equation.value, entry.equation.loc, resolve_params(entry));
  if (entry.degree) {
    EXPECT_TRUE(tape.is_polynomial());
    EXPECT_EQ(tape.degree(), *entry.degree);
  } else {
    EXPECT_FALSE(tape.is_polynomial())
        << "a polynomial of degree " << tape.degree() << " should state its degree";
  }
}

/// The point of a deterministic low-discrepancy sequence (Halton, bases 2, 3, 5) in [0, 1)^3.
glm::dvec3 halton(int i) {
  auto radical = [](int n, int base) {
    double f = 1, r = 0;
    for (; n > 0; n /= base) {
      f /= base;
      r += f * (n % base);
    }
    return r;
  };
  return {radical(i + 1, 2), radical(i + 1, 3), radical(i + 1, 5)};
}

bool inside(const BoundsDesc& b, const glm::dvec3& p, double slack) {
  if (b.kind == BoundsDesc::Kind::sphere) return glm::length(p) <= b.radius + slack;
  return glm::all(glm::lessThanEqual(b.lo - slack, p)) &&
         glm::all(glm::lessThanEqual(p, b.hi + slack));
}

// Surface points are found on lines through a region 1.5 times the bounds: sign changes of f
// between samples, refined by bisection. A root in the bounds shows the bounds hold something;
// a root outside them is allowed only where the entry says its bounds clip the surface.
TEST_P(CatalogEntryTest, SurfacePointsLieInsideTheBounds) {
  const CatalogEntry entry = load_catalog_entry(GetParam(), SourceLoc{"test"});
  const expr::Tape tape =
      expr::compile(entry.equation.value, entry.equation.loc, resolve_params(entry));
  const BoundsDesc& b = entry.bounds;
  const glm::dvec3 centre =
      b.kind == BoundsDesc::Kind::sphere ? glm::dvec3(0) : (b.lo + b.hi) / 2.0;
  const glm::dvec3 half =
      b.kind == BoundsDesc::Kind::sphere ? glm::dvec3(b.radius) : (b.hi - b.lo) / 2.0;
  const glm::dvec3 region = 1.5 * half;
  const double size = glm::length(half);
  const double slack = 1e-6 * size;

  const int lines = 240, samples = 1200;
  int roots_inside = 0, roots_outside = 0;
  glm::dvec3 first_outside(0);
  for (int i = 0; i < lines; ++i) {
    // A line through a point of the region, in a direction spread over the sphere.
    const glm::dvec3 h = halton(i);
    const glm::dvec3 through = centre + (2.0 * h - 1.0) * region * 0.8;
    const double cos_theta = 1 - 2 * (i + 0.5) / lines;
    const double phi_angle = i * 2.399963229728653;  // golden angle
    const double sin_theta = std::sqrt(1 - cos_theta * cos_theta);
    const glm::dvec3 d(sin_theta * std::cos(phi_angle), cos_theta, sin_theta * std::sin(phi_angle));
    // The segment of the line inside the region's box.
    double t0 = -1e300, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) continue;
      double ta = (centre[a] - region[a] - through[a]) / d[a];
      double tb = (centre[a] + region[a] - through[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t0 < t1)) continue;
    auto f = [&](double t) {
      const glm::dvec3 p = through + t * d;
      return tape.eval(p.x, p.y, p.z);
    };
    double ta = t0, fa = f(ta);
    for (int s = 1; s <= samples; ++s) {
      const double tb = t0 + (t1 - t0) * s / samples;
      const double fb = f(tb);
      if (std::isfinite(fa) && std::isfinite(fb) && ((fa < 0) != (fb < 0))) {
        double lo = ta, hi = tb, flo = fa;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi);
          const double fm = f(mid);
          if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        const glm::dvec3 p = through + 0.5 * (lo + hi) * d;
        if (inside(b, p, slack)) {
          ++roots_inside;
        } else {
          if (roots_outside == 0) first_outside = p;
          ++roots_outside;
        }
      }
      ta = tb;
      fa = fb;
    }
  }
  EXPECT_GT(roots_inside, 20) << "too few surface points found inside the bounds";
  if (!entry.clipped) {
    EXPECT_EQ(roots_outside, 0) << "the surface leaves the bounds (first at " << first_outside.x
                                << ", " << first_outside.y << ", " << first_outside.z
                                << "): enlarge them or set clipped = true";
  }
}

std::string id_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Surfaces, CatalogEntryTest, ::testing::ValuesIn(catalog_ids()), id_name);

// Points known in closed form to lie on a catalogue surface at its default parameters — and,
// for nodes, where the gradient vanishes too. They hold the entry's equation, parameters and
// derived values to the surface it names (a sign, a coefficient or a default gone astray moves
// them off), where the tests above only see that the entry loads and compiles.
struct KnownPoint {
  const char* id;
  glm::dvec3 p;
  bool node;  ///< a singular point: ∇f = 0 as well
  const char* why;
};

TEST(CatalogEntryValues, KnownPointsLieOnTheirSurfaces) {
  // tanglecube x⁴ − 5x² + y⁴ − 5y² + z⁴ − 5z² + 11.8 on the diagonal x = y = z = s:
  // 3(s⁴ − 5s²) + 11.8 = 0, so s² = (5 ± √(25 − 4·11.8/3))/2.
  const double s_out = std::sqrt((5 + std::sqrt(25 - 4 * 11.8 / 3)) / 2);
  const double s_in = std::sqrt((5 - std::sqrt(25 - 4 * 11.8 / 3)) / 2);
  const KnownPoint points[] = {
      {"sphere", {1, 0, 0}, false, "r = 1"},
      {"sphere", {0.6, 0, -0.8}, false, "r = 1"},
      {"torus", {1.4, 0, 0}, false, "outer equator R + r, axis y (R = 1, r = 0.4)"},
      {"torus", {0, 0, -0.6}, false, "inner equator R − r"},
      {"torus", {0, 0.4, 1}, false, "top of the tube over the core circle"},
      {"heart", {1, 0, 0}, false, "(x² + 9/4 y² + z² − 1)³ = 0 where x²z³ and y²z³ vanish"},
      {"heart", {0, 2.0 / 3, 0}, false, "9/4 y² = 1"},
      {"heart", {0, 0, -1}, false, "z = −1: (0)³ − 0 = 0"},
      {"cayley_cubic", {1, 1, -1}, true, "a node of Cayley's cubic (a = b = 1/2: x³+y³+z³+1 = (x+y+z+1)³/4)"},
      {"cayley_cubic", {-1, -1, -1}, true, "a node"},
      {"cayley_cubic", {-1, 1, 1}, true, "a node"},
      {"tanglecube", {s_out, s_out, s_out}, false, "outer crossing of the diagonal"},
      {"tanglecube", {-s_in, -s_in, -s_in}, false, "inner crossing of the diagonal"},
      // Kummer at y = 0, z = −1: the factors (1 + z ± √2 y) both vanish, so f = (x² + 1 − μ²)²:
      // a node at x = √(μ² − 1) (μ = 1.3) where a double root meets the vanishing product.
      {"kummer", {std::sqrt(1.3 * 1.3 - 1), 0, -1}, true, "a node, (x² + 1 − μ²)² = 0"},
  };
  for (const KnownPoint& k : points) {
    SCOPED_TRACE(std::string(k.id) + ": " + k.why);
    const CatalogEntry entry = load_catalog_entry(k.id, SourceLoc{"test"});
    const expr::Tape tape = expr::compile(entry.equation.value, entry.equation.loc, resolve_params(entry));
    auto f = [&](const glm::dvec3& q) { return tape.eval(q.x, q.y, q.z); };
    // The scale of f near p: its largest change over a step of 0.01.
    double scale = 0;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0);
      e[a] = 0.01;
      scale = std::max({scale, std::abs(f(k.p + e)), std::abs(f(k.p - e))});
    }
    ASSERT_GT(scale, 0);
    EXPECT_LE(std::abs(f(k.p)), 1e-12 * std::max(1.0, scale) + 1e-9 * scale) << "f = " << f(k.p);
    if (!k.node) continue;
    // ∇f = 0: central differences at h = 1e-5 are O(h²)·|f‴| ≈ 1e-10 of the scale there.
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0);
      e[a] = 1e-5;
      EXPECT_LE(std::abs(f(k.p + e) - f(k.p - e)) / 2e-5, 1e-6 * scale / 0.01) << "∂/∂x" << a;
    }
  }
}

// --- entry files ---------------------------------------------------------------------------

/// Expects parse_catalog_entry(text) to fail with `part` at line:column of the entry file.
void expect_entry_error(const std::string& text, const std::string& part, int line, int column) {
  try {
    parse_catalog_entry(text, "surfaces/test.toml", "test");
    ADD_FAILURE() << "no error; expected '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos) << e.message();
    EXPECT_EQ(e.loc().file, "surfaces/test.toml");
    EXPECT_EQ(e.loc().line, line) << e.report();
    EXPECT_EQ(e.loc().column, column) << e.report();
  }
}

const std::string minimal_entry =
    "name = \"Test\"\nequation = \"x^2 + y^2 + z^2 - r^2\"\nbounds = { sphere = 2 }\n"
    "description = \"a\\nb\"\nsource = \"here\"\n";

TEST(CatalogEntryFile, UnknownKeysAndBadValuesArePlaced) {
  expect_entry_error(minimal_entry + "degre = 2\n",
                     "unknown key 'degre' in the catalog entry "
                     "(did you mean 'degree'?)",
                     6, 1);
  expect_entry_error(minimal_entry + "[params]\nr = { default = 3, min = 0, max = 2 }\n",
                     "default 3 is outside [0, 2]", 7, 17);
  expect_entry_error(minimal_entry + "[params]\nr = { default = 1, min = 0, maxi = 2 }\n",
                     "did you mean 'max'", 7, 29);
  expect_entry_error(minimal_entry + "[params]\nr = 1\n", "expected { default", 7, 5);
  expect_entry_error(minimal_entry +
                         "[params]\nr = { default = 1, min = 0, max = 2 }\n"
                         "[derived]\ns = \"r*x\"\n",
                     "derived value 's' depends on x, y or z", 9, 6);
  expect_entry_error(minimal_entry + "[derived]\nsin = \"2\"\n", "reserved", 7, 1);
  expect_entry_error(minimal_entry + "[material]\ndiffuse = [1, -1, 0]\n", "must not be negative",
                     7, 15);
  expect_entry_error(minimal_entry + "[camera]\neye = [0, 0, 0]\n", "eye and target are the same",
                     6, 1);
}

// One material reader (scene/material_reader) for catalogue entries and scenes: the same keys
// with the same checks, and the entry's `back` a colour.
TEST(CatalogEntryFile, MaterialIsReadAsASceneMaterialIs) {
  const CatalogEntry entry = parse_catalog_entry(
      minimal_entry + "[material]\ndiffuse = [0.5, 0.25, 0]\nmodel = \"blinn-phong\"\n"
                      "ambient = [0.1, 0.1, 0.1]\nshininess = 7\nback = [0, 0, 1]\n",
      "surfaces/test.toml", "test");
  ASSERT_TRUE(entry.material && entry.back_material);
  EXPECT_EQ(entry.material->model.value, "blinn-phong");
  EXPECT_EQ(entry.back_material->model.value, "blinn-phong");
  EXPECT_EQ(entry.material->diffuse, glm::dvec3(0.5, 0.25, 0));
  EXPECT_EQ(entry.back_material->diffuse, glm::dvec3(0, 0, 1));
  EXPECT_EQ(*entry.material->ambient, glm::dvec3(0.1));
  EXPECT_EQ(entry.back_material->shininess, 7);
  expect_entry_error(minimal_entry + "[material]\nmodel = \"blin-phong\"\n",
                     "unknown shading model 'blin-phong' (did you mean 'blinn-phong'?)", 7, 9);
  const SceneDesc scene = parse_scene_text(
      "[material.m]\nmodel = \"blinn-phong\"\nshininess = 7\n", "scene.toml");
  EXPECT_EQ(scene.materials.at("m").model.value, "blinn-phong");
  EXPECT_EQ(scene.materials.at("m").model.loc.line, 2);
}

TEST(CatalogEntryFile, DerivedValuesUseParametersAndEarlierDerivedValues) {
  const CatalogEntry entry =
      parse_catalog_entry(minimal_entry +
                              "[params]\nr = { default = 1.5, min = 0.5, max = 2 }\n"
                              "[derived]\ns = \"r^2 + 1\"\nt = \"sqrt(s) * pi\"\n",
                          "surfaces/test.toml", "test");
  const expr::Params p = resolve_params(entry);
  EXPECT_DOUBLE_EQ(p.at("r"), 1.5);
  EXPECT_DOUBLE_EQ(p.at("s"), 3.25);
  EXPECT_DOUBLE_EQ(p.at("t"), std::sqrt(3.25) * M_PI);
  const expr::Params q = resolve_params(entry, {{"r", {2.0, SourceLoc{"scene.toml", 3, 9}}}});
  EXPECT_DOUBLE_EQ(q.at("s"), 5);
  EXPECT_DOUBLE_EQ(q.at("t"), std::sqrt(5.0) * M_PI);
}

TEST(CatalogEntryFile, ADerivedValueThatIsNotFiniteIsReportedAtItsExpression) {
  const CatalogEntry entry = parse_catalog_entry(
      minimal_entry +
          "[params]\nr = { default = 1, min = 0, max = 2 }\n[derived]\ns = \"1/(r - 2)\"\n",
      "surfaces/test.toml", "test");
  try {
    resolve_params(entry, {{"r", {2.0, SourceLoc{"scene.toml", 3, 9}}}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("derived value 's' of surface 'test' is inf for r = 2"),
              std::string::npos)
        << e.message();
    EXPECT_EQ(e.loc().file, "surfaces/test.toml");
    EXPECT_EQ(e.loc().line, 9);
    EXPECT_EQ(e.loc().column, 6);
  }
}

// --- scene files ---------------------------------------------------------------------------

void expect_scene_error(const std::string& text, const std::string& part, int line, int column) {
  try {
    parse_scene_text(text, scene_path);
    ADD_FAILURE() << "no error; expected '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos) << e.message();
    EXPECT_EQ(e.loc().file, scene_path);
    EXPECT_EQ(e.loc().line, line) << e.report();
    EXPECT_EQ(e.loc().column, column) << e.report();
    EXPECT_EQ(e.exit_code(), 2);
  }
}

TEST(CatalogScene, SurfaceReferenceBringsEquationParamsBoundsAndCamera) {
  const SceneDesc scene =
      parse_scene_text("[[object]]\nsurface = \"kummer\"\nparams = { mu = 1.4 }\n", scene_path);
  ASSERT_EQ(scene.objects.size(), 1u);
  const ObjectDesc& o = scene.objects[0];
  const CatalogEntry entry = load_catalog_entry("kummer", SourceLoc{});
  EXPECT_EQ(o.surface, "kummer");
  EXPECT_EQ(o.name, "kummer");
  EXPECT_EQ(o.equation.value, entry.equation.value);
  // The equation keeps its place in the entry file, so errors in it point there.
  EXPECT_EQ(o.equation.loc.file, entry.path);
  EXPECT_EQ(o.equation.loc.line, entry.equation.loc.line);
  EXPECT_EQ(o.equation.loc.column, entry.equation.loc.column);
  EXPECT_DOUBLE_EQ(o.params.at("mu").value, 1.4);
  EXPECT_EQ(o.params.at("mu").loc.file, scene_path);  // the override is where it was written
  EXPECT_EQ(o.params.at("mu").loc.line, 3);
  EXPECT_DOUBLE_EQ(o.params.at("lambda").value, (3 * 1.4 * 1.4 - 1) / (3 - 1.4 * 1.4));
  EXPECT_EQ(o.bounds.kind, entry.bounds.kind);
  EXPECT_EQ(o.bounds.radius, entry.bounds.radius);
  // No [camera]: the entry's recommended one.
  EXPECT_EQ(scene.camera.eye, entry.camera->eye);
  EXPECT_EQ(scene.camera.fov, entry.camera->fov);
  // No material named: the entry's, front and back.
  ASSERT_TRUE(o.material.has_value());
  EXPECT_EQ(o.material->value, "surface:kummer");
  ASSERT_EQ(scene.materials.count("surface:kummer"), 1u);
  EXPECT_EQ(scene.materials.at("surface:kummer").diffuse, entry.material->diffuse);
  ASSERT_TRUE(scene.materials.at("surface:kummer").back.has_value());
  EXPECT_EQ(scene.materials.count(scene.materials.at("surface:kummer").back->value), 1u);
}

TEST(CatalogScene, ObjectKeysWinOverTheEntry) {
  const SceneDesc scene = parse_scene_text(
      "[camera]\neye = [0, 0, 9]\n[material.red]\ndiffuse = [1, 0, 0]\n"
      "[[object]]\nname = \"k\"\nsurface = \"kummer\"\nbounds = { sphere = 1.5 }\n"
      "material = \"red\"\nstrategy = \"sturm\"\ntransform = { translate = [1, 0, 0] }\n",
      scene_path);
  const ObjectDesc& o = scene.objects.at(0);
  EXPECT_EQ(o.name, "k");
  EXPECT_EQ(o.bounds.radius, 1.5);
  EXPECT_EQ(o.material->value, "red");
  EXPECT_EQ(scene.materials.count("surface:kummer"), 0u);
  EXPECT_EQ(o.strategy->name.value, "sturm");
  EXPECT_EQ(o.world_from_object[3][0], 1.0);
  EXPECT_EQ(scene.camera.eye, glm::dvec3(0, 0, 9));
  EXPECT_DOUBLE_EQ(o.params.at("mu").value, 1.3);  // the default
}

TEST(CatalogScene, EntryCameraFollowsTheObjectTransform) {
  const SceneDesc scene = parse_scene_text(
      "[[object]]\nsurface = \"sphere\"\ntransform = { translate = [5, 0, 0] }\n", scene_path);
  const CatalogEntry entry = load_catalog_entry("sphere", SourceLoc{});
  EXPECT_EQ(scene.camera.target, glm::dvec3(5, 0, 0));
  EXPECT_EQ(scene.camera.eye, entry.camera->eye + glm::dvec3(5, 0, 0));
}

TEST(CatalogScene, OutOfRangeParameterIsAnErrorAtTheOverride) {
  expect_scene_error("[[object]]\nsurface = \"kummer\"\nparams = { mu = 3 }\n",
                     "parameter 'mu' of surface 'kummer' must be in [0.6, 1.7], got 3", 3, 17);
}

TEST(CatalogScene, UnknownOrDerivedParameterIsAnError) {
  expect_scene_error("[[object]]\nsurface = \"kummer\"\nparams = { mux = 1 }\n",
                     "surface 'kummer' has no parameter 'mux' (did you mean 'mu'?)", 3, 18);
  expect_scene_error("[[object]]\nsurface = \"kummer\"\nparams = { lambda = 1 }\n",
                     "'lambda' of surface 'kummer' is derived from its parameters", 3, 21);
  expect_scene_error("[[object]]\nsurface = \"hunt\"\nparams = { a = 1 }\n",
                     "surface 'hunt' has no parameters", 3, 16);
}

TEST(CatalogScene, UnknownSurfaceHasDidYouMean) {
  expect_scene_error("[[object]]\nsurface = \"kumer\"\n",
                     "unknown surface 'kumer' (did you mean 'kummer'?)", 2, 11);
  expect_scene_error("[[object]]\nsurface = \"no such thing\"\n", "unknown surface 'no such thing'",
                     2, 11);
  expect_scene_error("[[object]]\nsurface = \"../CMakeLists\"\n", "unknown surface", 2, 11);
}

TEST(CatalogScene, SurfaceAndEquationOrMeshConflict) {
  expect_scene_error("[[object]]\nsurface = \"sphere\"\nequation = \"x\"\n",
                     "give 'surface' or 'equation', not both", 3, 1);
  expect_scene_error("[[object]]\nsurfac = \"sphere\"\n", "did you mean 'surface'", 2, 1);
}

TEST(CatalogScene, AnEquationErrorPointsIntoTheEntryFile) {
  const fs::path dir = fs::temp_directory_path() / "zeroset_catalog_equation_test";
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "name = \"Bad\"\nequation = \"x^2 + y^2 + zz\"\n"
                                     "bounds = { sphere = 1 }\ndescription = \"a\\nb\"\n"
                                     "source = \"here\"\n";
  set_catalog_dir(dir.string());
  try {
    build_scene(parse_scene_text("[[object]]\nsurface = \"bad\"\n", scene_path));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("unknown variable 'zz'"), std::string::npos) << e.message();
    EXPECT_EQ(e.loc().file, (dir / "bad.toml").string());
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_EQ(e.loc().column, 25);  // at zz, inside the quotes of equation = "x^2 + y^2 + zz"
    EXPECT_EQ(e.excerpt(), "x^2 + y^2 + zz");
  }
  set_catalog_dir("");
  fs::remove_all(dir);
}

TEST(CatalogScene, CatalogDirectoryCanBeChosen) {
  const fs::path dir = fs::temp_directory_path() / "zeroset_catalog_env_test";
  fs::create_directories(dir);
  std::ofstream(dir / "blob.toml") << minimal_entry;
  set_catalog_dir(dir.string());
  const auto ids = catalog_ids();
  const SceneDesc scene = parse_scene_text("[[object]]\nsurface = \"blob\"\n", scene_path);
  set_catalog_dir("");
  fs::remove_all(dir);
  EXPECT_NE(catalog_dir(), dir.string());  // "" restores the source tree's
  EXPECT_EQ(ids, std::vector<std::string>{"blob"});
  EXPECT_EQ(scene.objects.at(0).surface, "blob");
  EXPECT_FALSE(scene.objects.at(0).surface_camera.has_value());
  EXPECT_EQ(scene.camera.eye, CameraDesc{}.eye);  // no entry camera: the default one
}

}  // namespace
}  // namespace zs
