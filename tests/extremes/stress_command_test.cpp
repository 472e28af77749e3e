// `zeroset stress`: the command writes both files whole, with a cell for each strategy and
// precision asked for, and the numbers in them are the right ones — the reference's hit count
// against the closed form, no mismatch where none can be, the work each strategy did — and it
// names an unknown case as bad input (exit code 2).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace zs {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const int status = std::system((std::string(ZS_BINARY) + " " + arguments + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StressCommand, WritesTheTableAsMarkdownAndJson) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_stress_" + std::to_string(getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run("stress --case tangent-sphere,pole-1/x --strategies sturm,march-bisect --size 15 -o " + dir.string()), 0);
  const std::string md = slurp(dir / "stress.md"), json = slurp(dir / "stress.json");
  EXPECT_NE(md.find("| case | sturm | march-bisect |"), std::string::npos) << md;
  EXPECT_NE(md.find("## float"), std::string::npos);
  EXPECT_NE(md.find("## double"), std::string::npos);
  EXPECT_NE(md.find("| `tangent-sphere` |"), std::string::npos);
  // sturm cannot serve 1/x: the cell says so instead of a number.
  EXPECT_NE(json.find("\"strategy\": \"sturm\", \"precision\": \"double\", \"error\": \"object 'pole': strategy 'sturm' needs a polynomial"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"id\": \"pole-1/x\""), std::string::npos);

  const nlohmann::json table = nlohmann::json::parse(json);
  ASSERT_EQ(table["size"], 15);
  ASSERT_EQ(table["cases"].size(), 2u);
  const nlohmann::json& sphere = table["cases"][0];
  ASSERT_EQ(sphere["id"], "tangent-sphere");
  // The unit sphere seen orthographically through a window 2·49/24 high (app/stress_cases): at
  // 15 pixels, centres (i − 7)·h with h = 98/(24·15), and a centre is a hit when it lies inside
  // the unit disc. None lies on the circle at this size (no tangent pixels).
  const double h = 98.0 / (24 * 15);
  int inside = 0, on_circle = 0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) {
      const double r2 = ((i - 7) * (i - 7) + (j - 7) * (j - 7)) * h * h;
      if (std::abs(r2 - 1) < 1e-9) ++on_circle;
      else if (r2 < 1) ++inside;
    }
  EXPECT_EQ(inside, 45);
  EXPECT_EQ(sphere["reference"]["hits"], inside);
  EXPECT_EQ(sphere["reference"]["tangent_pixels"], on_circle);
  ASSERT_EQ(sphere["cells"].size(), 4u);  // two strategies × float, double
  std::map<std::string, double> evals_per_ray;
  for (const nlohmann::json& cell : sphere["cells"]) {
    const std::string label = cell["strategy"].get<std::string>() + " " + cell["precision"].get<std::string>();
    EXPECT_TRUE(cell["error"].is_null()) << label;
    EXPECT_EQ(cell["pixels"], 225) << label;
    EXPECT_EQ(cell["compared"], 225) << label;
    EXPECT_EQ(cell["false_hits"], 0) << label;
    EXPECT_EQ(cell["false_misses"], 0) << label;
    EXPECT_EQ(cell["nonfinite_pixels"], 0) << label;
    evals_per_ray[label] = cell["evals_per_ray"];
  }
  // Sturm restricts each ray by the coherent camera (no evaluation of f on most rays); the march
  // samples every ray's span, in float without brick culling many times more.
  EXPECT_LT(evals_per_ray["sturm double"], 1);
  EXPECT_GT(evals_per_ray["march-bisect double"], 5);
  EXPECT_GT(evals_per_ray["march-bisect float"], evals_per_ray["march-bisect double"]);

  // 1/x − y changes sign across the pole x = 0 without a root: the march must not report one.
  const nlohmann::json& pole = table["cases"][1];
  ASSERT_EQ(pole["id"], "pole-1/x");
  for (const nlohmann::json& cell : pole["cells"]) {
    if (cell["strategy"] == "sturm") {
      EXPECT_FALSE(cell["error"].is_null());
      continue;
    }
    EXPECT_EQ(cell["false_hits"], 0) << cell["precision"];
    EXPECT_EQ(cell["false_misses"], 0) << cell["precision"];
    EXPECT_EQ(cell["compared"].get<int>() + cell["tangent_pixels"].get<int>(), 225) << cell["precision"];
  }
  fs::remove_all(dir);
}

TEST(StressCommand, UnknownCaseIsBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_stress_bad_" + std::to_string(getpid()));
  EXPECT_EQ(run("stress --case tangent-sphre -o " + dir.string()), 2);
  EXPECT_EQ(run("stress --strategies sturn -o " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / "stress.md"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
