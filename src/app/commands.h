// app/commands: the subcommands of the zeroset program, each in a file of its own. main.cpp
// parses the command line (CLI11 lives only there) and hands over these plain structs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/tuning.h"

namespace zs {

/// The ranges of the flags render and compare share (main.cpp checks them with CLI11; the Python
/// module checks its keyword arguments against the same).
inline constexpr int kMaxImageSide = 16384;  ///< --width, --height
inline constexpr int kMaxSamples = 1024;     ///< --samples
inline constexpr int kMaxThreads = 1024;     ///< --threads (of every command)
inline constexpr int kMaxRepeat = 100;       ///< compare --repeat

/// `zeroset render SCENE [-o OUT] [--width W] ...`
struct RenderArgs {
  std::string scene;
  std::string output;  ///< empty: the scene's file name with .png, in the current directory
  std::optional<int> width, height, samples, threads;
  std::optional<std::string> strategy;
  std::optional<std::string> precision;  ///< "float" or "double"
  std::optional<std::string> param_sweep;  ///< "a=0:1:30": a frame per value
  std::optional<int> orbit;                ///< frames of a turntable around the target
  bool stats = false;     ///< print a JSON summary on stdout
  bool progress = true;   ///< progress bar on stderr when it is a terminal
  Tuning tuning;          ///< ZS_* variables and --tune
};

/// `zeroset info SCENE`
struct InfoArgs {
  std::string scene;
};

/// `zeroset compare SCENE --strategies a,b,c [--reference NAME] [--sweep opt=v1,v2] ...`
struct CompareArgs {
  std::string scene;
  std::vector<std::string> strategies;
  std::string reference;  ///< empty: sturm for polynomial scenes, interval otherwise
  std::string sweep;      ///< "option=v1,v2,…": each strategy that has the option runs per value
  int repeat = 3;         ///< renders per run; the report gives the median time
  std::string output = "compare";
  std::optional<int> width, height, samples, threads;
  std::optional<std::string> precision;
  Tuning tuning;
};

/// `zeroset gallery [ENTRIES…] [-o DIR] [--size N] [--strategy NAME]`
struct GalleryArgs {
  std::vector<std::string> entries;  ///< catalogue ids; empty: all
  std::string output = "gallery";
  int size = 512;
  std::optional<std::string> strategy;
  std::optional<int> threads;
  Tuning tuning;
};

/// `zeroset import FILE.jsurf -o scene.toml`
struct ImportArgs {
  std::string input;
  std::string output;
};

/// `zeroset batch (DIR | MANIFEST.toml) [--references DIR] [--update] [-o OUT] [--jobs N]
/// [--shard I/N] [--junit FILE]` and the thresholds every scene gets unless its manifest says.
struct BatchArgs {
  std::string input;  ///< a directory of scene files or a manifest
  std::optional<std::string> references;
  bool update = false;
  std::string output = "batch";
  int jobs = 1;
  std::optional<int> threads;  ///< all scenes together (default: all cores)
  std::optional<std::string> shard;
  std::optional<std::string> junit;  ///< default OUT/junit.xml
  std::optional<double> fail, fail_percent, hard_fail, warn, warn_percent, hard_warn;
  std::optional<double> scene_timeout;  ///< seconds per scene (0: none); default kDefaultSceneTimeout
  Tuning tuning;
  std::vector<std::string> command_line;  ///< argv as given, to start the workers with
  /// A worker (app/batch_worker): render only the scene of this index, on worker_threads
  /// threads, and write its outcome to worker_result as results.json.
  std::optional<int> worker_scene;
  std::string worker_result;
  int worker_threads = 1;
};

/// `zeroset batch merge OUT1 OUT2 … -o OUT [--junit FILE]`
struct BatchMergeArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::optional<std::string> junit;
};

/// `zeroset stress [-o DIR] [--case ID…] [--strategies a,b] [--size N]`
struct StressArgs {
  std::string output = "stress";
  std::vector<std::string> cases;       ///< case ids; empty: all
  std::vector<std::string> strategies;  ///< empty: every strategy
  int size = 49;                        ///< image edge in pixels (odd: a pixel centre on the axis)
  std::optional<int> threads;
  Tuning tuning;
  std::string tune;  ///< --tune as given (for the report's command line)
};

/// The `zeroset stress …` command that reproduces `args`, every option given, shell-quoted.
std::string stress_command_line(const StressArgs& args);

/// `zeroset povray SCENE -o out.pov`
struct PovrayArgs {
  std::string scene;
  std::string output;
};

/// `zeroset view SCENE.toml | FILE.jsurf | CATALOGUE-ID [--port N] [--host ADDR] [--no-open]`
struct ViewArgs {
  std::string scene;             ///< a scene file, a .jsurf file or a catalogue id
  int port = 0;                  ///< 0: a free port
  std::string host = "127.0.0.1";
  bool open = true;              ///< start the browser (xdg-open)
  std::optional<int> threads;
  Tuning tuning;
};

/// Each returns the process exit code; errors in the input are thrown as zs::Error.
int run_render(const RenderArgs& args);
int run_info(const InfoArgs& args);
int run_compare(const CompareArgs& args);
int run_gallery(const GalleryArgs& args);
int run_import(const ImportArgs& args);
/// 0 when every scene passed, batch_exit_differences (3) or batch_exit_errors (4) otherwise.
int run_batch(const BatchArgs& args);
int run_batch_merge(const BatchMergeArgs& args);
int run_stress(const StressArgs& args);
int run_povray(const PovrayArgs& args);
/// Serves the page until SIGINT or SIGTERM (app/view/view_server).
int run_view(const ViewArgs& args);
/// `zeroset strategies`: every root finder with what it serves and its options (markdown).
int run_strategies();

}  // namespace zs
