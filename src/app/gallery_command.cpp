// `zeroset gallery`: every catalog surface (or the ones named) rendered with its own camera in one
// look, then a labelled contact sheet and a self-contained index.html (issue 6).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "app/commands.h"
#include "app/gallery_page.h"
#include "core/error.h"
#include "core/file.h"
#include "core/text.h"
#include "expr/expr.h"
#include "image/image_backend.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "roots/root_finder.h"
#include "scene/catalog.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

constexpr int gallery_samples = 4;
constexpr int thumbnail_size = 256;  ///< embedded in the page
constexpr int sheet_tile = 192;      ///< contact sheet cell, image part
constexpr int sheet_label = 24;      ///< contact sheet cell, label band under the image
constexpr int sheet_gap = 8;
/// The highest degree the gallery gives to sturm by default: beyond it Sturm sequences get long
/// and interval arithmetic is the faster exact choice.
constexpr int sturm_max_degree = 16;

/// The look of examples/default.toml: background, gold outside, slate inside.
constexpr std::string_view look = R"toml(
[material.gold]
diffuse = [0.85, 0.58, 0.2]
specular = [0.6, 0.55, 0.45]
shininess = 50
back = "slate"

[material.slate]
diffuse = [0.22, 0.36, 0.62]
specular = [0.3, 0.3, 0.35]
shininess = 30
)toml";

/// The two lights of examples/default.toml, as directions towards the light in the frame of its
/// camera (right, up, back towards the eye); the gallery turns them with each entry's camera so
/// every surface is lit the same way whatever its scale (directional: no position to misplace).
constexpr double key_light[3] = {0.122, 0.355, 0.927};
constexpr double fill_light[3] = {-0.957, 0.286, -0.04};

