// app/view/view_server: `zeroset view` — a loopback HTTP server (cpp-httplib) for the page in
// app/view/page: a per-run token on every request, bounded requests, range-checked values
// (app/view/view_session), frames rendered in-process (app/view/view_frames); Ctrl-C stops it.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/view/page_assets.h"
#include "app/view/view_frames.h"
#include "app/view/view_session.h"
#include "core/error.h"
#include "core/file.h"
#include "image/image_io.h"
#include "scene/catalog.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// 128 bits from the system's random device, as 32 hex digits.
std::string random_token() {
  std::random_device device;
  std::string out;
  for (int k = 0; k < 4; ++k) out += fmt::format("{:08x}", static_cast<uint32_t>(device()));
  return out;
}

/// Compares in time independent of where the strings first differ.
bool same_token(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < token.size(); ++i)
    diff |= static_cast<unsigned char>(given[i] ^ token[i]);
  return diff == 0;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string json_camera(const CameraDesc& c) {
  const nlohmann::json out = {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
                              {"target", {c.target.x, c.target.y, c.target.z}},
                              {"up", {c.up.x, c.up.y, c.up.z}}};
  return out.dump();
}

/// The explored scene, replaced when the page picks another catalogue surface.
class Session {
 public:
  explicit Session(std::shared_ptr<const ViewScene> scene) : scene_(std::move(scene)) {}
  std::shared_ptr<const ViewScene> scene() const {
    const std::lock_guard lock(mutex_);
    return scene_;
  }
  void replace(std::shared_ptr<const ViewScene> scene) {
    const std::lock_guard lock(mutex_);
    scene_ = std::move(scene);
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const ViewScene> scene_;
};

ViewQuery query_of(const httplib::Request& request) {
  ViewQuery query;
  for (const auto& [key, value] : request.params) query.emplace(key, value);
  return query;
}

/// Runs `handler`, turning refused requests into 400 with the message.
template <class Handler>
httplib::Server::Handler guarded(Handler handler) {
  return [handler](const httplib::Request& request, httplib::Response& response) {
    try {
      handler(request, response);
    } catch (const ViewRequestError& e) {
      response.status = 400;
      response.set_content(e.what(), "text/plain; charset=utf-8");
    } catch (const Error& e) {
      response.status = e.kind() == ErrorKind::input ? 400 : 500;
      response.set_content(e.report(), "text/plain; charset=utf-8");
    } catch (const std::exception& e) {
      response.status = 500;
      response.set_content(e.what(), "text/plain; charset=utf-8");
    }
  };
}

/// Where saves and renders go: the current directory, `<stem>_view.toml` / `.png`.
std::string output_path(const ViewScene& scene, const std::string& extension) {
  return (fs::current_path() / (scene.stem + "_view" + extension)).string();
}

void add_routes(httplib::Server& server, Session& session, ViewRenderer& renderer,
                const std::string& token) {
  server.Get("/", guarded([token](const httplib::Request&, httplib::Response& response) {
    std::string page(kViewPageIndexHtml);
    const std::string mark = "{{TOKEN}}";
    for (size_t at; (at = page.find(mark)) != std::string::npos;) page.replace(at, mark.size(), token);
    response.set_content(page, "text/html; charset=utf-8");
  }));
  server.Get("/view.js", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(std::string(kViewPageViewJs), "text/javascript; charset=utf-8");
  });
  server.Get("/view.css", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(std::string(kViewPageViewCss), "text/css; charset=utf-8");
  });
  server.Get("/scene", guarded([&session](const httplib::Request&, httplib::Response& response) {
    response.set_content(scene_json(*session.scene()), "application/json");
  }));
  server.Get("/camera", guarded([&session](const httplib::Request& request, httplib::Response& response) {
    const auto scene = session.scene();
    response.set_content(json_camera(read_view_request(*scene, query_of(request)).camera),
                         "application/json");
  }));
  server.Get("/frame", guarded([&session, &renderer](const httplib::Request& request,
                                                     httplib::Response& response) {
    const auto scene = session.scene();
    const ViewRequest view = read_view_request(*scene, query_of(request));
    const ViewFrame frame = renderer.frame(*scene, view);
    if (frame.superseded) {
      response.status = 409;
      response.set_content("superseded by a newer frame", "text/plain");
      return;
    }
    const CameraDesc& c = view.camera;
    response.set_header("X-Width", std::to_string(frame.width));
    response.set_header("X-Height", std::to_string(frame.height));
    response.set_header("X-Ms", fmt::format("{:.3f}", frame.figures.ms));
    response.set_header("X-Setup-Ms", fmt::format("{:.3f}", frame.figures.setup_ms));
    response.set_header("X-Mrays", fmt::format("{:.4f}", frame.figures.mrays_per_s));
    response.set_header("X-Evals-Per-Ray", fmt::format("{:.3f}", frame.figures.evals_per_ray));
    response.set_header("X-Camera", fmt::format("{},{},{},{},{},{},{},{},{}", c.eye.x, c.eye.y,
                                                c.eye.z, c.target.x, c.target.y, c.target.z,
                                                c.up.x, c.up.y, c.up.z));
    response.set_header("Cache-Control", "no-store");
    response.set_content(reinterpret_cast<const char*>(frame.rgba.data()), frame.rgba.size(),
                         "application/octet-stream");
  }));
  server.Post("/save", guarded([&session](const httplib::Request& request, httplib::Response& response) {
    const auto scene = session.scene();
    const ViewRequest view = read_view_request(*scene, query_of(request));
    const std::string text = saved_scene_text(*scene, view);
    const std::string path = output_path(*scene, ".toml");
    write_file_atomically(path, text);
    fmt::print(stderr, "zeroset view: saved {}\n", path);
    response.set_content(nlohmann::json{{"path", path}, {"toml", text}}.dump(), "application/json");
  }));
  server.Post("/render", guarded([&session, &renderer](const httplib::Request& request,
                                                       httplib::Response& response) {
    const auto scene = session.scene();
    const ViewRequest view = read_view_request(*scene, query_of(request));
    const std::string path = output_path(*scene, ".png");
    check_writable(path);
    const RenderResult result = renderer.render_full(*scene, view);
    if (result.stats.cancelled) throw ViewRequestError("the server is stopping");
    write_image(path, result.film);
    fmt::print(stderr, "zeroset view: wrote {} ({}x{}, {:.2f} s)\n", path, result.film.width(),
               result.film.height(), result.stats.seconds);
    response.set_content(nlohmann::json{{"path", path},
                                        {"width", result.film.width()},
                                        {"height", result.film.height()},
                                        {"ms", result.stats.seconds * 1e3}}.dump(),
                         "application/json");
  }));
  server.Post("/open", guarded([&session](const httplib::Request& request, httplib::Response& response) {
    // Only catalogue entries: the server reads no file but the scene's own and those it names.
    const std::string id = request.get_param_value("id");
    const std::vector<std::string> ids = catalog_ids();
    if (std::find(ids.begin(), ids.end(), id) == ids.end())
      throw ViewRequestError(fmt::format("'{}' is not a catalogue id", id));
    session.replace(std::make_shared<const ViewScene>(load_view_scene(id)));
    response.set_content(scene_json(*session.scene()), "application/json");
  }));
}

}  // namespace

