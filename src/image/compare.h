// image/compare: per-pixel comparison of two images with idiff-style thresholds, for reference
// tests (and later `zeroset compare` and `zeroset batch`).
#pragma once

#include <limits>
#include <string>

#include "image/image_io.h"

namespace zs {

/// Thresholds: a pixel whose largest channel difference exceeds `fail` fails; `fail_percent` is
/// the share of failing pixels allowed before the comparison as a whole fails, in percent
/// (0–100, like idiff's -failpercent).
struct CompareThresholds {
  double fail = 1.0 / 255.0;
  double fail_percent = 0.0;
  /// A pixel whose largest channel difference exceeds `warn` is a warning pixel (failing pixels
  /// count too); more than `warn_percent` of them makes the comparison `warned` (idiff -warn,
  /// -warnpercent).
  double warn = 1e-6;
  double warn_percent = 0.0;
  /// Any single difference above `hard_fail` fails, whatever the share (idiff -hardfail);
  /// above `hard_warn` warns (idiff -hardwarn).
  double hard_fail = std::numeric_limits<double>::infinity();
  double hard_warn = std::numeric_limits<double>::infinity();
};

/// The outcome of comparing two images of the same size, channel by channel over the channels
/// both have in common.
struct CompareResult {
  bool size_matches = false;
  double max_error = 0;     ///< largest absolute channel difference
  double mean_error = 0;    ///< mean absolute channel difference
  double psnr = 0;          ///< peak signal-to-noise ratio in dB (inf when identical)
  long failing_pixels = 0;  ///< pixels above `fail`
  long warning_pixels = 0;  ///< pixels above `warn` (failing ones included)
  long pixels = 0;
  bool passed = false;  ///< sizes match, failing share ≤ fail_percent, max error ≤ hard_fail
  bool warned = false;  ///< passed, but warning share > warn_percent or max error > hard_warn
};

/// Compares `result` with `reference` in the encoded values of their files (as idiff does), via
/// OpenImageIO's ImageBufAlgo::compare.
CompareResult compare_images(const std::string& result_path, const std::string& reference_path,
                             const CompareThresholds& thresholds);

/// Writes |result − reference| × `gain` (values as stored, clamped to [0, 1]) as an 8-bit PNG at
/// `out_path`, atomically. Returns false, writing nothing, when the sizes differ.
bool write_difference_image(const std::string& result_path, const std::string& reference_path,
                            const std::string& out_path, double gain);

}  // namespace zs
