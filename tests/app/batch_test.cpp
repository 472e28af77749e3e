// `zeroset batch` as CI runs it: the committed scenes pass against their references; a
// reference perturbed by a known amount fails with exactly the numbers that perturbation implies;
// a broken scene is an error while the others still run; --update writes atomically only what it
// lists; the JUnit XML validates against tests/app/junit.xsd (xmllint); three shards merged are the
// unsharded run; a manifest's overrides and thresholds apply, and its mistakes are located.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "batch_fixture.h"
#include "../support/run_command.h"
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using test::Batch;
using test::CommandResult;
using test::references_dir;
using test::results;
using test::run;
using test::scene;
using test::scenes_dir;
using test::slurp;
using test::source_dir;

/// Writes 8-bit RGB values (in [0, 1], multiples of 1/255) as a PNG.
void write_png(const fs::path& path, const LoadedImage& image) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()));
  out->close();
}

/// Adds `step`/255 to the red channel of the pixels in [x0, x1) × [y0, y1).
void perturb(const fs::path& png, int x0, int x1, int y0, int y1, int step) {
  LoadedImage image = read_image_values(png.string());
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      float& red = image.pixels[(static_cast<size_t>(y) * image.width + x) * image.channels];
      ASSERT_LE(red * 255 + static_cast<float>(step), 255.5f) << "the perturbation must not clip, at " << x << "," << y;
      red = (std::round(red * 255) + static_cast<float>(step)) / 255;
    }
  write_png(png, image);
}

TEST_F(Batch, CommittedScenesPassAgainstTheirReferences) {
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + scenes_dir.string() + " --references " +
                              references_dir.string() + " -o " + out.string() + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = results(out);
  EXPECT_GE(j.at("scenes").size(), 20u);
  EXPECT_EQ(j.at("counts").at("pass").get<int>() + j.at("counts").at("warn").get<int>(),
            static_cast<int>(j.at("scenes").size()));
  for (const json& s : j.at("scenes")) {
    // warn passes (a few pixels within the fail threshold): the exit code agrees.
    EXPECT_TRUE(s.at("status") == "pass" || s.at("status") == "warn")
        << s.at("name") << ": " << s.at("message");
    EXPECT_FALSE(s.at("file").get<std::string>().find("/bad/") != std::string::npos)
        << "directory mode is not recursive";
    EXPECT_TRUE(fs::exists(out / s.at("images").at("difference").get<std::string>()));
  }
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("images/reference/tiny.png"), std::string::npos);
  EXPECT_NE(html.find("images/difference/tiny.png"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "junit.xml"));
}

TEST_F(Batch, PerturbedReferenceFailsWithTheNumbersOfThePerturbation) {
  const fs::path in = scenes({"tiny", "cat_sphere_closed_form", "transform_ellipsoid"});
  const fs::path refs = references({"tiny", "cat_sphere_closed_form", "transform_ellipsoid"});
  // tiny: 10 × 10 background pixels of the red channel up by 12 steps: 100 failing pixels, max
  // error 12/255, mean error 100·12/255 over 64·48·3 channel values, PSNR from the same squares.
  perturb(refs / "tiny.png", 0, 10, 0, 10, 12);
  // transform_ellipsoid: 3 pixels up one step, under fail (2.5/255) but over warn (0.5/255).
  perturb(refs / "transform_ellipsoid.png", 0, 3, 0, 1, 1);
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + in.string() + " --references " + refs.string() + " -o " +
                              out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const json j = results(out);
  const json& tiny = scene(j, "tiny");
  EXPECT_EQ(tiny.at("status"), "fail");
  const json& c = tiny.at("compare");
  const double values = 64.0 * 48 * 3;
  EXPECT_NEAR(c.at("max_error").get<double>(), 12.0 / 255, 1e-6);
  EXPECT_NEAR(c.at("mean_error").get<double>(), 100 * 12.0 / 255 / values, 1e-9);
  EXPECT_EQ(c.at("failing_pixels").get<long>(), 100);
  EXPECT_EQ(c.at("warning_pixels").get<long>(), 100);
  EXPECT_EQ(c.at("pixels").get<long>(), 64 * 48);
  const double rms = std::sqrt(100 * (12.0 / 255) * (12.0 / 255) / values);
  EXPECT_NEAR(c.at("psnr").get<double>(), 20 * std::log10(1 / rms), 1e-3);
  EXPECT_NE(tiny.at("message").get<std::string>().find("100 of 3072 pixels"), std::string::npos)
      << tiny.at("message");

  const json& ellipsoid = scene(j, "transform_ellipsoid");
  EXPECT_EQ(ellipsoid.at("status"), "warn");
  EXPECT_EQ(ellipsoid.at("compare").at("failing_pixels").get<long>(), 0);
  EXPECT_EQ(ellipsoid.at("compare").at("warning_pixels").get<long>(), 3);
  EXPECT_NEAR(ellipsoid.at("compare").at("max_error").get<double>(), 1.0 / 255, 1e-6);
  EXPECT_EQ(scene(j, "cat_sphere_closed_form").at("status"), "pass");

  // The difference image is |result − reference| × 16 where they differ, black elsewhere.
  const LoadedImage diff = read_image_values((out / "images/difference/tiny.png").string());
  EXPECT_NEAR(diff.at(5, 5, 0), 16 * 12.0 / 255, 0.5 / 255);
  EXPECT_EQ(diff.at(5, 5, 1), 0.0f);
  EXPECT_EQ(diff.at(30, 30, 0), 0.0f);

  // A generous threshold on the command line lets the same difference pass.
  const CommandResult generous = run("batch " + in.string() + " --references " + refs.string() +
                                     " -o " + (dir_ / "generous").string() + " --fail 0.05");
  EXPECT_EQ(generous.exit_code, 0) << generous.output;
  EXPECT_EQ(scene(results(dir_ / "generous"), "tiny").at("status"), "warn");
}

