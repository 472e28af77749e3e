// `zeroset view` as the page talks to it: the binary started on port 0 with --no-open, spoken to
// over HTTP (cpp-httplib's client). Every request without the run's token is refused (403), bad
// values are refused with a message naming them (400), the scene saved from a view renders with
// `zeroset render` to the frame's very bytes, a newer frame cancels the one in flight, and
// SIGTERM stops the server cleanly.
#include <signal.h>
#include <sys/types.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "../support/run_command.h"
#include "app/view/view_frames.h"
#include "image/image_io.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// A running `zeroset view`, stopped by SIGTERM when the test ends.
class ViewServer {
 public:
  explicit ViewServer(const std::string& scene, const fs::path& dir) {
    fs::create_directories(dir);
    // The shell prints its pid and becomes `timeout`, which passes SIGTERM on to zeroset and
    // exits as it does; a server that will not stop is killed after 120 s instead of hanging
    // the suite.
    const std::string command = "cd '" + dir.string() + "' && sh -c 'echo $$; exec timeout -s KILL 120 " +
                                std::string(ZS_BINARY) + " view " + scene +
                                " --no-open --port 0 2>view.log'";
    pipe_ = popen(command.c_str(), "r");
    char line[512];
    if (pipe_ && std::fgets(line, sizeof line, pipe_)) pid_ = std::stoi(line);
    if (pipe_ && std::fgets(line, sizeof line, pipe_)) banner_ = line;
    const std::string prefix = "zeroset view: http://127.0.0.1:";
    if (banner_.rfind(prefix, 0) == 0) {
      port_ = std::stoi(banner_.substr(prefix.size()));
      token_ = banner_.substr(banner_.find("token=") + 6);
      while (!token_.empty() && (token_.back() == '\n' || token_.back() == '\r')) token_.pop_back();
    }
  }
  ~ViewServer() { stop(); }

  /// SIGTERM, then the exit code (−1 when it died by a signal).
  int stop() {
    if (!pipe_) return exit_code_;
    if (pid_ > 0) kill(pid_, SIGTERM);
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return exit_code_;
  }

  const std::string& banner() const { return banner_; }
  const std::string& token() const { return token_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  /// `path?query&token=…`.
  std::string with_token(const std::string& path, const std::string& query = "") const {
    return path + "?" + query + (query.empty() ? "" : "&") + "token=" + token_;
  }

 private:
  FILE* pipe_ = nullptr;
  int pid_ = -1, port_ = 0, exit_code_ = -1;
  std::string banner_, token_;
};

fs::path test_dir(const std::string& name) {
  return fs::temp_directory_path() / ("zeroset_view_" + name + "_" + std::to_string(getpid()));
}

TEST(View, PrintsOneLineWithA128BitToken) {
  ViewServer server("kummer", test_dir("banner"));
  ASSERT_EQ(server.token().size(), 32u) << server.banner();
  EXPECT_EQ(server.token().find_first_not_of("0123456789abcdef"), std::string::npos);
  ViewServer other("kummer", test_dir("banner2"));
  EXPECT_NE(server.token(), other.token());
}

TEST(View, EveryRequestWithoutTheTokenIs403) {
  ViewServer server("kummer", test_dir("token"));
  ASSERT_FALSE(server.token().empty()) << server.banner();
  httplib::Client c = server.client();
  std::string wrong = server.token();
  wrong.back() = wrong.back() == '0' ? '1' : '0';
  for (const std::string path : {"/", "/scene", "/frame", "/view.js", "/camera"}) {
    auto missing = c.Get(path.c_str());
    ASSERT_TRUE(missing) << path;
    EXPECT_EQ(missing->status, 403) << path;
    auto bad = c.Get((path + "?token=" + wrong).c_str());
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->status, 403) << path;
  }
  for (const std::string path : {"/save", "/render", "/open"}) {
    auto r = c.Post(path.c_str(), "", "text/plain");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << path;
  }
  // The token in the query or in the X-Token header.
  auto by_query = c.Get(server.with_token("/scene").c_str());
  ASSERT_TRUE(by_query);
  EXPECT_EQ(by_query->status, 200);
  auto by_header = c.Get("/scene", httplib::Headers{{"X-Token", server.token()}});
  ASSERT_TRUE(by_header);
  EXPECT_EQ(by_header->status, 200);
  const nlohmann::json scene = nlohmann::json::parse(by_header->body);
  ASSERT_EQ(scene["params"].size(), 1u);
  EXPECT_EQ(scene["params"][0]["name"], "mu");
  EXPECT_EQ(scene["params"][0]["min"], 0.6);
  EXPECT_EQ(scene["params"][0]["max"], 1.7);
  // A polynomial catalogue entry opens with the default exact strategy.
  EXPECT_EQ(scene["strategy"], "sturm");
}

