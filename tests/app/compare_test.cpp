// `zeroset compare` on a small scene: every report file is written, and the numbers hang
// together — the reference strategy measured against itself has no error at all, and a coarser
// step costs fewer evaluations, by the ratio the step lengths give.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

TEST(Compare, WritesEveryFileAndTheReferenceMatchesItself) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_compare_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  ASSERT_EQ(run("compare " + scene + " --strategies march-bisect --reference march-bisect "
                "--sweep step=0.01,0.03 --repeat 2 --width 40 --height 30 -o " + dir.string()),
            0);
  for (const char* f : {"report.md", "report.csv", "report.json", "report.html", "pareto.svg",
                        "reference.png", "march-bisect_step_0.03.png", "march-bisect_step_0.01.png",
                        "march-bisect_step_0.03_evals.png", "march-bisect_step_0.03_depth_error.png",
                        "march-bisect_step_0.03_mismatch.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // A march samples its span once per step: three times the step, a third of the samples.
  // Bisection from a step-wide bracket down to the tolerance costs log2(step/tolerance), about
  // 22 halvings either way (1.6 more for the coarse step), and does not shrink; so fewer
  // evaluations, by a ratio between 1.5 and 3 (2.0 on this scene at 40 × 30).
  const std::string sweep_json = slurp(dir / "report.json");
  auto evaluations = [&](const std::string& run) {
    const size_t at = sweep_json.find("\"run\": \"" + run + "\"");
    EXPECT_NE(at, std::string::npos) << run << " in\n" << sweep_json;
    const std::string key = "\"evaluations\": ";
    const size_t value = sweep_json.find(key, at);
    return at == std::string::npos || value == std::string::npos ? 0.0
                                                                   : std::stod(sweep_json.substr(value + key.size()));
  };
  const double fine = evaluations("march-bisect step=0.01"), coarse = evaluations("march-bisect step=0.03");
  EXPECT_GT(coarse, 0);
  EXPECT_LT(coarse, fine / 1.5) << "fine " << fine << ", coarse " << coarse;
  EXPECT_GT(coarse, fine / 3) << "fine " << fine << ", coarse " << coarse;
  const std::string html = slurp(dir / "report.html");
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // self-contained
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(slurp(dir / "pareto.svg").find("<polyline"), std::string::npos);

  // The reference run again (no sweep: the same strategy and options) has zero error.
  const fs::path self = dir / "self";
  ASSERT_EQ(run("compare " + scene + " --strategies march-bisect --reference march-bisect "
                "--repeat 1 --width 40 --height 30 -o " + self.string()),
            0);
  const std::string json = slurp(self / "report.json");
  for (const char* zero : {"\"false_misses\": 0", "\"false_hits\": 0", "\"tangent_mismatches\": 0",
                           "\"depth_error_max\": 0", "\"psnr_db\": null"})
    EXPECT_NE(json.find(zero), std::string::npos) << zero << " in\n" << json;
  EXPECT_NE(slurp(self / "report.csv").find("march-bisect"), std::string::npos);
  fs::remove_all(dir);
}

// `--reference long-double`: the extremes suite's independent tracer. The exact strategy agrees
// with it on every pixel away from tangent contacts, to within its tolerance in depth, while a
// march whose step (0.5) is longer than the torus tube (0.6 across) misses hits it has.
TEST(Compare, LongDoubleReference) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_compare_ld_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  ASSERT_EQ(run("compare " + scene + " --strategies sturm,march-bisect --sweep step=0.5 "
                "--reference long-double --repeat 1 --width 64 --height 48 -o " + dir.string()),
            0);
  const std::string csv = slurp(dir / "report.csv");
  const std::string md = slurp(dir / "report.md");
  EXPECT_NE(md.find("Reference: `long-double`, the extremes suite's tracer"), std::string::npos) << md;
  // report.csv: run, strategy, error, times…, false misses (column 10), false hits (11), …,
  // depth err max (14).
  auto row = [&](const std::string& label) {
    std::vector<std::string> cells;
    const size_t at = csv.find("\n\"" + label + "\",");
    EXPECT_NE(at, std::string::npos) << label << " in\n" << csv;
    if (at == std::string::npos) return cells;
    std::stringstream line(csv.substr(at + 1, csv.find('\n', at + 1) - at - 1));
    for (std::string cell; std::getline(line, cell, ',');)
      cells.push_back(cell.size() >= 2 && cell.front() == '"' ? cell.substr(1, cell.size() - 2) : cell);
    return cells;
  };
  const auto sturm = row("sturm");
  ASSERT_GE(sturm.size(), 14u);
  EXPECT_EQ(sturm[9], "0");
  EXPECT_EQ(sturm[10], "0");
  EXPECT_LT(std::stod(sturm[13]), 1e-6);
  const auto coarse = row("march-bisect step=0.5");
  ASSERT_GE(coarse.size(), 14u);
  EXPECT_GT(std::stoi(coarse[9]), 0);

  // It traces implicit objects only.
  EXPECT_EQ(run("compare " + std::string(ZS_TEST_DIR) + "/scenes/mesh_floor_ball.toml --strategies sturm "
                "--reference long-double -o " + (dir / "mesh").string()),
            2);
  fs::remove_all(dir);
}

TEST(Compare, UnknownStrategyIsAnInputError) {
  EXPECT_EQ(run("compare " + std::string(ZS_TEST_DIR) +
                "/scenes/tiny.toml --strategies march-bisekt -o /tmp/zeroset_never"),
            2);
}

}  // namespace
}  // namespace zs
