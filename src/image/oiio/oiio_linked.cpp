// image/oiio/oiio_linked: image_backend() for programs that link OpenImageIO (the unit tests,
// the benchmarks, and the module zeroset-oiio.so itself): the OpenImageIO backend, no loading.
#include "image/oiio/oiio.h"

namespace zs {

const ImageBackend& image_backend() { return oiio::backend(); }

void preload_image_backend() {}
void settle_image_backend() {}

double image_backend_wait_seconds() { return 0; }

double image_backend_load_seconds() { return 0; }

}  // namespace zs