TEST(View, BadValuesAre400WithAMessage) {
  ViewServer server("kummer", test_dir("bad"));
  httplib::Client c = server.client();
  const std::pair<std::string, std::string> cases[] = {
      {"p.mu=1.75", "'p.mu' must be in [0.6, 1.7], got 1.75"},
      {"p.mu=0.5", "'p.mu' must be in [0.6, 1.7], got 0.5"},
      {"p.nu=1", "the scene has no parameter 'nu'"},
      {"width=0", "'width' must be in [1, 4096], got 0"},
      {"samples=65", "'samples' must be in [1, 64], got 65"},
      {"width=1e9", "'width' must be in [1, 4096]"},
      {"eye=1,2", "'eye' takes 3 comma-separated numbers"},
      {"eye=nan,0,1", "'eye' must be a finite number, got 'nan'"},
      {"eye=0,0,0&target=0,0,0", "the eye must not be at the target"},
      {"eye=0,5,0&target=0,0,0&up=0,1,0", "up must not be parallel to the view"},
      {"zoom=0", "'zoom' must be in [0.01, 100], got 0"},
      {"strategy=sturn", "unknown strategy 'sturn' (did you mean 'sturm'?)"},
      {"heat=cost", "'heat' must be none, evals or error"},
      {"shadows=maybe", "'shadows' must be 0 or 1"},
      {"colour=red", "unknown request parameter 'colour'"},
  };
  for (const auto& [query, message] : cases) {
    auto r = c.Get(server.with_token("/frame", query).c_str());
    ASSERT_TRUE(r) << query;
    EXPECT_EQ(r->status, 400) << query;
    EXPECT_NE(r->body.find(message), std::string::npos) << query << ": " << r->body;
  }
  // A strategy that cannot serve the surface is refused when the scene is built: gyroid is not
  // a polynomial, sturm serves polynomials only.
  auto open = c.Post(server.with_token("/open", "id=gyroid").c_str(), "", "text/plain");
  ASSERT_TRUE(open);
  ASSERT_EQ(open->status, 200) << open->body;
  auto refused = c.Get(server.with_token("/frame", "strategy=sturm&width=8&height=8").c_str());
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  EXPECT_NE(refused->body.find("sturm"), std::string::npos) << refused->body;
  // Only catalogue ids open: no file of the client's choosing is read.
  auto file = c.Post(server.with_token("/open", "id=/etc/passwd").c_str(), "", "text/plain");
  ASSERT_TRUE(file);
  EXPECT_EQ(file->status, 400);
  EXPECT_EQ(server.stop(), 0);
}

/// The frame's RGBA against a PNG's 8-bit RGB, byte for byte.
void expect_same_pixels(const std::string& rgba, int w, int h, const fs::path& png) {
  const LoadedImage image = read_image_values(png.string());
  ASSERT_EQ(image.width, w);
  ASSERT_EQ(image.height, h);
  ASSERT_EQ(rgba.size(), static_cast<size_t>(w) * h * 4);
  int differing = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const int file = static_cast<int>(std::lround(image.at(x, y, c) * 255));
        const int view = static_cast<unsigned char>(rgba[(static_cast<size_t>(y) * w + x) * 4 + c]);
        differing += file != view;
      }
  EXPECT_EQ(differing, 0) << "of " << w * h * 3 << " channel values";
}

