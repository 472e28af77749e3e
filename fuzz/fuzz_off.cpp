// libFuzzer target: our OFF reader (geom/off_reader). Any input must give a mesh or throw
// zs::Error; nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "geom/off_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    (void)zs::parse_off(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.off");
  } catch (const zs::Error&) {
  }
  return 0;
}
