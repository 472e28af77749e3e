#include "scene/stereo_reader.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "core/text.h"

namespace zs {

void read_stereo(TableReader& reader, CameraDesc& camera) {
  const TomlDocument& doc = reader.doc();
  const toml::node* stereo = reader.get("stereo");
  const auto output = reader.string("stereo_output");
  if (stereo == nullptr) {
    if (output)
      fail(reader.key_loc("stereo_output"),
           "stereo_output needs stereo = { separation = 0.065, convergence = 6 } in [camera]");
    return;
  }
  TableReader table(doc, read_table(doc, *stereo, "'stereo'"), "stereo");
  CameraDesc::Stereo s;
  s.loc = doc.loc(*stereo);
  const auto separation = table.number("separation");
  const auto convergence = table.number("convergence");
  table.reject_unknown();
  // A rule of thumb of stereographers: the eyes 1/30 of the distance to the convergence plane.
  s.convergence = glm::length(camera.target - camera.eye);
  if (convergence) {
    if (!(convergence->value > 0))
      fail(convergence->loc,
           fmt::format("convergence must be a positive distance, got {}", convergence->value));
    s.convergence = convergence->value;
  }
  s.separation = s.convergence / 30;
  if (separation) {
    if (!(separation->value > 0))
      fail(separation->loc,
           fmt::format("separation must be a positive distance, got {}", separation->value));
    s.separation = separation->value;
  }
  if (output) {
    if (output->value == "anaglyph") s.anaglyph = true;
    else if (output->value != "pair")
      fail(output->loc, fmt::format("unknown stereo_output '{}'{}: use \"pair\" or \"anaglyph\"",
                                    output->value,
                                    did_you_mean(output->value, {"pair", "anaglyph"})));
  }
  camera.stereo = s;
}

}  // namespace zs
