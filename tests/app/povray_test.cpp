// `zeroset povray`: what the .pov file says, not only that one was written. The polynomial
// terms are checked against the equations expanded by hand, the camera against the POV-Ray
// conventions the command documents (right-handed by a negative `right`, `angle` the horizontal
// fov), and the lights, bounds and placement against the scene.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_povray_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using Terms = std::map<std::tuple<int, int, int>, double>;

/// The `xyz(i,j,k): c` terms of the polynomial that follows the comment `// NAME`.
Terms terms_of(const std::string& pov, const std::string& name) {
  Terms terms;
  const size_t begin = pov.find("// " + name + "\npolynomial {");
  EXPECT_NE(begin, std::string::npos) << name << " in\n" << pov;
  if (begin == std::string::npos) return terms;
  const std::string body = pov.substr(begin, pov.find("sturm", begin) - begin);
  const std::regex term(R"(xyz\((\d+),(\d+),(\d+)\): ([-+0-9.eE]+))");
  for (std::sregex_iterator it(body.begin(), body.end(), term), end; it != end; ++it)
    terms[{std::stoi((*it)[1]), std::stoi((*it)[2]), std::stoi((*it)[3])}] = std::stod((*it)[4]);
  return terms;
}

void expect_terms(const Terms& got, const Terms& want, const std::string& name) {
  EXPECT_EQ(got.size(), want.size()) << name;
  for (const auto& [ijk, c] : want) {
    const auto it = got.find(ijk);
    ASSERT_NE(it, got.end()) << name << " lacks xyz(" << std::get<0>(ijk) << "," << std::get<1>(ijk)
                             << "," << std::get<2>(ijk) << ")";
    EXPECT_NEAR(it->second, c, 1e-14) << name;
  }
}

/// The three numbers of the first `<a, b, c>` after `key`.
std::vector<double> vector_after(const std::string& pov, const std::string& key) {
  const size_t at = pov.find(key);
  EXPECT_NE(at, std::string::npos) << key << " in\n" << pov;
  std::smatch m;
  const std::string rest = at == std::string::npos ? "" : pov.substr(at);
  if (!std::regex_search(rest, m, std::regex(R"(<([^,>]+), ([^,>]+), ([^,>]+)>)"))) return {0, 0, 0};
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
}

double number_after(const std::string& pov, const std::string& key) {
  const size_t at = pov.find(key);
  EXPECT_NE(at, std::string::npos) << key << " in\n" << pov;
  return at == std::string::npos ? NAN : std::stod(pov.substr(at + key.size()));
}

