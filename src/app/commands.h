// app/commands: the subcommands of the zeroset program, each in a file of its own. main.cpp
// parses the command line (CLI11 lives only there) and hands over these plain structs.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace zs {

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
};

/// `zeroset gallery [ENTRIES…] [-o DIR] [--size N] [--strategy NAME]`
struct GalleryArgs {
  std::vector<std::string> entries;  ///< catalogue ids; empty: all
  std::string output = "gallery";
  int size = 512;
  std::optional<std::string> strategy;
  std::optional<int> threads;
};

/// `zeroset import FILE.jsurf -o scene.toml`
struct ImportArgs {
  std::string input;
  std::string output;
};

/// `zeroset povray SCENE -o out.pov`
struct PovrayArgs {
  std::string scene;
  std::string output;
};

/// Each returns the process exit code; errors in the input are thrown as zs::Error.
int run_render(const RenderArgs& args);
int run_info(const InfoArgs& args);
int run_compare(const CompareArgs& args);
int run_gallery(const GalleryArgs& args);
int run_import(const ImportArgs& args);
int run_povray(const PovrayArgs& args);
/// `zeroset strategies`: every root finder with what it serves and its options (markdown).
int run_strategies();

}  // namespace zs
