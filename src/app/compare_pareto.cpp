// app/compare_pareto: compare's pareto.svg — render time against error on logarithmic axes with
// ticks at powers of ten, a separate band for runs without error, and the Pareto front.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/compare_report.h"

namespace zs {
namespace {

/// Whole decades [lo, hi] (10^lo ≤ every value ≤ 10^hi), at least one wide.
struct Decades {
  int lo = 0, hi = 1;
};

Decades decades_of(double smallest, double largest) {
  Decades d;
  d.lo = static_cast<int>(std::floor(std::log10(smallest)));
  d.hi = static_cast<int>(std::ceil(std::log10(largest)));
  if (d.hi <= d.lo) d.hi = d.lo + 1;
  return d;
}

std::string power_of_ten(int k) {
  if (k >= 0 && k <= 4) return fmt::format("{}", static_cast<long>(std::lround(std::pow(10.0, k))));
  if (k < 0 && k >= -2) return fmt::format("{:g}", std::pow(10.0, k));
  return fmt::format("1e{}", k);
}

/// One panel: time (ms) on a log axis against `error` on a log axis; runs with error 0 have
/// no place on a log axis and sit in a band of their own under it, labelled 0.
std::string pareto_panel(const std::vector<CompareRun>& runs, double x0, const char* y_title,
                         double (*error)(const CompareRun&), bool counts) {
  constexpr double left = 64, top = 30, plot_w = 326, plot_h = 240, band = 26;
  constexpr double axis_h = plot_h - band;  // the log axis; the zero band below it
  std::vector<const CompareRun*> ok;
  for (const auto& r : runs)
    if (r.error.empty()) ok.push_back(&r);
  std::string out = fmt::format("<g transform=\"translate({},0)\">", x0);
  out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>",
                     left, top, plot_w, plot_h);
  out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#999\" stroke-dasharray=\"2 2\"/>",
                     left, top + axis_h, left + plot_w, top + axis_h);
  out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\">render time "
                     "(ms, log scale)</text>",
                     left + plot_w / 2, top + plot_h + 36);
  out += fmt::format("<text transform=\"translate(14,{}) rotate(-90)\" text-anchor=\"middle\" "
                     "font-size=\"13\">{} (log scale)</text>",
                     top + axis_h / 2, y_title);
  out += fmt::format("<text class=\"zero\" x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">0</text>",
                     left - 4, top + axis_h + band / 2 + 4);
  if (ok.empty()) return out + "</g>";

  double t_lo = std::numeric_limits<double>::infinity(), t_hi = 0;
  double e_lo = std::numeric_limits<double>::infinity(), e_hi = 0;
  for (const auto* r : ok) {
    t_lo = std::min(t_lo, r->median_seconds * 1e3);
    t_hi = std::max(t_hi, r->median_seconds * 1e3);
    if (error(*r) > 0) e_lo = std::min(e_lo, error(*r)), e_hi = std::max(e_hi, error(*r));
  }
  if (!(t_lo > 0)) t_lo = 1e-3;
  if (!(t_hi > 0)) t_hi = t_lo;
  // Counts start at 1; without any error the axis is the decade above the smallest count, or
  // of a depth error, 1e-12 … 1e-11.
  if (!std::isfinite(e_lo)) e_lo = e_hi = counts ? 1 : 1e-12;
  const Decades dx = decades_of(t_lo, t_hi), dy = decades_of(counts ? 1 : e_lo, e_hi);
  auto px = [&](double ms) { return left + (std::log10(ms) - dx.lo) / (dx.hi - dx.lo) * plot_w; };
  auto py = [&](double e) {
    if (!(e > 0)) return top + axis_h + band / 2;
    return top + axis_h - (std::log10(e) - dy.lo) / (dy.hi - dy.lo) * axis_h;
  };
  // Ticks at each power of ten, every one > 0.
  for (int k = dx.lo; k <= dx.hi; ++k) {
    const double x = px(std::pow(10.0, k));
    out += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"#444\"/>", x,
                       top + plot_h, x, top + plot_h + 5);
    out += fmt::format("<text class=\"tick-x\" x=\"{:.1f}\" y=\"{}\" font-size=\"11\" "
                       "text-anchor=\"middle\">{}</text>",
                       x, top + plot_h + 17, power_of_ten(k));
  }
  for (int k = dy.lo; k <= dy.hi; ++k) {
    const double y = py(std::pow(10.0, k));
    out += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#444\"/>",
                       left - 5, y, left, y);
    out += fmt::format("<text class=\"tick-y\" x=\"{}\" y=\"{:.1f}\" font-size=\"11\" "
                       "text-anchor=\"end\">{}</text>",
                       left - 7, y + 4, power_of_ten(k));
  }
  // The front: by time, each point that has less error than every faster one.
  std::vector<const CompareRun*> by_time = ok;
  std::sort(by_time.begin(), by_time.end(),
            [](auto* a, auto* b) { return a->median_seconds < b->median_seconds; });
  std::string front;
  double best = std::numeric_limits<double>::infinity();
  for (const auto* r : by_time) {
    if (error(*r) < best) {
      best = error(*r);
      front += fmt::format("{:.1f},{:.1f} ", px(r->median_seconds * 1e3), py(error(*r)));
    }
  }
  out += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"#c0392b\" "
                     "stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>",
                     front);
  for (const auto* r : ok) {
    const double x = px(r->median_seconds * 1e3), y = py(error(*r));
    out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#2c7fb8\"/>", x, y);
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}</text>", x + 6, y - 5,
                       r->label);
  }
  return out + "</g>";
}

}  // namespace

std::string pareto_svg(const std::vector<CompareRun>& runs) {
  std::string out =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"860\" height=\"340\" "
      "viewBox=\"0 0 860 340\" font-family=\"sans-serif\">"
      "<text x=\"430\" y=\"16\" text-anchor=\"middle\" font-size=\"14\">Speed against accuracy "
      "(dashed: Pareto front; lower left is better)</text>";
  out += pareto_panel(runs, 0, "hit mismatches",
                      [](const CompareRun& r) {
                        return static_cast<double>(r.metrics.false_misses + r.metrics.false_hits);
                      },
                      true);
  out += pareto_panel(runs, 430, "max depth error",
                      [](const CompareRun& r) { return r.metrics.depth_error_max; }, false);
  return out + "</svg>\n";
}

}  // namespace zs
