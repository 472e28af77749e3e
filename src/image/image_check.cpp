// image/image_check: the decoding is the image backend's (image_backend.h,
// src/image/oiio/oiio_check.cpp). See image_check.h.
#include "image/image_check.h"

#include "image/image_backend.h"

namespace zs {

ImageExtent image_extent(const std::string& path, const SourceLoc& where) {
  return image_backend().image_extent(path, where);
}

ImageExtent check_image_file(const std::string& path, const SourceLoc& where) {
  return image_backend().check_image_file(path, where);
}

}  // namespace zs
