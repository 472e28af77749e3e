// app/compare_report: the files `zeroset compare` writes — report.md, report.csv, report.json,
// pareto.svg and a self-contained report.html — from the measured runs.
#pragma once

#include <string>
#include <vector>

#include "image/film_metrics.h"

namespace zs {

/// One measured run: a strategy (with a swept option value, if any) on the scene's pixels.
struct CompareRun {
  std::string label;        ///< "march-bisect" or "march-bisect step=0.03"
  std::string file_stem;    ///< label made safe for file names
  std::string strategy;     ///< the objects' strategies with every option, as `info` prints them
  std::string error;        ///< non-empty: the run could not be made (e.g. a polynomial-only
                            ///< strategy on a non-polynomial scene)
  std::vector<double> seconds;  ///< render time of each repeat
  double median_seconds = 0, min_seconds = 0, max_seconds = 0;
  double rays = 0;              ///< primary + shadow + reflection rays of one render
  double evaluations = 0;
  FilmComparison metrics;
  /// Images written for the run, relative to the report directory.
  std::string image, evals_map, depth_error_map, mismatch_mask;
};

/// What the report says about how it was made.
struct CompareSetup {
  std::string scene;
  int width = 0, height = 0, samples = 0, threads = 0, repeat = 0;
  std::string reference;  ///< the reference strategy, with its options
  std::string reference_method = "one Jet restriction per ray";  ///< how the reference traces
  std::string reference_image;
  double evals_scale_hi = 1, depth_error_scale_lo = 1e-9, depth_error_scale_hi = 1;
};

/// The Pareto plot (app/compare_pareto): per run, median render time against hit mismatches
/// and against the maximum depth error, on logarithmic axes (a band under each for 0).
std::string pareto_svg(const std::vector<CompareRun>& runs);

/// report.json's text: the setup and, per run, its figures (time, rays, evaluations, hit
/// mismatches, depth and normal error, PSNR).
std::string compare_report_json(const CompareSetup& setup, const std::vector<CompareRun>& runs);

/// Writes report.md, report.csv, report.json, pareto.svg and report.html into `dir`.
void write_compare_report(const std::string& dir, const CompareSetup& setup,
                          const std::vector<CompareRun>& runs);

}  // namespace zs