TEST(Povray, TinySceneBecomesItsPolynomialsCameraAndLights) {
  const Scratch s;
  const fs::path out = s.dir / "tiny.pov";
  const test::CommandResult r = test::run_shell(std::string(ZS_BINARY) + " povray " + ZS_TEST_DIR +
                                                "/scenes/tiny.toml -o " + out.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string pov = slurp(out);
  // The torus (x² + y² + z² + a)² − 4R²(x² + z²), R = 1, r = 0.3, a = R² − r² = 0.91, expanded:
  // x⁴ + y⁴ + z⁴ + 2x²y² + 2x²z² + 2y²z² + (2a − 4)(x² + z²) + 2a·y² + a².
  expect_terms(terms_of(pov, "torus"),
               {{{4, 0, 0}, 1}, {{0, 4, 0}, 1}, {{0, 0, 4}, 1}, {{2, 2, 0}, 2}, {{2, 0, 2}, 2},
                {{0, 2, 2}, 2}, {{2, 0, 0}, -2.18}, {{0, 0, 2}, -2.18}, {{0, 2, 0}, 1.82},
                {{0, 0, 0}, 0.8281}},
               "torus");
  EXPECT_NE(pov.find("// torus\npolynomial { 4,"), std::string::npos) << pov;
  // The ball x² + (y − 0.75)² + z² − 0.16 = x² + y² + z² − 1.5y + 0.4025.
  expect_terms(terms_of(pov, "ball"),
               {{{2, 0, 0}, 1}, {{0, 2, 0}, 1}, {{0, 0, 2}, 1}, {{0, 1, 0}, -1.5}, {{0, 0, 0}, 0.4025}},
               "ball");
  EXPECT_NE(pov.find("// ball\npolynomial { 2,"), std::string::npos);
  // Bounds as clipping shapes.
  const size_t box = pov.find("clipped_by { box { ");
  ASSERT_NE(box, std::string::npos) << pov;
  EXPECT_EQ(vector_after(pov.substr(box), "box"), (std::vector<double>{-1.35, -0.35, -1.35}));
  EXPECT_EQ(vector_after(pov.substr(box), ">, "), (std::vector<double>{1.35, 0.35, 1.35}));
  EXPECT_NE(pov.find("clipped_by { sphere { 0, 1.2 } }"), std::string::npos) << pov;
  // Camera: 64 × 48, vertical fov 38°, so right = −4/3 x and angle = 2·atan(tan 19° · 4/3).
  EXPECT_EQ(vector_after(pov, "location"), (std::vector<double>{0.5, 2.2, 4}));
  EXPECT_EQ(vector_after(pov, "look_at"), (std::vector<double>{0, -0.1, 0}));
  EXPECT_NEAR(number_after(pov, "right -x*"), 64.0 / 48, 1e-15);
  EXPECT_NEAR(number_after(pov, "angle "), 2 * std::atan(std::tan(19 * M_PI / 180) * 4 / 3) * 180 / M_PI, 1e-12);
  EXPECT_NE(pov.find("+W64 +H48"), std::string::npos);
  EXPECT_NE(pov.find("background { color rgb <0.1, 0.12, 0.16> }"), std::string::npos) << pov;
  // The point light where the scene puts it; the directional one far back along its direction.
  EXPECT_NE(pov.find("light_source { <2, 6, 3> color rgb <1, 1, 1> }"), std::string::npos) << pov;
  const size_t parallel = pov.find("parallel point_at <0, 0, 0>");
  ASSERT_NE(parallel, std::string::npos) << pov;
  const std::vector<double> from = vector_after(pov.substr(pov.rfind("light_source", parallel)), "light_source");
  const double d[3] = {0.6, -0.3, -1}, dn = std::sqrt(0.36 + 0.09 + 1);
  const double fn = std::sqrt(from[0] * from[0] + from[1] * from[1] + from[2] * from[2]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(from[k] / fn, -d[k] / dn, 1e-12) << k;
  EXPECT_GT(fn, 100);  // far enough that the scene's span does not matter
  // Neither object is moved: one identity placement each.
  const std::string identity = "matrix <1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0>";
  int identities = 0;
  for (size_t at = pov.find(identity); at != std::string::npos; at = pov.find(identity, at + 1)) ++identities;
  EXPECT_EQ(identities, 2) << pov;
}

TEST(Povray, PlacementAndOrthographicCameraAreCarriedOver) {
  const Scratch s;
  const fs::path scene = s.dir / "placed.toml", out = s.dir / "placed.pov";
  std::ofstream(scene) << R"toml(
[render]
width = 40
height = 20
[camera]
projection = "orthographic"
height = 3
eye = [0, 0, 5]
[[object]]
name = "egg"
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
transform = [{ scale = [2, 1, 1] }, { translate = [1, -2, 3] }]
)toml";
  const test::CommandResult r = test::run_shell(std::string(ZS_BINARY) + " povray " + scene.string() +
                                                " -o " + out.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string pov = slurp(out);
  // Scale, then translate: x ↦ (2x + 1, y − 2, z + 3), written column by column.
  EXPECT_NE(pov.find("matrix <2, 0, 0, 0, 1, 0, 0, 0, 1, 1, -2, 3>"), std::string::npos) << pov;
  EXPECT_NE(pov.find("orthographic"), std::string::npos);
  EXPECT_NEAR(number_after(pov, "up y*"), 3, 1e-15);
  EXPECT_NEAR(number_after(pov, "right -x*"), 6, 1e-15);  // height × 40/20
  // A field that is no polynomial cannot be a POV-Ray polynomial: bad input.
  std::ofstream(scene) << "[[object]]\nequation = \"sin(x) + y\"\nbounds = { sphere = 1 }\n";
  const test::CommandResult bad = test::run_shell(std::string(ZS_BINARY) + " povray " + scene.string() +
                                                  " -o " + (s.dir / "never.pov").string() + " 2>&1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("is not a polynomial of degree 2 or more"), std::string::npos) << bad.output;
  // Located at the equation (line 2, inside the quotes), not at "<input>".
  EXPECT_NE(bad.output.find(scene.string() + ":2:13: error: object 'object 1' is not"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(s.dir / "never.pov"));
  // A mesh is located at its file name.
  std::ofstream(scene) << "[[object]]\nequation = \"x^2 + y^2 + z^2 - 1\"\nbounds = { sphere = 2 }\n"
                          "[[object]]\nmesh = \"" << ZS_SOURCE_DIR << "/examples/meshes/floor.off\"\n";
  const test::CommandResult mesh = test::run_shell(std::string(ZS_BINARY) + " povray " + scene.string() +
                                                   " -o " + (s.dir / "never.pov").string() + " 2>&1");
  EXPECT_EQ(mesh.exit_code, 2) << mesh.output;
  EXPECT_NE(mesh.output.find(scene.string() + ":5:8: error: zeroset povray exports polynomial objects only"),
            std::string::npos)
      << mesh.output;
  EXPECT_EQ(mesh.output.find("<input>"), std::string::npos) << mesh.output;
  EXPECT_FALSE(fs::exists(s.dir / "never.pov"));
}

}  // namespace
}  // namespace zs
