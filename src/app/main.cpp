// app/main: the zeroset command line. The only translation unit that includes CLI11 (it costs
// seconds of compile time per TU); the subcommands live in their own files.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/batch.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/temp_files.h"
#include "image/image_backend.h"

namespace {

constexpr const char* tune_help =
    "speed switches, key=value[,key=value…] (over the ZS_* variables): packets=off|WxH, "
    "packet_shadows=on|off, coherent=on|off, coherent_shadows=on|off, root_hints=on|off, "
    "bricks=auto|0|1|2|…|128, embree_config=SETTING[:SETTING…], catalog_dir=DIR";

/// A path option given an empty value (`-o ''`) is bad input, not "the default".
const CLI::Validator non_empty_path(
    [](std::string& value) { return value.empty() ? std::string("an empty path") : std::string(); },
    "PATH");

/// One name of a comma-separated list: not empty (`--strategies ,`) and not the next option
/// taken as a value (`--strategies , --width 8` once read "--width" as a strategy).
const CLI::Validator list_name(
    [](std::string& value) {
      if (value.empty()) return std::string("an empty name in the list");
      if (value[0] == '-') return "'" + value + "' is an option, not a name";
      return std::string();
    },
    "NAME");

/// The --tune text of whichever command runs; parsed once, after the command line.
std::string tune_flag;

void add_tune(CLI::App* command) { command->add_option("--tune", tune_flag, tune_help); }

void add_render(CLI::App& app, zs::RenderArgs& args) {
  CLI::App* render = app.add_subcommand("render", "render a scene file to an image");
  render->add_option("scene", args.scene, "scene file (.toml)")->required();
  render->add_option("-o,--output", args.output, "output image: .png, .jpg or .exr (EXR keeps depth and normal AOVs)")->check(non_empty_path);
  render->add_option("--width", args.width, "image width in pixels")->check(CLI::Range(1, zs::kMaxImageSide));
  render->add_option("--height", args.height, "image height in pixels")->check(CLI::Range(1, zs::kMaxImageSide));
  render->add_option("--samples", args.samples, "samples per pixel")->check(CLI::Range(1, zs::kMaxSamples));
  render->add_option("--strategy", args.strategy, "root finder for every implicit object");
  render->add_option("--precision", args.precision, "arithmetic of the root finders")
      ->check(CLI::IsMember({"float", "double"}));
  render->add_option("--threads", args.threads, "worker threads (default: all cores)")->check(CLI::Range(1, zs::kMaxThreads));
  render->add_option("--param", args.param_sweep,
                     "render frames over a parameter: NAME=FROM:TO:COUNT (files name_0001.png …)");
  render->add_option("--orbit", args.orbit, "render N frames turning around the camera target")
      ->check(CLI::Range(1, 100000));
  render->add_flag("--stats", args.stats, "print a JSON summary of time and work on stdout");
  render->add_flag("!--no-progress", args.progress, "never draw the progress bar");
  add_tune(render);
}

void add_info(CLI::App& app, zs::InfoArgs& args) {
  CLI::App* info = app.add_subcommand("info", "print each object of a scene: equation, degree, bounds, strategy");
  info->add_option("scene", args.scene, "scene file (.toml)")->required();
}

void add_compare(CLI::App& app, zs::CompareArgs& args) {
  CLI::App* compare = app.add_subcommand(
      "compare", "render the same pixels with several strategies and report time against error");
  compare->add_option("scene", args.scene, "scene file (.toml)")->required();
  compare->add_option("--strategies", args.strategies, "strategies to compare (comma-separated)")
      ->required()
      ->delimiter(',')->check(list_name);
  compare->add_option("--reference", args.reference,
                      "reference strategy, or long-double for the extremes suite's independent long-double tracer (default: sturm for polynomials, interval otherwise)");
  compare->add_option("--sweep", args.sweep, "one option over several values, e.g. step=0.1,0.03,0.01");
  compare->add_option("--repeat", args.repeat, "renders per run (median time)")->check(CLI::Range(1, zs::kMaxRepeat));
  compare->add_option("-o,--output", args.output, "directory for the report and images")->check(non_empty_path);
  compare->add_option("--width", args.width, "image width")->check(CLI::Range(1, zs::kMaxImageSide));
  compare->add_option("--height", args.height, "image height")->check(CLI::Range(1, zs::kMaxImageSide));
  compare->add_option("--samples", args.samples, "samples per pixel (default 1)")->check(CLI::Range(1, zs::kMaxSamples));
  compare->add_option("--threads", args.threads, "worker threads")->check(CLI::Range(1, zs::kMaxThreads));
  compare->add_option("--precision", args.precision, "arithmetic of the root finders")
      ->check(CLI::IsMember({"float", "double"}));
  add_tune(compare);
}

void add_gallery(CLI::App& app, zs::GalleryArgs& args) {
  CLI::App* gallery = app.add_subcommand(
      "gallery", "render catalogue surfaces into images, a contact sheet and index.html");
  gallery->add_option("entries", args.entries, "catalogue ids (default: all)");
  gallery->add_option("-o,--output", args.output, "output directory")->check(non_empty_path);
  gallery->add_option("--size", args.size, "image size in pixels")->check(CLI::Range(16, 4096));
  gallery->add_option("--strategy", args.strategy, "root finder for every surface");
  gallery->add_option("--threads", args.threads, "worker threads")->check(CLI::Range(1, zs::kMaxThreads));
  add_tune(gallery);
}

void add_import(CLI::App& app, zs::ImportArgs& args) {
  CLI::App* import = app.add_subcommand("import", "convert a SURFER .jsurf file to a scene file");
  import->add_option("input", args.input, "the .jsurf file")->required();
  import->add_option("-o,--output", args.output, "the scene file to write (.toml)")->required()->check(non_empty_path);
}

CLI::App* add_batch(CLI::App& app, zs::BatchArgs& args, zs::BatchMergeArgs& merge_args) {
  CLI::App* batch = app.add_subcommand(
      "batch", "render scenes and compare them with reference images (exit 0: all passed, "
               "3: differences, 4: errors)");
  batch->add_option("input", args.input, "a directory of scene files (*.toml) or a manifest (.toml)");
  batch->add_option("--references", args.references, "directory of reference images NAME.png")->check(non_empty_path);
  batch->add_flag("--update", args.update, "write the result as the reference for each scene that failed or had none");
  batch->add_option("-o,--output", args.output, "output directory: report.html, results.json, junit.xml, images/")->check(non_empty_path);
  batch->add_option("--jobs", args.jobs, "scenes rendered at a time (the threads are shared out)")
      ->check(CLI::Range(1, 1024));
  batch->add_option("--threads", args.threads, "threads for all scenes together (default: all cores)")
      ->check(CLI::Range(1, zs::kMaxThreads));
  batch->add_option("--shard", args.shard, "render only shard I of N (0 <= I < N), e.g. 0/4");
  batch->add_option("--junit", args.junit, "JUnit XML file (default: OUT/junit.xml)")->check(non_empty_path);
  batch->add_option("--fail", args.fail, "a pixel fails when a channel differs by more (default 2.5/255)")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--failpercent", args.fail_percent, "failing pixels allowed, percent (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  batch->add_option("--hardfail", args.hard_fail, "any difference above this fails (default: none)")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--warn", args.warn, "a pixel warns when a channel differs by more (default 0.5/255)")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--warnpercent", args.warn_percent, "warning pixels allowed, percent (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  batch->add_option("--hardwarn", args.hard_warn, "any difference above this warns (default: none)")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--scene-timeout", args.scene_timeout,
                    "seconds a scene may render before its worker is stopped and the scene "
                    "fails as timed out (default 600; 0: no limit)")
      ->check(CLI::Range(0.0, zs::kMaxSceneTimeout));
  add_tune(batch);
  // Hidden (no group): how a batch starts the process that renders one scene (app/batch_worker).
  batch->add_option("--worker-scene", args.worker_scene)->group("");
  batch->add_option("--worker-result", args.worker_result)->group("");
  batch->add_option("--worker-threads", args.worker_threads)->group("");
  CLI::App* merge = batch->add_subcommand("merge", "combine the output directories of shard runs");
  merge->add_option("inputs", merge_args.inputs, "the shards' output directories")->required();
  merge->add_option("-o,--output", merge_args.output, "output directory of the merged report")->required()->check(non_empty_path);
  merge->add_option("--junit", merge_args.junit, "JUnit XML file (default: OUT/junit.xml)")->check(non_empty_path);
  return batch;
}

void add_stress(CLI::App& app, zs::StressArgs& args) {
  CLI::App* stress = app.add_subcommand(
      "stress", "the extremes suite: every case, strategy and precision against a long-double reference");
  stress->add_option("-o,--output", args.output, "directory for stress.md and stress.json")->check(non_empty_path);
  stress->add_option("--case", args.cases, "case ids (default: all)")->delimiter(',')->check(list_name);
  stress->add_option("--strategies", args.strategies, "strategies (default: all)")->delimiter(',')->check(list_name);
  stress->add_option("--size", args.size, "image edge in pixels")->check(CLI::Range(9, 1024));
  stress->add_option("--threads", args.threads, "worker threads")->check(CLI::Range(1, zs::kMaxThreads));
  add_tune(stress);
}

void add_povray(CLI::App& app, zs::PovrayArgs& args) {
  CLI::App* povray = app.add_subcommand("povray", "write a scene's polynomial objects as a POV-Ray 3.7 scene (poly + sturm)");
  povray->add_option("scene", args.scene, "scene file (.toml)")->required();
  povray->add_option("-o,--output", args.output, "the POV-Ray scene to write (.pov)")->required()->check(non_empty_path);
}

}  // namespace
void add_view(CLI::App& app, zs::ViewArgs& args) {
  CLI::App* view = app.add_subcommand(
      "view", "explore a surface live in the browser: trackball, parameter sliders, strategies, heat maps");
  view->add_option("scene", args.scene, "scene file (.toml, .jsurf) or catalogue id")->required();
  view->add_option("--port", args.port, "port to listen on (0: a free one)")->check(CLI::Range(0, 65535));
  view->add_option("--host", args.host, "address to listen on (default loopback; others warn)");
  view->add_flag("!--no-open", args.open, "do not start the browser");
  view->add_option("--threads", args.threads, "worker threads (default: all cores)")->check(CLI::Range(1, zs::kMaxThreads));
  add_tune(view);
}

