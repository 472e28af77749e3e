// libFuzzer target: the TOML scene loader (scene/scene_file) and the scene builder
// (scene/scene: equations, strategies, materials). Objects that name a mesh file are dropped
// before building: the fuzzer must not open arbitrary paths (fuzz_off covers the mesh reader).
// Any input must give a scene or throw zs::Error; nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

#include "core/error.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    zs::SceneDesc desc =
        zs::parse_scene_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    std::erase_if(desc.objects, [](const zs::ObjectDesc& o) { return o.mesh.has_value(); });
    (void)zs::build_scene(std::move(desc));
  } catch (const zs::Error&) {
  }
  return 0;
}
