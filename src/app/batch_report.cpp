// report.html of a batch run: a summary, then per scene its reference, its result and the
// amplified difference side by side with the numbers and the render time. Images are linked
// from images/ beside the page; times sit in <span class="time"> and the shard list in
// <span class="shards">, so that two runs' pages can be compared with those taken out.
#include <cmath>

#include <fmt/format.h>

#include "app/batch.h"
#include "core/text.h"

namespace zs {
namespace {

constexpr std::string_view style = R"css(
body { font: 14px/1.45 "DejaVu Sans", sans-serif; margin: 2em; color: #222; background: #fafafa; }
h1 { font-weight: normal; margin: 0 0 0.3em; }
.summary span { display: inline-block; padding: 0.15em 0.6em; margin-right: 0.4em; border-radius: 3px; }
.pass { background: #2a7d3a; color: #fff; } .warn { background: #d9a21b; color: #111; }
.fail { background: #c62828; color: #fff; } .missing-reference { background: #6a4c9c; color: #fff; }
.error { background: #111; color: #fff; }
main { display: grid; grid-template-columns: repeat(auto-fill, minmax(640px, 1fr)); gap: 1em; }
section.scene { background: #fff; border: 1px solid #ddd; padding: 0.8em 1em; }
section.scene h2 { font-size: 1.1em; margin: 0 0 0.5em; }
section.scene h2 .badge { font-size: 0.8em; padding: 0.1em 0.5em; border-radius: 3px; margin-left: 0.6em; }
.images { display: flex; gap: 1em; flex-wrap: wrap; }
figure { margin: 0; } figcaption { font-size: 0.85em; color: #555; text-align: center; }
figure img { image-rendering: pixelated; border: 1px solid #ccc; background: #000; }
.none { display: flex; align-items: center; justify-content: center; border: 1px dashed #bbb;
  color: #888; background: #f3f3f3; }
table.numbers { border-collapse: collapse; margin-top: 0.6em; font-size: 0.9em; }
table.numbers td, table.numbers th { padding: 0.1em 0.8em 0.1em 0; text-align: left; }
table.numbers th { color: #666; font-weight: normal; }
pre.message { background: #fff3f3; border-left: 3px solid #c62828; padding: 0.5em; white-space: pre-wrap; }
code { font-family: "DejaVu Sans Mono", monospace; }
)css";

/// Small images are shown enlarged (whole pixels, up to 4×) so that three fit side by side.
int display_width(int width) {
  if (width <= 0) return 160;
  int scale = 1;
  while (width * (scale + 1) <= 180 && scale < 4) ++scale;
  return width * scale;
}

std::string figure(const std::string& image, const std::string& caption, int width, int height) {
  const int w = display_width(width);
  const int h = width > 0 ? w * height / width : w;
  if (image.empty())
    return fmt::format("<figure><div class=\"none\" style=\"width:{0}px;height:{1}px\">none</div>"
                       "<figcaption>{2}</figcaption></figure>",
                       w, h, caption);
  return fmt::format("<figure><a href=\"{0}\"><img src=\"{0}\" width=\"{1}\" height=\"{2}\" "
                     "alt=\"{3}\"></a><figcaption>{3}</figcaption></figure>",
                     html_escape(image), w, h, caption);
}

std::string number(double v, const char* format = "{:.6g}") {
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  return fmt::format(fmt::runtime(format), v);
}

std::string scene_section(const BatchOutcome& o) {
  const std::string status = status_name(o.status);
  std::string out = fmt::format(
      "<section class=\"scene\" id=\"scene-{0}\">\n<h2>{0}<span class=\"badge {1}\">{1}{2}</span></h2>\n"
      "<p><code>{3}</code></p>\n",
      html_escape(o.name), status, o.updated ? " · reference updated" : "", html_escape(o.file));
  if (!o.message.empty()) out += "<pre class=\"message\">" + html_escape(o.message) + "</pre>\n";
  const CompareThresholds& t = o.thresholds;
  out += "<div class=\"images\">" +
         figure(o.reference_image, "reference", o.width, o.height) +
         figure(o.result_image, "result", o.width, o.height) +
         figure(o.difference_image, fmt::format("difference × {}", batch_difference_gain), o.width,
                o.height) +
         "</div>\n<table class=\"numbers\">\n";
  const bool compared = o.status == BatchStatus::pass || o.status == BatchStatus::warn ||
                        o.status == BatchStatus::fail;
  if (compared) {
    const CompareResult& c = o.compare;
    const auto percent = [&](long n) {
      return c.pixels > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(c.pixels) : 0.0;
    };
    out += fmt::format(
        "<tr><th>max error</th><td>{}</td><th>hard fail / warn</th><td>{} / {}</td></tr>\n"
        "<tr><th>mean error</th><td>{}</td><th>PSNR</th><td>{} dB</td></tr>\n"
        "<tr><th>failing pixels</th><td>{} of {} ({:.3g} %)</td><th>fail above / allowed</th>"
        "<td>{} / {} %</td></tr>\n"
        "<tr><th>warning pixels</th><td>{} ({:.3g} %)</td><th>warn above / allowed</th>"
        "<td>{} / {} %</td></tr>\n",
        number(c.max_error), number(t.hard_fail), number(t.hard_warn), number(c.mean_error),
        number(c.psnr, "{:.2f}"), c.failing_pixels, c.pixels, percent(c.failing_pixels),
        number(t.fail), number(t.fail_percent), c.warning_pixels, percent(c.warning_pixels),
        number(t.warn), number(t.warn_percent));
  }
  const std::string size = o.width > 0 ? fmt::format("{}×{}", o.width, o.height) : "—";
  out += fmt::format(
      "<tr><th>size</th><td>{}</td><th>render time</th><td><span class=\"time\">{:.3f} s</span>"
      "</td></tr>\n</table>\n</section>\n",
      size, o.render_seconds);
  return out;
}

}  // namespace

std::string batch_report_html(const BatchRun& run) {
  const BatchCounts c = count_outcomes(run.scenes);
  std::string shards;
  for (const Shard& s : run.shards) shards += fmt::format("{}{}/{}", shards.empty() ? "" : ", ", s.index, s.count);
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>zeroset batch: {0}</title>\n<style>{1}</style>\n</head>\n<body>\n"
      "<h1>zeroset batch: <code>{0}</code></h1>\n"
      "<p>{2} of {3} scenes (shards <span class=\"shards\">{4}</span>) against the references in <code>{5}</code>; "
      "wall time <span class=\"time\">{6:.2f} s</span>.</p>\n<p class=\"summary\">"
      "<span class=\"pass\">{7} pass</span><span class=\"warn\">{8} warn</span>"
      "<span class=\"fail\">{9} fail</span><span class=\"missing-reference\">{10} missing "
      "reference</span><span class=\"error\">{11} error</span></p>\n",
      html_escape(run.source), style, run.scenes.size(), run.total_scenes, shards,
      html_escape(run.references), run.seconds, c.pass, c.warn, c.fail, c.missing, c.error);
  std::string problems;
  for (const BatchOutcome& o : run.scenes)
    if (o.status != BatchStatus::pass && o.status != BatchStatus::warn)
      problems += fmt::format("<li><a href=\"#scene-{0}\">{0}</a>: {1}</li>\n", html_escape(o.name),
                              status_name(o.status));
  if (!problems.empty()) out += "<ul class=\"problems\">\n" + problems + "</ul>\n";
  out += "<main>\n";
  for (const BatchOutcome& o : run.scenes) out += scene_section(o);
  return out + "</main>\n</body>\n</html>\n";
}

}  // namespace zs