int main(int argc, char** argv) {
  // On every way out, before static destructors run: no image module half loaded at exit.
  struct Settle {
    ~Settle() { zs::settle_image_backend(); }
  } settle;
  zs::remove_temp_files_on_signals();  // no .NAME.tmp.PID file left by Ctrl-C or kill
  CLI::App app{"zeroset: a ray tracer for implicit surfaces f(x, y, z) = 0"};
  app.require_subcommand(1);
  zs::RenderArgs render_args;
  zs::InfoArgs info_args;
  add_render(app, render_args);
  add_info(app, info_args);
  zs::CompareArgs compare_args;
  add_compare(app, compare_args);
  zs::GalleryArgs gallery_args;
  add_gallery(app, gallery_args);
  zs::ImportArgs import_args;
  add_import(app, import_args);
  zs::BatchArgs batch_args;
  zs::BatchMergeArgs batch_merge_args;
  CLI::App* batch = add_batch(app, batch_args, batch_merge_args);
  zs::StressArgs stress_args;
  add_stress(app, stress_args);
  zs::PovrayArgs povray_args;
  add_povray(app, povray_args);
  zs::ViewArgs view_args;
  add_view(app, view_args);
  app.add_subcommand("strategies", "list every root-finding strategy with its options");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad input on the command line, like a bad scene file
  }
  try {
    // Every command reads scenes (the catalogue directory); those that render take the rest.
    const zs::Tuning tuning = zs::read_tuning(tune_flag);
    zs::apply_process_tuning(tuning);
    render_args.tuning = compare_args.tuning = gallery_args.tuning = batch_args.tuning =
        stress_args.tuning = view_args.tuning = tuning;
    stress_args.tune = tune_flag;
    if (app.got_subcommand("render")) return zs::run_render(render_args);
    if (app.got_subcommand("info")) return zs::run_info(info_args);
    if (app.got_subcommand("compare")) return zs::run_compare(compare_args);
    if (app.got_subcommand("strategies")) return zs::run_strategies();
    if (app.got_subcommand("gallery")) return zs::run_gallery(gallery_args);
    if (app.got_subcommand("import")) return zs::run_import(import_args);
    if (batch->got_subcommand("merge")) return zs::run_batch_merge(batch_merge_args);
    if (app.got_subcommand("batch")) {
      if (batch_args.input.empty())
        zs::fail(zs::SourceLoc{"batch"}, "give a directory of scene files or a manifest");
      batch_args.command_line.assign(argv, argv + argc);
      return zs::run_batch(batch_args);
    }
    if (app.got_subcommand("stress")) return zs::run_stress(stress_args);
    if (app.got_subcommand("povray")) return zs::run_povray(povray_args);
    if (app.got_subcommand("view")) return zs::run_view(view_args);
  } catch (const zs::Error& e) {
    std::fprintf(stderr, "%s\n", e.report().c_str());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