TEST_F(Batch, BrokenSceneIsAnErrorWhileTheOthersRun) {
  const fs::path in = scenes({"tiny", "cat_sphere_closed_form", "cat_kummer_sturm"});
  { std::ofstream(in / "broken.toml") << "[render]\nwidth = 32\nwidht = 32\n"; }
  const fs::path refs = references({"tiny", "cat_sphere_closed_form"});  // kummer: none
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + in.string() + " --references " + refs.string() + " -o " +
                              out.string() + " --jobs 2");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const json j = results(out);
  ASSERT_EQ(j.at("scenes").size(), 4u);
  const json& broken = scene(j, "broken");
  EXPECT_EQ(broken.at("status"), "error");
  // The scene reader's own located message, as `zeroset render` prints it.
  EXPECT_NE(broken.at("message").get<std::string>().find(
                (in / "broken.toml").string() + ":3:1: error: unknown key 'widht' in [render]"),
            std::string::npos)
      << broken.at("message");
  EXPECT_EQ(scene(j, "tiny").at("status"), "pass");
  EXPECT_EQ(scene(j, "cat_sphere_closed_form").at("status"), "pass");
  EXPECT_EQ(scene(j, "cat_kummer_sturm").at("status"), "missing-reference");
  EXPECT_TRUE(fs::exists(out / "images/result/cat_kummer_sturm.png"));

  const std::string junit = slurp(out / "junit.xml");
  EXPECT_NE(junit.find("tests=\"4\" failures=\"1\" errors=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("<error message="), std::string::npos);
  EXPECT_NE(junit.find("<failure message=\"no reference image"), std::string::npos);
}

// A scene whose worker process dies (here by fault injection: SIGSEGV, as a stack overflow in a
// library would) is an error with the signal named; the others still run and results.json,
// report.html and junit.xml are written.
TEST_F(Batch, ASceneThatCrashesIsAnErrorWhileTheOthersRun) {
  const fs::path in = scenes({"tiny", "cat_sphere_closed_form"});
  const fs::path refs = references({"tiny", "cat_sphere_closed_form"});
  const fs::path out = dir_ / "out";
  const CommandResult r = run("env ZS_BATCH_CRASH_SCENE=tiny " + std::string(ZS_BINARY) +
                              " batch " + in.string() + " --references " + refs.string() +
                              " -o " + out.string() + " --jobs 2 2>&1",
                              /*with_stderr=*/false, /*prefix_binary=*/false);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const json j = results(out);
  ASSERT_EQ(j.at("scenes").size(), 2u);
  EXPECT_EQ(scene(j, "tiny").at("status"), "error");
  EXPECT_NE(scene(j, "tiny").at("message").get<std::string>().find("died of signal 11"),
            std::string::npos)
      << scene(j, "tiny").at("message");
  EXPECT_EQ(scene(j, "cat_sphere_closed_form").at("status"), "pass");
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::exists(out / "junit.xml"));
  for (const auto& entry : fs::directory_iterator(out))  // no worker file left behind
    EXPECT_EQ(entry.path().filename().string().rfind(".worker", 0), std::string::npos)
        << entry.path();
}

