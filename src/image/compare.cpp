// image/compare: idiff-style comparison of two image files; the work is the image backend's
// (image_backend.h, src/image/oiio/oiio_compare.cpp). See compare.h.
#include "image/compare.h"

#include "image/image_backend.h"

namespace zs {

CompareResult compare_images(const std::string& result_path, const std::string& reference_path,
                             const CompareThresholds& thresholds, int threads) {
  return image_backend().compare_images(result_path, reference_path, thresholds, threads);
}

bool write_difference_image(const std::string& result_path, const std::string& reference_path,
                            const std::string& out_path, double gain, int threads) {
  return image_backend().write_difference_image(result_path, reference_path, out_path, gain,
                                                threads);
}

}  // namespace zs