/// A frame after another of the same objects (`objects`: parameters, strategy, shadows), so the
/// built scene is reused with the new camera and size (`view`), saved, rendered by `zeroset
/// render`: the same bytes.
void check_saved_scene(const std::string& scene, const std::string& objects,
                       const std::string& view, const std::string& name) {
  const fs::path dir = test_dir(name);
  ViewServer server(scene, dir);
  httplib::Client c = server.client();
  const std::string view_query = objects + (objects.empty() ? "" : "&") + view;
  auto first = c.Get(server.with_token("/frame", objects + (objects.empty() ? "" : "&") +
                                                     "width=40&height=30").c_str());
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  auto frame = c.Get(server.with_token("/frame", view_query).c_str());
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->status, 200) << frame->body;
  const int w = std::stoi(frame->get_header_value("X-Width"));
  const int h = std::stoi(frame->get_header_value("X-Height"));
  auto saved = c.Post(server.with_token("/save", view_query).c_str(), "", "text/plain");
  ASSERT_TRUE(saved);
  ASSERT_EQ(saved->status, 200) << saved->body;
  const std::string path = nlohmann::json::parse(saved->body)["path"];
  ASSERT_TRUE(fs::exists(path)) << path;
  const fs::path png = dir / "rendered.png";
  const test::CommandResult r = test::run_shell(std::string(ZS_BINARY) + " render " + path +
                                                " -o " + png.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_pixels(frame->body, w, h, png);
  fs::remove_all(dir);
}

TEST(View, SavedSceneRendersTheFramesPixels) {
  // Catalogue surface, its default strategy (sturm: coherent restrictions and pencils; a camera
  // turned by the trackball, the default lights following the camera), a parameter moved, a
  // non-square frame with 2 samples.
  check_saved_scene("kummer", "p.mu=1.1", "width=48&height=36&samples=2&turn=0.1,0,0.4,0.3", "save1");
  // Another strategy (march-bisect: bricks), no shadows, panned and zoomed.
  check_saved_scene("kummer", "strategy=march-bisect&shadows=0",
                    "width=41&height=29&pan=0.2,-0.1&zoom=0.8", "save2");
  // A scene file with its own lights and materials.
  check_saved_scene(std::string(ZS_SOURCE_DIR) + "/examples/default.toml", "",
                    "width=32&height=32&turn=0,0,-0.5,0.2", "save3");
}

TEST(View, APolynomialOpensWithSturmAndOthersWithTheirOwnStrategy) {
  // The default exact strategy for a polynomial catalogue entry; a SURFER file keeps the exact
  // one its import names (descartes, SURFER's method), a scene file its own, a non-polynomial
  // entry the scene default.
  const std::pair<std::string, std::string> cases[] = {
      {"kummer", "sturm"},
      {std::string(ZS_SOURCE_DIR) + "/tests/scene/jsurf_gallery/fantasy_dingdong.jsurf", "descartes"},
      {std::string(ZS_SOURCE_DIR) + "/examples/default.toml", "march-bisect"},
      {"gyroid", "march-bisect"},
  };
  int k = 0;
  for (const auto& [scene, strategy] : cases) {
    ViewServer server(scene, test_dir("opens" + std::to_string(k++)));
    httplib::Client c = server.client();
    auto r = c.Get(server.with_token("/scene").c_str());
    ASSERT_TRUE(r) << scene;
    ASSERT_EQ(r->status, 200) << scene;
    EXPECT_EQ(nlohmann::json::parse(r->body)["strategy"], strategy) << scene;
  }
}