// A scene that would overflow toml++'s stack (a dotted key of 300 000 parts, 600 KB: 30 000
// already do under ASan) is refused by the structure bounds with its location, in a batch as in
// `zeroset render`. Without the bounds its worker dies of SIGSEGV and the batch goes on.
TEST_F(Batch, ADottedKeyOfManyPartsIsALocatedError) {
  const fs::path in = scenes({"tiny"});
  {
    std::ofstream deep(in / "deep.toml");
    deep << "[render]\nwidth = 8\n";
    for (int i = 0; i < 300000; ++i) deep << (i ? ".a" : "a");
    deep << " = 1\n";
  }
  const fs::path refs = references({"tiny"});
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + in.string() + " --references " + refs.string() + " -o " +
                              out.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const json j = results(out);
  EXPECT_NE(scene(j, "deep").at("message").get<std::string>().find(
                (in / "deep.toml").string() + ":3:1: error: a dotted key or table header of "
                                              "more than 64 parts"),
            std::string::npos)
      << scene(j, "deep").at("message");
  EXPECT_LT(scene(j, "deep").at("message").get<std::string>().size(), 400u);
  EXPECT_EQ(scene(j, "tiny").at("status"), "pass");
}

TEST_F(Batch, JUnitValidatesAgainstTheSchema) {
  if (std::system("command -v xmllint >/dev/null 2>&1") != 0)
    ZS_SKIP_OR_FAIL("xmllint (libxml2-utils, installed by scripts/setup) is missing");
  const fs::path in = scenes({"tiny", "cat_sphere_closed_form", "cat_torus_sturm"});
  { std::ofstream(in / "zz <broken> & \"quoted\".toml") << "[render]\nwidth = \"wide\"\n"; }
  const fs::path refs = references({"tiny", "cat_torus_sturm"});
  perturb(refs / "cat_torus_sturm.png", 0, 4, 0, 4, 40);
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + in.string() + " --references " + refs.string() + " -o " +
                              out.string() + " --junit " + (dir_ / "report.xml").string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const std::string xsd = (fs::path(ZS_TEST_DIR) / "app" / "junit.xsd").string();
  const auto validate = [&](const fs::path& file, std::string& said) {
    const std::string check = "xmllint --noout --schema " + xsd + " '" + file.string() + "' 2>&1";
    FILE* pipe = popen(check.c_str(), "r");
    std::array<char, 512> buffer;
    for (size_t n; (n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) said.append(buffer.data(), n);
    return pclose(pipe);
  };
  std::string said;
  EXPECT_EQ(validate(dir_ / "report.xml", said), 0) << said;
  // The schema is strict enough to fail: a misspelt attribute or a missing count is rejected.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"<testcase name=", "<testcase nmae="}, {" failures=\"2\"", ""}}) {
    std::string broken = slurp(dir_ / "report.xml");
    broken.replace(broken.find(from), from.size(), to);
    std::ofstream(dir_ / "broken.xml") << broken;
    said.clear();
    EXPECT_NE(validate(dir_ / "broken.xml", said), 0) << "accepted with " << from << " → " << to;
  }
  // Every kind of outcome is in the validated file: a pass, a failure, a missing reference and
  // an error whose name needed escaping.
  const std::string junit = slurp(dir_ / "report.xml");
  EXPECT_NE(junit.find("<testsuites name=\"zeroset batch\" tests=\"4\" failures=\"2\" errors=\"1\""),
            std::string::npos) << junit;
  EXPECT_NE(junit.find("classname=\"zeroset.batch.scenes\""), std::string::npos);
  EXPECT_NE(junit.find("type=\"fail\""), std::string::npos);
  EXPECT_NE(junit.find("type=\"missing-reference\""), std::string::npos);
  EXPECT_NE(junit.find("&lt;broken&gt; &amp; &quot;quoted&quot;"), std::string::npos);
}

