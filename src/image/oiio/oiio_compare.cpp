// image/oiio/oiio_compare: idiff-style comparison of two image files through
// ImageBufAlgo::compare; see compare.h.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/temp_files.h"
#include "image/oiio/oiio.h"

namespace zs::oiio {

namespace {

// Wraps `image`'s pixels (no copy); `image` must outlive the buffer.
OIIO::ImageBuf wrap(LoadedImage& image) {
  const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, image.pixels.data());
}

}  // namespace

CompareResult compare_images(const std::string& result_path, const std::string& reference_path,
                             const CompareThresholds& thresholds, int threads) {
  // Read through our own ImageInput rather than ImageBuf(filename): the latter goes through
  // OIIO's shared ImageCache, which would hand back stale pixels for a file rewritten in place.
  LoadedImage result = read_image(result_path, false);
  LoadedImage reference = read_image(reference_path, false);

  CompareResult out;
  out.pixels = static_cast<long>(result.width) * result.height;
  out.size_matches = result.width == reference.width && result.height == reference.height;
  if (!out.size_matches) return out;  // passed stays false

  const OIIO::ImageBuf a = wrap(result);
  const OIIO::ImageBuf b = wrap(reference);
  const int channels = std::min(result.channels, reference.channels);
  const OIIO::ROI roi(0, result.width, 0, result.height, 0, 1, 0, channels);
  const auto fail = static_cast<float>(thresholds.fail);
  const auto warn = static_cast<float>(std::min(thresholds.warn, thresholds.fail));
  const OIIO::ImageBufAlgo::CompareResults stats =
      OIIO::ImageBufAlgo::compare(a, b, fail, warn, roi, threads);
  // OIIO 2.4 also sets `error` whenever some pixel fails (compare_ returns nfail == 0, with no
  // error text), so only an error without failures is a failure to compare.
  if (stats.error && stats.nfail == 0) {
    throw Error(SourceLoc{result_path},
                "cannot compare with '" + reference_path + "': " + OIIO::geterror(),
                ErrorKind::runtime);
  }

  out.max_error = stats.maxerror;
  out.mean_error = stats.meanerror;
  out.psnr = stats.PSNR;
  out.failing_pixels = static_cast<long>(stats.nfail);
  // OIIO's nwarn counts every pixel above the warning level, failing ones included.
  out.warning_pixels = static_cast<long>(stats.nwarn);
  const auto percent = [&](long n) {
    return out.pixels > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(out.pixels) : 0.0;
  };
  out.passed = percent(out.failing_pixels) <= thresholds.fail_percent &&
               !(out.max_error > thresholds.hard_fail);
  out.warned = out.passed && (percent(out.warning_pixels) > thresholds.warn_percent ||
                              out.max_error > thresholds.hard_warn);
  return out;
}

bool write_difference_image(const std::string& result_path, const std::string& reference_path,
                            const std::string& out_path, double gain, int threads) {
  LoadedImage result = read_image(result_path, false);
  LoadedImage reference = read_image(reference_path, false);
  if (result.width != reference.width || result.height != reference.height) return false;
  const int channels = std::min({result.channels, reference.channels, 3});
  const OIIO::ROI roi(0, result.width, 0, result.height, 0, 1, 0, channels);
  const OIIO::ImageBuf a = wrap(result);
  const OIIO::ImageBuf b = wrap(reference);
  OIIO::ImageBuf difference = OIIO::ImageBufAlgo::absdiff(a, b, roi, threads);
  difference = OIIO::ImageBufAlgo::mul(difference, static_cast<float>(gain), {}, threads);
  difference = OIIO::ImageBufAlgo::clamp(difference, 0.0f, 1.0f, false, {}, threads);
  // Written beside the target, then renamed over it: never a partial file.
  const std::filesystem::path target(out_path);
  const std::filesystem::path temp =
      target.parent_path() / (".tmp." + std::to_string(getpid()) + "." + target.filename().string());
  const TempFileGuard guard(temp.string());  // removed if a signal ends the process meanwhile
  OIIO::ImageBuf out(OIIO::ImageSpec(result.width, result.height, channels, OIIO::TypeDesc::UINT8));
  OIIO::ImageBufAlgo::copy(out, difference, OIIO::TypeUnknown, {}, threads);
  if (!out.write(temp.string(), OIIO::TypeDesc::UINT8, "png")) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw Error(SourceLoc{out_path}, "cannot write the difference image: " + out.geterror(),
                ErrorKind::runtime);
  }
  std::error_code error;
  std::filesystem::rename(temp, target, error);
  if (error)
    throw Error(SourceLoc{out_path}, "cannot write the difference image: " + error.message(),
                ErrorKind::runtime);
  return true;
}

}  // namespace zs::oiio