std::string vec_toml(const glm::dvec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

/// The scene text rendering catalog entry `entry` in the gallery's look.
std::string gallery_scene(const CatalogEntry& entry, int size) {
  const CameraDesc camera = entry.camera.value_or(CameraDesc{});
  glm::dvec3 back = camera.eye - camera.target;
  back = glm::length(back) > 0 ? glm::normalize(back) : glm::dvec3(0, 0, 1);
  glm::dvec3 right = glm::cross(camera.up, back);
  if (glm::length(right) < 1e-9) right = glm::cross(glm::dvec3(1, 0, 0), back);  // up ∥ view
  right = glm::normalize(right);
  const glm::dvec3 up = glm::cross(back, right);
  auto toward = [&](const double (&c)[3]) { return -(c[0] * right + c[1] * up + c[2] * back); };
  std::string text = fmt::format(
      "[render]\nwidth = {0}\nheight = {0}\nsamples = {1}\nbackground = [0.02, 0.025, 0.035]\n\n"
      "[[light]]\ndirection = {2}\ncolor = [0.85, 0.8, 0.75]\n\n"
      "[[light]]\ndirection = {3}\ncolor = [0.35, 0.42, 0.55]\n{4}\n"
      "[[object]]\nsurface = \"{5}\"\n",
      size, gallery_samples, vec_toml(toward(key_light)), vec_toml(toward(fill_light)), look,
      entry.id);
  if (!entry.material) text += "material = \"gold\"\n";
  return text;
}

/// sturm for polynomials it serves up to degree 16, interval otherwise: both exact, both fast.
std::string default_strategy(const expr::Tape& field) {
  if (field.is_polynomial() && field.degree() <= sturm_max_degree) {
    const StrategyInfo* sturm = find_strategy("sturm");
    if (sturm && sturm->cannot_serve(field).empty()) return "sturm";
  }
  return "interval";
}

/// The PNG bytes of `film` at n×n: written beside the gallery, read back, removed.
std::string thumbnail_png(const Film& film, int n, const fs::path& dir, const std::string& id) {
  const fs::path path = dir / fmt::format(".thumbnail-{}.png", id);
  write_image(path.string(), image_backend().resized(film, n));
  std::string bytes = read_file(path.string(), kMaxImageFileBytes);
  std::error_code ignored;
  fs::remove(path, ignored);
  return bytes;
}

/// The mosaic of every surface, name under each, failed ones as dark red tiles.
void write_contact_sheet(const std::string& path, const std::vector<GalleryItem>& items,
                         const std::vector<Film>& films) {
  const int n = static_cast<int>(items.size());
  ContactSheetLayout layout;
  layout.tile = sheet_tile;
  layout.label = sheet_label;
  layout.gap = sheet_gap;
  layout.columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  for (int i = 0; i < n; ++i) {
    const std::string name = items[i].entry.name.empty() ? items[i].entry.id : items[i].entry.name;
    layout.tiles.push_back(items[i].error.empty() ? &films[i] : nullptr);
    layout.labels.push_back(items[i].error.empty() ? name : name + " (failed)");
  }
  write_image(path, image_backend().contact_sheet(layout));
}

/// The ids to render: those named (unknown ones are an input error with a "did you mean"),
/// each once, in the order given; all of the catalog when none is named.
std::vector<std::string> wanted_ids(const std::vector<std::string>& named) {
  const std::vector<std::string> all = catalog_ids();
  if (named.empty()) return all;
  std::vector<std::string> ids;
  std::set<std::string> seen;
  for (size_t i = 0; i < named.size(); ++i) {
    if (std::find(all.begin(), all.end(), named[i]) == all.end())
      load_catalog_entry(named[i], SourceLoc{fmt::format("gallery entry {}", i + 1)});  // throws
    if (seen.insert(named[i]).second) ids.push_back(named[i]);
  }
  return ids;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int run_gallery(const GalleryArgs& args) {
  preload_image_backend();  // OpenImageIO loads in the background (image/image_backend.h)
  const auto gallery_start = std::chrono::steady_clock::now();
  if (args.size < 8 || args.size > 8192)
    fail(SourceLoc{"--size"}, fmt::format("--size must be in [8, 8192], got {}", args.size));
  if (args.strategy && !find_strategy(*args.strategy))
    fail(SourceLoc{"--strategy"}, fmt::format("unknown strategy '{}'{}", *args.strategy,
                                              did_you_mean(*args.strategy, strategy_names())));
  const std::vector<std::string> ids = wanted_ids(args.entries);
  const fs::path dir(args.output);
  fs::create_directories(dir);
  check_writable((dir / "contact_sheet.png").string());

  std::vector<GalleryItem> items;
  std::vector<Film> films;
  int threads = 0;
  for (size_t i = 0; i < ids.size(); ++i) {
    GalleryItem item;
    item.entry.id = ids[i];
    item.entry.name = ids[i];
    item.image = ids[i] + ".png";
    Film film;
    const auto start = std::chrono::steady_clock::now();
    try {
      item.entry = load_catalog_entry(ids[i], SourceLoc{"gallery"});
      const SceneDesc desc =
          parse_scene_text(gallery_scene(item.entry, args.size), "gallery:" + ids[i]);
      const ObjectDesc& object = desc.objects.at(0);
      expr::Params params;
      for (const auto& [name, value] : object.params) params[name] = value.value;
      const expr::Tape field = expr::compile(object.equation.value, object.equation.loc, params);
      item.degree = field.is_polynomial() ? field.degree() : -1;
      SceneOverrides overrides;
      overrides.strategy = args.strategy.value_or(default_strategy(field));
      item.strategy = *overrides.strategy;
      apply_tuning(args.tuning, overrides);
      const Scene scene = build_scene(desc, overrides);
      item.strategy = scene.objects.at(0)->strategy_label();
      RenderOptions options{.threads = args.threads.value_or(0)};
      apply_tuning(args.tuning, options);
      RenderResult result = render(scene, options);
      threads = result.stats.threads;
      item.seconds = seconds_since(start);
      write_image((dir / item.image).string(), result.film);
      item.thumbnail_png = thumbnail_png(result.film, std::min(args.size, thumbnail_size), dir,
                                         ids[i]);
      film = std::move(result.film);
    } catch (const Error& e) {
      item.error = e.report();
    } catch (const std::exception& e) {
      item.error = e.what();
    }
    if (item.error.empty())
      std::fprintf(stderr, "gallery: [%zu/%zu] %-24s %6.2f s  %s\n", i + 1, ids.size(),
                   ids[i].c_str(), item.seconds, item.strategy.c_str());
    else
      std::fprintf(stderr, "gallery: [%zu/%zu] %s failed: %s\n", i + 1, ids.size(), ids[i].c_str(),
                   item.error.c_str());
    items.push_back(std::move(item));
    films.push_back(std::move(film));
  }

  write_contact_sheet((dir / "contact_sheet.png").string(), items, films);
  GallerySetup setup;
  setup.size = args.size;
  setup.samples = gallery_samples;
  setup.threads = threads;
  setup.seconds = seconds_since(gallery_start);
  write_file_atomically((dir / "index.html").string(), gallery_page(items, setup));

  const auto failed = std::count_if(items.begin(), items.end(),
                                    [](const GalleryItem& item) { return !item.error.empty(); });
  std::fprintf(stderr, "gallery: %zu surface(s) in %.1f s → %s%s\n", items.size(), setup.seconds,
               (dir / "index.html").string().c_str(),
               failed ? fmt::format(", {} failed", failed).c_str() : "");
  return failed ? 1 : 0;
}

}  // namespace zs