TEST_F(Batch, UpdateWritesAtomicallyOnlyWhatFailedOrWasMissing) {
  const fs::path in = scenes({"tiny", "cat_sphere_closed_form", "cat_kummer_sturm"});
  const fs::path refs = references({"tiny", "cat_sphere_closed_form"});
  perturb(refs / "cat_sphere_closed_form.png", 10, 20, 10, 20, 30);
  struct stat before_tiny {}, before_sphere {};
  ASSERT_EQ(stat((refs / "tiny.png").c_str(), &before_tiny), 0);
  ASSERT_EQ(stat((refs / "cat_sphere_closed_form.png").c_str(), &before_sphere), 0);
  const std::string tiny_bytes = slurp(refs / "tiny.png");

  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + in.string() + " --references " + refs.string() + " -o " +
                                  out.string() + " --update",
                              false);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // Exactly the failing and the missing reference are listed, and nothing else is in the dir.
  EXPECT_EQ(r.output, "updated " + (refs / "cat_kummer_sturm.png").string() + "\nupdated " +
                          (refs / "cat_sphere_closed_form.png").string() + "\n");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(refs)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"cat_kummer_sturm.png", "cat_sphere_closed_form.png",
                                             "tiny.png"}));
  // The passing reference was not touched: same inode, same bytes, same mtime.
  struct stat after_tiny {}, after_sphere {};
  ASSERT_EQ(stat((refs / "tiny.png").c_str(), &after_tiny), 0);
  EXPECT_EQ(after_tiny.st_ino, before_tiny.st_ino);
  EXPECT_EQ(after_tiny.st_mtim.tv_nsec, before_tiny.st_mtim.tv_nsec);
  EXPECT_EQ(slurp(refs / "tiny.png"), tiny_bytes);
  // The failing one was replaced by a rename (a new inode), never rewritten in place.
  ASSERT_EQ(stat((refs / "cat_sphere_closed_form.png").c_str(), &after_sphere), 0);
  EXPECT_NE(after_sphere.st_ino, before_sphere.st_ino);
  EXPECT_EQ(slurp(refs / "cat_sphere_closed_form.png"),
            slurp(out / "images/result/cat_sphere_closed_form.png"));
  const json j = results(out);
  EXPECT_TRUE(scene(j, "cat_sphere_closed_form").at("updated").get<bool>());
  EXPECT_FALSE(scene(j, "tiny").at("updated").get<bool>());

  // Now everything passes against the updated references.
  const CommandResult again = run("batch " + in.string() + " --references " + refs.string() +
                                  " -o " + (dir_ / "again").string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

/// results.json with what may differ between equal runs removed: times, jobs and the shard list.
json without_times(json j) {
  j.erase("seconds");
  j.erase("jobs");
  j.erase("shards");
  for (json& s : j.at("scenes")) s.erase("render_seconds");
  return j;
}

std::string strip(const std::string& text, const std::string& pattern) {
  return std::regex_replace(text, std::regex(pattern), "");
}

TEST_F(Batch, ThreeShardsMergedEqualTheUnshardedRun) {
  const std::string common = "batch tests/scenes --references tests/references ";
  const fs::path whole = dir_ / "whole";
  // Run from the source tree with relative paths, as the README and CI do.
  fs::current_path(source_dir);
  ASSERT_EQ(run(common + "-o " + whole.string() + " --jobs 1").exit_code, 0);
  std::vector<std::string> names;
  std::string merge = "batch merge";
  size_t sharded = 0;
  for (int i = 0; i < 3; ++i) {
    const fs::path shard = dir_ / ("shard" + std::to_string(i));
    const CommandResult r =
        run(common + "-o " + shard.string() + " --jobs 2 --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const json j = results(shard);
    const size_t n = j.at("scenes").size();
    const size_t total = j.at("total_scenes").get<size_t>();
    EXPECT_TRUE(n == total / 3 || n == total / 3 + 1) << "shard " << i << " has " << n;
    sharded += n;
    for (const json& s : j.at("scenes")) names.push_back(s.at("name"));
    merge += " " + shard.string();
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end()) << "a scene in two shards";
  const fs::path merged = dir_ / "merged";
  const CommandResult m = run(merge + " -o " + merged.string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(sharded, results(whole).at("scenes").size());

  EXPECT_EQ(without_times(results(merged)), without_times(results(whole)));
  const std::string time_attribute = " time=\"[0-9.]+\"";
  EXPECT_EQ(strip(slurp(merged / "junit.xml"), time_attribute),
            strip(slurp(whole / "junit.xml"), time_attribute));
  const std::string spans = "<span class=\"(time|shards)\">[^<]*</span>";
  EXPECT_EQ(strip(slurp(merged / "report.html"), spans), strip(slurp(whole / "report.html"), spans));
  // Not `for (… : results(whole).at("scenes"))`: the json would die before the loop (the
  // temporary's lifetime is not extended through at() before C++23); TSan saw the use after free.
  const json whole_results = results(whole);
  for (const json& s : whole_results.at("scenes"))
    for (const char* kind : {"result", "reference", "difference"}) {
      const std::string image = s.at("images").at(kind);
      EXPECT_EQ(slurp(merged / image), slurp(whole / image)) << image;
    }

  // A merge missing a shard, or holding one twice, is refused.
  const CommandResult missing = run("batch merge " + (dir_ / "shard0").string() + " " +
                                    (dir_ / "shard2").string() + " -o " + (dir_ / "m2").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("shard 1/3 is missing"), std::string::npos) << missing.output;
  const CommandResult twice = run("batch merge " + (dir_ / "shard0").string() + " " +
                                  (dir_ / "shard0").string() + " -o " + (dir_ / "m3").string());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.output.find("shard 0/3 is also in"), std::string::npos) << twice.output;
}

TEST_F(Batch, ShardsAreStableAndBadShardsRefused) {
  fs::current_path(source_dir);
  const std::string common = "batch tests/scenes --references tests/references --shard 1/4 -o ";
  ASSERT_EQ(run(common + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(run(common + (dir_ / "b").string()).exit_code, 0);
  const json a = results(dir_ / "a"), b = results(dir_ / "b");
  ASSERT_EQ(a.at("scenes").size(), b.at("scenes").size());
  for (size_t i = 0; i < a.at("scenes").size(); ++i) {
    EXPECT_EQ(a.at("scenes")[i].at("name"), b.at("scenes")[i].at("name"));
    EXPECT_EQ(a.at("scenes")[i].at("index").get<int>() % 4, 1);
  }
  for (const char* bad : {"4/4", "-1/3", "1", "a/b", "0/0"}) {
    const CommandResult r = run(std::string("batch tests/scenes --references tests/references --shard ") +
                                bad + " -o " + (dir_ / "x").string());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--shard must be I/N"), std::string::npos) << r.output;
  }
}

TEST_F(Batch, ManifestOverridesAndThresholdsApply) {
  fs::create_directories(dir_ / "refs");
  fs::copy_file(references_dir / "tiny.png", dir_ / "refs" / "tiny.png");
  perturb(dir_ / "refs" / "tiny.png", 0, 10, 0, 10, 12);  // 100 pixels up 12 steps
  const fs::path manifest = dir_ / "batch.toml";
  {
    std::ofstream(manifest) << "references = \"refs\"\n"
                               "[defaults]\nsamples = 1\n\n"
                               "[[scene]]\nfile = \"" << (scenes_dir / "tiny.toml").string()
                            << "\"\nsamples = 4\nfail = 0.05\n\n"
                               "[[scene]]\nfile = \"" << (scenes_dir / "tiny.toml").string()
                            << "\"\nname = \"tiny_strict\"\nsamples = 4\n\n"
                               "[[scene]]\nfile = \"" << (scenes_dir / "cat_kummer_sturm.toml").string()
                            << "\"\nname = \"kummer_small\"\nsize = 24\nstrategy = \"interval\"\n";
  }
  fs::copy_file(dir_ / "refs" / "tiny.png", dir_ / "refs" / "tiny_strict.png");
  const fs::path out = dir_ / "out";
  const CommandResult r = run("batch " + manifest.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const json j = results(out);
  EXPECT_EQ(scene(j, "tiny").at("status"), "warn");  // within its own fail = 0.05
  EXPECT_EQ(scene(j, "tiny").at("thresholds").at("fail").get<double>(), 0.05);
  EXPECT_EQ(scene(j, "tiny_strict").at("status"), "fail");
  EXPECT_EQ(scene(j, "tiny_strict").at("compare").at("failing_pixels").get<long>(), 100);
  const json& kummer = scene(j, "kummer_small");
  EXPECT_EQ(kummer.at("status"), "missing-reference");
  EXPECT_EQ(kummer.at("width").get<int>(), 24);
  EXPECT_EQ(kummer.at("height").get<int>(), 24);
}

TEST_F(Batch, ManifestMistakesAreLocated) {
  const fs::path manifest = dir_ / "bad.toml";
  std::ofstream(manifest) << "[[scene]]\nfile = \"a.toml\"\n\n[[scene]]\nfile = \"b.toml\"\nfial = 0.1\n";
  CommandResult r = run("batch " + manifest.string() + " --references " + dir_.string() + " -o " +
                        (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(manifest.string() + ":6:1: error: unknown key 'fial'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("did you mean 'fail'"), std::string::npos) << r.output;

  std::ofstream(manifest) << "[[scene]]\nfile = \"a.toml\"\nstrategy = \"strum\"\n";
  r = run("batch " + manifest.string() + " --references " + dir_.string() + " -o " +
          (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(manifest.string() + ":3:13: error: unknown strategy 'strum'"),
            std::string::npos) << r.output;

  std::ofstream(manifest) << "[[scene]]\nfile = \"a.toml\"\n";
  r = run("batch " + manifest.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--references: error: give the references directory"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace zs
