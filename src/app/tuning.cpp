// app/tuning: parsing the speed switches one way for both sources, and handing them on.
#include "app/tuning.h"

#include <cctype>
#include <charconv>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "geom/bricks.h"
#include "render/integrator.h"
#include "scene/catalog.h"
#include "scene/scene.h"

namespace zs {
namespace {

[[noreturn]] void bad_value(std::string_view key, std::string_view value, const std::string& where,
                            std::string_view expected) {
  fail(SourceLoc{where}, fmt::format("{}={}: expected {}", key, value, expected));
}

/// A whole decimal int, nothing before or after it.
std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// on | off, and 1 | 0 as the variables were always written.
bool parse_switch(std::string_view key, std::string_view value, const std::string& where) {
  if (value == "on" || value == "1") return true;
  if (value == "off" || value == "0") return false;
  bad_value(key, value, where, "on or off");
}

Tuning::Block parse_packets(std::string_view key, std::string_view value, const std::string& where) {
  if (value == "off" || value == "0") return {};
  const size_t x = value.find('x');
  const auto w = x == std::string_view::npos ? std::nullopt : parse_int(value.substr(0, x));
  const auto h = x == std::string_view::npos ? std::nullopt : parse_int(value.substr(x + 1));
  const int lanes = w && h ? *w * *h : 0;
  if (!w || !h || *w < 1 || *h < 1 || !(lanes == 2 || lanes == 4 || lanes == 8))
    bad_value(key, value, where, "off or WxH with W·H = 2, 4 or 8 pixels (e.g. 8x1, 4x2)");
  return {*w, *h};
}

/// auto: the strategy's choice (nullopt); else BrickGrid's powers of two, 0 for none.
std::optional<int> parse_bricks(std::string_view key, std::string_view value, const std::string& where) {
  if (value == "auto") return std::nullopt;
  const auto n = parse_int(value);
  if (!n || *n < 0 || *n > BrickGrid::max_resolution || (*n & (*n - 1)) != 0)
    bad_value(key, value, where,
              fmt::format("auto, 0 (off) or a power of two 1 … {}", BrickGrid::max_resolution));
  return *n;
}

std::string parse_text(std::string_view key, std::string_view value, const std::string& where,
                       std::string_view expected) {
  if (value.empty()) bad_value(key, value, where, expected);
  return std::string(value);
}

std::string environment_name(const std::string& key) {
  std::string name = "ZS_";
  for (char c : key) name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

const char* on_off(bool on) { return on ? "\"on\"" : "\"off\""; }

}  // namespace

const std::vector<std::string>& tuning_keys() {
  static const std::vector<std::string> keys{"packets",    "packet_shadows", "coherent",
                                             "coherent_shadows", "root_hints", "bricks",
                                             "brick_spans", "wide", "traversal", "embree_config", "catalog_dir"};
  return keys;
}

void set_tuning(Tuning& t, std::string_view key, std::string_view value, const std::string& where) {
  if (key == "packets") t.packets = parse_packets(key, value, where);
  else if (key == "packet_shadows") t.packet_shadows = parse_switch(key, value, where);
  else if (key == "coherent") t.coherent = parse_switch(key, value, where);
  else if (key == "coherent_shadows") t.coherent_shadows = parse_switch(key, value, where);
  else if (key == "root_hints") t.root_hints = parse_switch(key, value, where);
  else if (key == "bricks") t.bricks = parse_bricks(key, value, where);
  else if (key == "brick_spans") t.brick_spans = parse_switch(key, value, where);
  else if (key == "wide") t.wide = parse_switch(key, value, where);
  else if (key == "traversal") {
    if (value != "auto" && value != "embree")
      bad_value(key, value, where, "auto (implicit objects outside Embree where they are few) or embree");
    t.embree_implicits = value == "embree";
  } else if (key == "embree_config")
    t.embree_config = parse_text(key, value, where, "an Embree configuration, e.g. isa=avx2");
  else if (key == "catalog_dir") t.catalog_dir = parse_text(key, value, where, "a directory");
  else
    fail(SourceLoc{where}, fmt::format("unknown tuning key '{}'{}; the keys are {}", key,
                                       did_you_mean(key, tuning_keys()),
                                       fmt::join(tuning_keys(), ", ")));
}

Tuning tuning_from_environment(const EnvironmentLookup& lookup) {
  Tuning t;
  for (const std::string& key : tuning_keys()) {
    const std::string name = environment_name(key);
    const char* value = lookup(name.c_str());
    if (value != nullptr && *value != '\0') set_tuning(t, key, value, name);
  }
  return t;
}

Tuning with_tune_flag(Tuning t, std::string_view flag) {
  size_t start = 0;
  while (start < flag.size()) {
    size_t end = flag.find(',', start);
    if (end == std::string_view::npos) end = flag.size();
    const std::string_view item = flag.substr(start, end - start);
    const size_t equals = item.find('=');
    if (equals == std::string_view::npos)
      fail(SourceLoc{"--tune"}, fmt::format("'{}': expected key=value (keys: {})", item,
                                            fmt::join(tuning_keys(), ", ")));
    const std::string_view key = item.substr(0, equals);
    std::string value(item.substr(equals + 1));
    if (key == "embree_config")
      for (char& c : value) c = c == ':' ? ',' : c;
    set_tuning(t, key, value, "--tune");
    start = end + 1;
  }
  return t;
}

Tuning read_tuning(std::string_view flag) {
  return with_tune_flag(tuning_from_environment([](const char* name) { return std::getenv(name); }),
                        flag);
}

void apply_tuning(const Tuning& t, RenderOptions& options) {
  if (t.packets) options.packets = {t.packets->width, t.packets->height};
  if (t.packet_shadows) options.packet_shadows = *t.packet_shadows ? PacketShading::on : PacketShading::off;
  if (t.coherent) options.coherent = options.coherent && *t.coherent;
  if (t.coherent_shadows) options.coherent_shadows = options.coherent_shadows && *t.coherent_shadows;
  if (t.root_hints) options.root_hints = *t.root_hints;
  if (t.brick_spans) {
    options.brick_spans = *t.brick_spans;
    options.brick_spans_probe = 0;  // the way is chosen: nothing to measure
  }
  if (t.wide) options.wide = *t.wide;
  if (t.embree_config) options.embree_config = *t.embree_config;
  if (t.embree_implicits)
    options.traversal = *t.embree_implicits ? Traversal::embree : Traversal::automatic;
}

void apply_tuning(const Tuning& t, SceneOverrides& overrides) {
  if (t.bricks) overrides.bricks = *t.bricks;
}

void apply_process_tuning(const Tuning& t) {
  if (t.catalog_dir) set_catalog_dir(*t.catalog_dir);
}

std::string tuning_json(const RenderOptions& o, const SceneOverrides& overrides) {
  const std::string packets =
      o.packets.on() ? fmt::format("\"{}x{}\"", o.packets.width, o.packets.height) : "\"off\"";
  const std::string bricks = overrides.bricks ? std::to_string(*overrides.bricks) : "\"auto\"";
  return fmt::format(
      "{{\"packets\": {}, \"packet_shadows\": {}, \"coherent\": {}, \"coherent_shadows\": {}, "
      "\"root_hints\": {}, \"bricks\": {}, \"brick_spans\": {}, \"wide\": {}, \"traversal\": {}, \"embree_config\": {}, "
      "\"catalog_dir\": {}}}",
      packets, on_off(o.packet_shadows != PacketShading::off), on_off(o.coherent),
      on_off(o.coherent && o.coherent_shadows), on_off(o.root_hints), bricks,
      on_off(o.brick_spans), on_off(o.wide), o.traversal == Traversal::embree ? "\"embree\"" : "\"auto\"", json_quote(o.embree_config),
      json_quote(catalog_dir()));
}

}  // namespace zs
