// app/tuning: the speed switches (packets, coherent restrictions, bricks, traversal, Embree's
// device configuration, the catalogue directory) read once, from ZS_* variables and --tune, for the modules.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zs {

struct RenderOptions;
struct SceneOverrides;

/// What the switches ask for; an unset field leaves the command's (or scene's) own choice.
/// Each key of --tune is the environment variable's name without ZS_, in lower case.
struct Tuning {
  struct Block {
    int width = 0, height = 0;  ///< 0 × 0: off
  };
  std::optional<Block> packets;            ///< packets = off | WxH (W·H = 2, 4 or 8)
  std::optional<bool> packet_shadows;      ///< packet_shadows = on | off
  std::optional<bool> coherent;            ///< coherent = on | off (off: one Jet per camera ray)
  std::optional<bool> coherent_shadows;    ///< coherent_shadows = on | off
  std::optional<bool> root_hints;          ///< root_hints = on | off
  std::optional<int> bricks;               ///< bricks = auto | 0 (off) | 1, 2, 4 … 128
  std::optional<bool> brick_spans;         ///< brick_spans = on | off (off: camera rays walk the grid; either: no probe)
  std::optional<bool> wide;                ///< wide = on | off (off: a packet's rays searched one by one)
  std::optional<std::string> embree_config;  ///< embree_config = Embree's rtcNewDevice string
  std::optional<bool> embree_implicits;      ///< traversal = auto | embree (implicit objects as
                                             ///< Embree user geometry)
  std::optional<std::string> catalog_dir;    ///< catalog_dir = a directory of <id>.toml entries
};

/// The keys, in the order --help and --stats list them.
const std::vector<std::string>& tuning_keys();

/// Sets `key` from `value` as both sources spell it; an unknown key or a malformed value is an
/// input error at `where` naming the key and what it takes.
void set_tuning(Tuning& tuning, std::string_view key, std::string_view value,
                const std::string& where);

/// The ZS_* variables `lookup` knows (null or empty: unset), e.g. ZS_BRICKS=8.
using EnvironmentLookup = std::function<const char*(const char*)>;
Tuning tuning_from_environment(const EnvironmentLookup& lookup);

/// `tuning` with --tune's "key=value[,key=value…]" laid over it: the flag wins. In the flag
/// embree_config's own settings are separated by ':' (its ',' separates --tune's items).
Tuning with_tune_flag(Tuning tuning, std::string_view flag);

/// The process environment (std::getenv), then `flag`.
Tuning read_tuning(std::string_view flag);

/// The render switches laid over the command's options: packets, packet_shadows, root_hints,
/// brick_spans, embree_config and traversal replace; coherent and coherent_shadows only switch off (compare's
/// reference keeps its one-Jet-per-ray render whatever they say).
void apply_tuning(const Tuning& tuning, RenderOptions& options);
/// bricks replaces every object's brick resolution (automatic unless set).
void apply_tuning(const Tuning& tuning, SceneOverrides& overrides);
/// What is process-wide: the catalogue directory (scene/catalog).
void apply_process_tuning(const Tuning& tuning);

/// The effective values as the --stats "tuning" object: `options` after apply_tuning, the
/// brick setting of `overrides` and the catalogue directory in use.
std::string tuning_json(const RenderOptions& options, const SceneOverrides& overrides);

}  // namespace zs