TEST(View, ANewFrameCancelsTheOneInFlight) {
  ViewServer server("kummer", test_dir("cancel"));
  httplib::Client slow_client = server.client(), fast_client = server.client();
  const auto start = std::chrono::steady_clock::now();
  auto slow = std::async(std::launch::async, [&] {
    return slow_client.Get(server.with_token("/frame", "width=2048&height=2048&samples=16").c_str());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto fast = fast_client.Get(server.with_token("/frame", "width=16&height=16").c_str());
  ASSERT_TRUE(fast);
  EXPECT_EQ(fast->status, 200);
  auto cancelled = slow.get();
  ASSERT_TRUE(cancelled);
  EXPECT_EQ(cancelled->status, 409) << "the big frame was not cancelled";
  // 2048² at 16 samples takes minutes here; cancelled, both answers come in seconds.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30);
}

TEST(View, HeatMapsColourByCostAndByErrorClass) {
  ViewServer server("kummer", test_dir("heat"));
  httplib::Client c = server.client();
  const std::string size = "width=40&height=40";
  auto shaded = c.Get(server.with_token("/frame", size).c_str());
  auto evals = c.Get(server.with_token("/frame", size + "&heat=evals").c_str());
  auto error = c.Get(server.with_token("/frame", size + "&heat=error").c_str());
  ASSERT_TRUE(shaded && evals && error);
  ASSERT_EQ(shaded->status, 200);
  ASSERT_EQ(evals->status, 200) << evals->body;
  ASSERT_EQ(error->status, 200) << error->body;
  ASSERT_EQ(error->body.size(), 40u * 40u * 4u);
  EXPECT_NE(evals->body, shaded->body);
  auto pixel = [](const std::string& rgba, int x, int y) {
    const size_t i = (static_cast<size_t>(y) * 40 + x) * 4;
    return std::array<int, 3>{static_cast<unsigned char>(rgba[i]), static_cast<unsigned char>(rgba[i + 1]),
                              static_cast<unsigned char>(rgba[i + 2])};
  };
  // compare's mask colours, linear → 8-bit sRGB by IEC 61966-2-1 (all above the linear segment).
  auto code = [](double linear) { return static_cast<int>(std::lround(255 * (1.055 * std::pow(linear, 1 / 2.4) - 0.055))); };
  auto colour = [&](double r, double g, double b) { return std::array<int, 3>{code(r), code(g), code(b)}; };
  const auto both_miss = colour(0.005, 0.005, 0.005), false_miss = colour(0.8, 0.04, 0.04),
             false_hit = colour(0.04, 0.13, 1.0), tangent = colour(1.0, 0.6, 0.03);
  // A corner misses in both renders.
  EXPECT_EQ(pixel(error->body, 0, 0), both_miss);
  // The centre hits the surface in both: a colour of the depth-error scale, no mask colour.
  const auto centre = pixel(error->body, 20, 20);
  for (const auto& mask : {both_miss, false_miss, false_hit, tangent}) EXPECT_NE(centre, mask);
  EXPECT_NE(centre, pixel(shaded->body, 20, 20));
}

TEST(View, CoarseFramesTakeTheFasterWayOfBrickSpans) {
  const long small = 128 * 128, large = 512 * 512;
  CoarseSpansChoice choice;
  // Below 256² samples never: their fixed cost exceeds what a small frame's rays save.
  EXPECT_FALSE(choice.next(small).spans);
  EXPECT_FALSE(choice.next(small).probe);
  EXPECT_FALSE(choice.next(CoarseSpansChoice::kMinSamples - 1).spans);
  // From there the first frame is a probe: the spans, a share of its tiles without them.
  CoarseSpansChoice::Way way = choice.next(large);
  ASSERT_TRUE(way.spans);
  ASSERT_TRUE(way.probe);
  choice.record_probe(181, 114);
  // Then the faster way, probed again after probe_every − 1 frames.
  int with = 0;
  for (int frame = 1; frame < CoarseSpansChoice::probe_every; ++frame) {
    way = choice.next(large);
    EXPECT_FALSE(way.probe) << frame;
    with += way.spans;
    choice.record(true, 110 + frame % 3);
  }
  EXPECT_EQ(with, CoarseSpansChoice::probe_every - 1);
  ASSERT_TRUE(choice.next(large).probe);
  choice.record_probe(90, 112);  // without now faster: the load or the view changed
  way = choice.next(large);
  EXPECT_FALSE(way.spans);
  EXPECT_FALSE(way.probe);
  choice.record(false, 92);
  EXPECT_FALSE(choice.next(large).spans);
  EXPECT_FALSE(choice.next(small).spans);
  // A surface whose spans cost more than they save (clebsch_cubic at 512², session 11).
  CoarseSpansChoice other;
  ASSERT_TRUE(other.next(large).probe);
  other.record_probe(127, 285);
  EXPECT_FALSE(other.next(large).spans);
}

TEST(View, ProbesOfAClearlySlowerWayOfBrickSpansSpaceOut) {
  // Each probe that finds the faster way clearly faster doubles the frames to the next, up to
  // max_probe_every.
  const long large = 512 * 512;
  CoarseSpansChoice choice;
  ASSERT_TRUE(choice.next(large).probe);
  choice.record_probe(130, 50);  // the first measures of both ways
  // Frames with the faster way (spans) until the next probe; the probe's estimate without.
  auto frames_to_probe = [&](double without_ms) {
    int frames = 0;
    while (!choice.next(large).probe) {
      EXPECT_TRUE(choice.next(large).spans);
      choice.record(true, 50);
      if (++frames > 4 * CoarseSpansChoice::max_probe_every) return -1;
    }
    choice.record_probe(without_ms, 50);
    return frames;
  };
  const int first = CoarseSpansChoice::probe_every - 1;
  EXPECT_EQ(frames_to_probe(130), first);
  EXPECT_EQ(frames_to_probe(130), 2 * first + 1);  // 63: the interval doubled to 64
  EXPECT_EQ(frames_to_probe(130), 127);
  EXPECT_EQ(frames_to_probe(130), 255);
  EXPECT_EQ(frames_to_probe(130), CoarseSpansChoice::max_probe_every - 1);
  EXPECT_EQ(frames_to_probe(130), CoarseSpansChoice::max_probe_every - 1);  // no further
  // A probe within the margin (55 against 50: the two ways close) measures again soon.
  EXPECT_EQ(frames_to_probe(55), CoarseSpansChoice::max_probe_every - 1);
  EXPECT_EQ(choice.probe_interval(), CoarseSpansChoice::probe_every);
  EXPECT_EQ(frames_to_probe(130), first);
  EXPECT_EQ(choice.probe_interval(), 2 * CoarseSpansChoice::probe_every);
  // A probe that finds the other way faster, clearly or not, changes the choice and starts
  // again from probe_every.
  EXPECT_EQ(frames_to_probe(20), 2 * first + 1);
  EXPECT_FALSE(choice.next(large).spans);
  EXPECT_EQ(choice.probe_interval(), CoarseSpansChoice::probe_every);
}

TEST(View, AFrameThatChangesTheChoiceOfBrickSpansProbesAtOnce) {
  // Probes spaced out to 256 frames; then one frame with spans (the faster way) comes out slower
  // than the last estimate without (the machine's load): the next frame probes both ways again,
  // rather than render whole frames without spans on an estimate 256 frames old.
  const long large = 512 * 512;
  CoarseSpansChoice choice;
  ASSERT_TRUE(choice.next(large).probe);
  choice.record_probe(130, 50);
  for (int probes = 0; probes < 3; ++probes) {
    while (!choice.next(large).probe) choice.record(true, 50);
    choice.record_probe(130, 50);
  }
  ASSERT_EQ(choice.probe_interval(), 8 * CoarseSpansChoice::probe_every);
  ASSERT_TRUE(choice.next(large).spans);
  ASSERT_FALSE(choice.next(large).probe);
  choice.record(true, 140);
  EXPECT_TRUE(choice.next(large).probe);
  EXPECT_TRUE(choice.next(large).spans);  // the frame alone chose nothing
  EXPECT_EQ(choice.probe_interval(), CoarseSpansChoice::probe_every);
  // The load passed: the probe finds spans still clearly faster, so the interval doubles
  // from probe_every.
  choice.record_probe(130, 50);
  auto frames_with_spans = [&] {
    int with = 0;
    while (!choice.next(large).probe && with < 1000) {
      EXPECT_TRUE(choice.next(large).spans);
      ++with;
      choice.record(true, 50);
    }
    return with;
  };
  EXPECT_EQ(frames_with_spans(), 2 * CoarseSpansChoice::probe_every - 1);
  // Again a slow frame, and this time the probe finds the way without spans faster: the choice
  // changes, and the next probe comes after probe_every frames.
  choice.record_probe(130, 50);
  ASSERT_FALSE(choice.next(large).probe);
  choice.record(true, 140);
  ASSERT_TRUE(choice.next(large).probe);
  choice.record_probe(100, 120);
  EXPECT_FALSE(choice.next(large).spans);
  EXPECT_EQ(choice.probe_interval(), CoarseSpansChoice::probe_every);
  int without = 0;
  while (!choice.next(large).probe && without < 1000) {
    ++without;
    choice.record(false, 100);
  }
  EXPECT_EQ(without, CoarseSpansChoice::probe_every - 1);
}

TEST(View, AProbeFrameEstimatesBothWaysFromItsTiles) {
  // 8 tiles without the spans took 4 ms each, 56 with them 1 ms: a frame all without would
  // have taken 4 times one all with; the pixel loop (24 ms) shared out so, the setup (3 ms) to
  // the way with spans, less the spans' build (2 ms) to the way without.
  RenderStats stats;
  stats.seconds = 0.024;
  stats.setup_seconds = 0.003;
  stats.spans_setup_seconds = 0.002;
  stats.probe.tiles[0] = 8;
  stats.probe.tiles[1] = 56;
  stats.probe.seconds[0] = 8 * 0.004;
  stats.probe.seconds[1] = 56 * 0.001;
  const auto estimate = probe_estimate(stats);
  ASSERT_TRUE(estimate);
  // 64 tiles: 88 ms of tile time over a 24 ms loop; all without 256 ms, all with 64 ms.
  EXPECT_NEAR(estimate->without_ms, 1 + 24.0 / 88 * 256, 1e-9);
  EXPECT_NEAR(estimate->with_ms, 3 + 24.0 / 88 * 64, 1e-9);
  // No tile of one kind (no probe asked for, or a frame of one tile): no estimate.
  stats.probe.tiles[0] = 0;
  stats.probe.seconds[0] = 0;
  EXPECT_FALSE(probe_estimate(stats));
}

TEST(View, SigtermStopsCleanly) {
  const fs::path dir = test_dir("stop");
  ViewServer server("kummer", dir);
  ASSERT_FALSE(server.token().empty());
  EXPECT_EQ(server.stop(), 0);
  std::FILE* log = std::fopen((dir / "view.log").c_str(), "r");
  ASSERT_TRUE(log);
  char text[4096] = {};
  const size_t n = std::fread(text, 1, sizeof text - 1, log);
  std::fclose(log);
  EXPECT_NE(std::string(text, n).find("zeroset view: stopped"), std::string::npos);
  fs::remove_all(dir);
}

TEST(View, UnknownSceneIsALocatedInputError) {
  const test::CommandResult r = test::run_shell(std::string(ZS_BINARY) + " view kumer --no-open 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("did you mean 'kummer'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace zs
