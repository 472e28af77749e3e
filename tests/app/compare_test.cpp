// `zeroset compare` on a small scene: every report file is written, and the numbers hang
// together — the reference strategy measured against itself has no error at all, and a coarser
// step costs fewer evaluations, by the ratio the step lengths give.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/compare_report.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const int status = std::system((std::string(ZS_BINARY) + " " + arguments + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fmt_circle(double cx, double cy) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "<circle cx=\"%.1f\" cy=\"%.1f\"", cx, cy);
  return buffer;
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
  // The images of a run are top-aligned: a heat map with its colour bar is taller than the
  // image beside it, and inline images would line up at their bottoms.
  EXPECT_NE(html.find(".run img{image-rendering:pixelated;width:200px;margin:2px;vertical-align:top}"),
            std::string::npos);
  EXPECT_NE(html.find("align-items:flex-start"), std::string::npos);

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

/// The numbers of `cls` ticks ("tick-x" or "tick-y") in `svg`, and the y of each circle.
std::vector<std::string> ticks(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  const std::regex tick("class=\"" + cls + "\"[^>]*>([^<]*)<");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tick); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

TEST(Compare, ParetoAxesAreLogarithmicWithTicksAtPowersOfTen) {
  // Three runs: 2, 20 and 200 ms; 0, 5 and 120 hit mismatches; depth errors 0, 3e-7, 4e-5.
  std::vector<CompareRun> runs(3);
  const double ms[] = {2, 20, 200}, depth[] = {0, 3e-7, 4e-5};
  const long misses[] = {0, 5, 120};
  for (int i = 0; i < 3; ++i) {
    runs[i].label = "run" + std::to_string(i);
    runs[i].median_seconds = ms[i] / 1e3;
    runs[i].metrics.false_misses = misses[i];
    runs[i].metrics.depth_error_max = depth[i];
  }
  const std::string svg = pareto_svg(runs);
  // Time: the decades 1 … 1000 around 2 … 200, in both panels.
  const std::vector<std::string> x = ticks(svg, "tick-x");
  EXPECT_EQ(x, (std::vector<std::string>{"1", "10", "100", "1000", "1", "10", "100", "1000"}));
  // Mismatches 1 … 1000 (counts start at 1), depth error 1e-7 … 1e-4: every tick a power of
  // ten above 0, a real log axis. Zero errors have a band of their own, labelled 0 once a panel.
  const std::vector<std::string> y = ticks(svg, "tick-y");
  EXPECT_EQ(y, (std::vector<std::string>{"1", "10", "100", "1000", "1e-7", "1e-6", "1e-5", "1e-4"}));
  for (const std::string& t : y) EXPECT_GT(std::stod(t), 0) << t;
  size_t zeros = 0;
  for (size_t at = svg.find("class=\"zero\""); at != std::string::npos; at = svg.find("class=\"zero\"", at + 1))
    ++zeros;
  EXPECT_EQ(zeros, 2u);
  EXPECT_EQ(svg.find("(log)"), std::string::npos);
  // Where the points sit: log10 of 20 ms is halfway between 1 and 1000 on the 326-pixel axis
  // from x = 64 (1/3 of the way), 5 mismatches at log10(5)/3 of the 214-pixel axis above
  // y = 30 + 214.
  const double cx = 64 + std::log10(20.0) / 3 * 326, cy = 30 + 214 - std::log10(5.0) / 3 * 214;
  EXPECT_NE(svg.find(fmt_circle(cx, cy)), std::string::npos) << fmt_circle(cx, cy) << "\n" << svg;
}

TEST(Compare, UnknownStrategyIsAnInputError) {
  EXPECT_EQ(run("compare " + std::string(ZS_TEST_DIR) +
                "/scenes/tiny.toml --strategies march-bisekt -o /tmp/zeroset_never"),
            2);
}

}  // namespace
}  // namespace zs