int run_view(const ViewArgs& args) {
  auto scene = std::make_shared<const ViewScene>(load_view_scene(args.scene));
  if (!is_loopback(args.host))
    fmt::print(stderr, "zeroset view: warning: listening on {}, not loopback: anyone who can reach "
                       "it and has the URL's token can use this server\n", args.host);
  Session session(scene);
  ViewRenderer renderer(args.threads.value_or(0), args.tuning);
  const std::string token = random_token();

  // SIGINT and SIGTERM are taken by a thread of their own (sigwait), blocked everywhere else:
  // the server's threads inherit the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  httplib::Server server;
  // Bounded requests: bodies (the page sends none past a few bytes), slow clients timed out.
  server.set_payload_max_length(64 * 1024);
  server.set_read_timeout(5, 0);
  server.set_write_timeout(5, 0);
  server.set_keep_alive_timeout(5);
  // A page's frames over one connection: at httplib's default of 5 requests a connection, every
  // fifth frame of a drag paid for a new one.
  server.set_keep_alive_max_count(1000);
  server.new_task_queue = [] { return new httplib::ThreadPool(8); };
  server.set_pre_routing_handler([&token](const httplib::Request& request, httplib::Response& response) {
    const std::string given = request.has_param("token") ? request.get_param_value("token")
                                                         : request.get_header_value("X-Token");
    if (same_token(given, token)) return httplib::Server::HandlerResponse::Unhandled;
    response.status = 403;
    response.set_content("missing or wrong token", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  add_routes(server, session, renderer, token);

  const int port = args.port == 0 ? server.bind_to_any_port(args.host)
                                  : (server.bind_to_port(args.host, args.port) ? args.port : -1);
  if (port < 0)
    throw Error(SourceLoc{"--port"}, fmt::format("cannot listen on {}:{}", args.host, args.port));
  const std::string shown = args.host.find(':') != std::string::npos ? "[" + args.host + "]" : args.host;
  const std::string url = fmt::format("http://{}:{}/?token={}", shown, port, token);
  std::printf("zeroset view: %s\n", url.c_str());
  std::fflush(stdout);
  if (args.open) {
    // No browser or no xdg-open is fine: the URL is printed.
    const int ignored = std::system(fmt::format("xdg-open '{}' >/dev/null 2>&1 &", url).c_str());
    (void)ignored;
  }
  std::atomic<bool> signalled{false}, listening_done{false};
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    signalled = true;
    renderer.stop();  // a frame or render in flight ends at its next tile
    // stop() does nothing until the listener runs: a signal right after the URL line (before
    // listen_after_bind got going) once left the server running. Repeat until it has stopped.
    while (!listening_done) {
      server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  server.listen_after_bind();
  listening_done = true;
  // Stopped by a signal, or the listener failed: then wake the watcher with one of its signals.
  if (!signalled) pthread_kill(watcher.native_handle(), SIGTERM);
  watcher.join();
  fmt::print(stderr, "zeroset view: stopped\n");
  return 0;
}

}  // namespace zs
