// app/view/view_session: the state behind `zeroset view` — the scene being explored (a scene
// file, a .jsurf file or a catalogue id, always held as scene TOML), its parameters with their
// ranges, and one request's view read and range-checked from the request's parameters; rendering
// lives in app/view/view_frames. No HTTP here (app/view/view_server).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace zs {

/// A request the view refuses: the HTTP status (400) and the message the page shows.
class ViewRequestError : public std::runtime_error {
 public:
  explicit ViewRequestError(const std::string& message) : std::runtime_error(message) {}
};

/// A parameter a slider moves: every object that has `name` takes the value, as `render
/// --param` does; catalogue surfaces re-derive their derived values.
struct ViewParam {
  std::string name;
  double value = 0, min = 0, max = 0;
};

/// What is explored: the scene as TOML text (a .jsurf file's as `zeroset import` writes it, a
/// catalogue id's as a one-object scene), read back into `desc`.
struct ViewScene {
  std::string label;  ///< the path or catalogue id given
  std::string path;   ///< where relative file names resolve; messages name it
  std::string stem;   ///< file names of saved scenes and images start with it
  std::string text;
  SceneDesc desc;
  std::vector<ViewParam> params;
};

/// Reads a scene file (.toml or .jsurf) or, when no such file exists, a catalogue id. Bad input
/// is thrown as zs::Error, located.
ViewScene load_view_scene(const std::string& input);

/// Heat maps instead of the shaded image.
enum class Heat { none, evals, error };

/// One request's view: everything a frame depends on, range-checked.
struct ViewRequest {
  CameraDesc camera;
  int width = 256, height = 256, samples = 1;
  bool shadows = true;
  std::optional<std::string> strategy;   ///< every object's strategy; unset: the file's
  std::map<std::string, double> params;  ///< by name, each within its ViewParam range
  Heat heat = Heat::none;
  /// A preview while input goes on (`coarse=1`): rendered by the fastest path for its size
  /// even where its last bits differ from `zeroset render`'s (brick spans off below 320²
  /// samples and otherwise whichever was faster, CoarseSpansChoice, unless --tune says). Saved
  /// scenes reproduce the frames without it.
  bool coarse = false;
};

/// The request's query parameters, by name (the token is the server's and is not among them).
using ViewQuery = std::multimap<std::string, std::string>;

/// Largest frame side and samples a request may ask for.
inline constexpr int kMaxViewSide = 4096;
inline constexpr int kMaxViewSamples = 64;

/// Reads `query` over the scene's own view: eye, target, up ("x,y,z"), turn ("ax,ay,bx,by",
/// a trackball drag), zoom (a factor), pan ("dx,dy"), width, height, samples, shadows (0/1),
/// strategy, heat (none/evals/error), coarse (0/1) and p.NAME (a parameter). Throws ViewRequestError naming
/// the parameter for an unknown name, a malformed or out-of-range value, or an unknown strategy.
ViewRequest read_view_request(const ViewScene& scene, const ViewQuery& query);

/// The scene a request renders: parameters applied and range-checked (a catalogue surface's
/// range from its entry), the camera and size set. Throws ViewRequestError on a bad value.
SceneDesc request_scene(const ViewScene& scene, const ViewRequest& request);

/// The scene file that `zeroset render` renders to the request's frame: the scene's text with
/// the request's camera, size, samples, shadows, strategy and parameters written into it.
std::string saved_scene_text(const ViewScene& scene, const ViewRequest& request);

/// The `GET /scene` answer: label, parameters with ranges, strategies (name, summary, whether
/// polynomial only), the catalogue ids, the camera and size.
std::string scene_json(const ViewScene& scene);

}  // namespace zs
