// image/oiio/oiio_module: the entry points of zeroset-oiio.so, the only symbols it exports (the
// module is built with hidden visibility); image/image_module.cpp looks them up.
#include "core/temp_files.h"
#include "image/oiio/oiio.h"

extern "C" {

/// The kImageBackendVersion this module was built with.
__attribute__((visibility("default"))) int zeroset_image_backend_version() {
  return zs::kImageBackendVersion;
}

/// The backend; valid until the process ends (the module is never unloaded).
__attribute__((visibility("default"))) const zs::ImageBackend* zeroset_image_backend() {
  return &zs::oiio::backend();
}

/// Registers the module's temporary files in the executable's registry (core/temp_files), so
/// that its signal handler removes them too. Optional: an older executable does not call it.
__attribute__((visibility("default"))) void zeroset_use_temp_files(void* registry) {
  zs::use_temp_file_registry(registry);
}

}  // extern "C"
