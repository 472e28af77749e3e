#include "app/compare_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "core/file.h"
#include "core/text.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

std::string number(double v, int digits = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.{}g}", v, digits);
}

double mrays_per_second(const CompareRun& r) {
  return r.median_seconds > 0 ? r.rays / r.median_seconds / 1e6 : 0;
}

double evals_per_ray(const CompareRun& r) { return r.rays > 0 ? r.evaluations / r.rays : 0; }

struct Column {
  const char* title;
  std::string (*cell)(const CompareRun&);
};

const std::vector<Column>& columns() {
  static const std::vector<Column> all = {
      {"time ms (median)", [](const CompareRun& r) { return number(r.median_seconds * 1e3, 4); }},
      {"min ms", [](const CompareRun& r) { return number(r.min_seconds * 1e3, 4); }},
      {"max ms", [](const CompareRun& r) { return number(r.max_seconds * 1e3, 4); }},
      {"Mrays/s", [](const CompareRun& r) { return number(mrays_per_second(r)); }},
      {"evals/ray", [](const CompareRun& r) { return number(evals_per_ray(r)); }},
      {"evals/px p99", [](const CompareRun& r) { return number(r.metrics.evals_per_pixel_p99); }},
      {"false misses", [](const CompareRun& r) { return std::to_string(r.metrics.false_misses); }},
      {"false hits", [](const CompareRun& r) { return std::to_string(r.metrics.false_hits); }},
      {"tangent mismatches",
       [](const CompareRun& r) { return std::to_string(r.metrics.tangent_mismatches); }},
      {"depth err median", [](const CompareRun& r) { return number(r.metrics.depth_error_median); }},
      {"depth err max", [](const CompareRun& r) { return number(r.metrics.depth_error_max); }},
      {"normal err median °",
       [](const CompareRun& r) { return number(r.metrics.normal_error_median); }},
      {"normal err max °", [](const CompareRun& r) { return number(r.metrics.normal_error_max); }},
      {"PSNR dB", [](const CompareRun& r) { return number(r.metrics.psnr, 4); }},
  };
  return all;
}

std::string setup_sentence(const CompareSetup& s, long tangent_pixels) {
  return fmt::format(
      "{}×{} pixels, {} sample(s) per pixel, {} threads, {} repeats per run (time: median, with "
      "min and max). Reference: `{}`, {}. {} tangent-contact pixels (grazing reference rays and their "
      "neighbours) are set aside: a sign-change method may legitimately miss there, so their "
      "hit/miss disagreements are counted in their own column.",
      s.width, s.height, s.samples, s.threads, s.repeat, s.reference, s.reference_method,
      tangent_pixels);
}

std::string markdown(const CompareSetup& setup, const std::vector<CompareRun>& runs,
                     long tangent_pixels) {
  std::string out = fmt::format("# zeroset compare: {}\n\n{}\n\n| run |", setup.scene,
                                setup_sentence(setup, tangent_pixels));
  for (const auto& c : columns()) out += fmt::format(" {} |", c.title);
  out += "\n|---|";
  for (size_t i = 0; i < columns().size(); ++i) out += "---:|";
  out += "\n";
  for (const auto& r : runs) {
    out += fmt::format("| {} |", r.label);
    if (!r.error.empty()) {
      out += fmt::format(" not run: {} |\n", r.error);
      continue;
    }
    for (const auto& c : columns()) out += fmt::format(" {} |", c.cell(r));
    out += "\n";
  }
  out += "\nStrategies with every option:\n\n";
  for (const auto& r : runs) out += fmt::format("- {}: `{}`\n", r.label, r.strategy);
  return out;
}

std::string csv(const std::vector<CompareRun>& runs) {
  std::string out = "run,strategy,error";
  for (const auto& c : columns()) out += fmt::format(",{}", c.title);
  out += "\n";
  auto quoted = [](std::string s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"') q += '"';  // CSV doubles a quote inside a quoted field
      q += c;
    }
    return q + "\"";
  };
  for (const auto& r : runs) {
    out += fmt::format("{},{},{}", quoted(r.label), quoted(r.strategy), quoted(r.error));
    for (const auto& c : columns()) {
      out += ',';
      if (r.error.empty()) out += c.cell(r);
    }
    out += "\n";
  }
  return out;
}

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string json(const CompareSetup& setup, const std::vector<CompareRun>& runs,
                 long tangent_pixels) {
  std::string out = fmt::format(
      "{{\n  \"scene\": {},\n  \"width\": {}, \"height\": {}, \"samples\": {}, \"threads\": {}, "
      "\"repeat\": {},\n  \"reference\": {},\n  \"tangent_pixels\": {},\n  \"runs\": [",
      json_quote(setup.scene), setup.width, setup.height, setup.samples, setup.threads,
      setup.repeat, json_quote(setup.reference), tangent_pixels);
  for (size_t i = 0; i < runs.size(); ++i) {
    const CompareRun& r = runs[i];
    const FilmComparison& m = r.metrics;
    out += fmt::format(
        "{}\n    {{\"run\": {}, \"strategy\": {}, \"error\": {}, \"seconds\": [{}], "
        "\"median_seconds\": {}, \"min_seconds\": {}, \"max_seconds\": {}, \"mrays_per_second\": {}, "
        "\"rays\": {}, \"evaluations\": {}, \"evaluations_per_ray\": {}, "
        "\"evaluations_per_pixel_mean\": {}, \"evaluations_per_pixel_p99\": {}, "
        "\"reference_hits\": {}, \"false_misses\": {}, \"false_hits\": {}, "
        "\"tangent_mismatches\": {}, \"depth_error_median\": {}, \"depth_error_max\": {}, "
        "\"normal_error_median_degrees\": {}, \"normal_error_max_degrees\": {}, \"psnr_db\": {}}}",
        i ? "," : "", json_quote(r.label), json_quote(r.strategy), json_quote(r.error),
        fmt::join(r.seconds, ", "), json_number(r.median_seconds), json_number(r.min_seconds),
        json_number(r.max_seconds), json_number(mrays_per_second(r)), json_number(r.rays),
        json_number(r.evaluations), json_number(evals_per_ray(r)),
        json_number(m.evals_per_pixel_mean), json_number(m.evals_per_pixel_p99), m.reference_hits,
        m.false_misses, m.false_hits, m.tangent_mismatches, json_number(m.depth_error_median),
        json_number(m.depth_error_max), json_number(m.normal_error_median),
        json_number(m.normal_error_max), json_number(m.psnr));
  }
  return out + "\n  ]\n}\n";
}

std::string embedded_png(const std::string& dir, const std::string& file) {
  if (file.empty()) return {};
  return "data:image/png;base64," + base64(read_file((fs::path(dir) / file).string(), kMaxImageFileBytes));
}

std::string html(const std::string& dir, const CompareSetup& setup,
                 const std::vector<CompareRun>& runs, long tangent_pixels,
                 const std::string& svg) {
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>zeroset compare: "
      "{}</title><style>body{{font-family:sans-serif;margin:2em;color:#222}}"
      "table{{border-collapse:collapse;font-size:13px}}td,th{{border:1px solid #ccc;padding:3px "
      "6px;text-align:right}}td:first-child,th:first-child{{text-align:left}}"
      ".runs{{display:flex;flex-wrap:wrap;gap:18px;align-items:flex-start}}"
      ".run{{border:1px solid #ddd;padding:8px}}"
      ".run img{{image-rendering:pixelated;width:200px;margin:2px;vertical-align:top}}.key span{{padding:0 6px}}"
      "</style></head><body><h1>zeroset compare: {}</h1><p>{}</p><table><tr><th>run</th>",
      html_escape(setup.scene), html_escape(setup.scene),
      html_escape(setup_sentence(setup, tangent_pixels)));
  for (const auto& c : columns()) out += fmt::format("<th>{}</th>", c.title);
  out += "</tr>";
  for (const auto& r : runs) {
    out += fmt::format("<tr><td>{}</td>", html_escape(r.label));
    if (!r.error.empty()) {
      out += fmt::format("<td colspan=\"{}\">not run: {}</td></tr>", columns().size(),
                         html_escape(r.error));
      continue;
    }
    for (const auto& c : columns()) out += fmt::format("<td>{}</td>", c.cell(r));
    out += "</tr>";
  }
  out += "</table><h2>Speed against accuracy</h2>" + svg;
  out += fmt::format(
      "<h2>Images</h2><p>Per run: the image; evaluations per pixel (log scale 1 … {}); depth error "
      "(log scale {} … {}, dark where not both hit); hit mismatches: <span class=\"key\">"
      "<span style=\"background:#e33;color:#fff\">false miss</span><span "
      "style=\"background:#36f;color:#fff\">false hit</span><span "
      "style=\"background:#fc3\">tangent contact</span><span style=\"background:#888;color:#fff\">"
      "both hit</span><span style=\"background:#111;color:#fff\">both miss</span></span></p>",
      number(setup.evals_scale_hi), number(setup.depth_error_scale_lo),
      number(setup.depth_error_scale_hi));
  out += fmt::format("<div class=\"runs\"><div class=\"run\"><b>reference</b><br><img src=\"{}\" "
                     "alt=\"reference\"></div>",
                     embedded_png(dir, setup.reference_image));
  for (const auto& r : runs) {
    if (!r.error.empty()) continue;
    out += fmt::format("<div class=\"run\"><b>{}</b><br>", html_escape(r.label));
    for (const std::string* file : {&r.image, &r.evals_map, &r.depth_error_map, &r.mismatch_mask})
      out += fmt::format("<img src=\"{}\" alt=\"{}\">", embedded_png(dir, *file), *file);
    out += "</div>";
  }
  return out + "</div></body></html>\n";
}

/// The tangent-contact pixels the runs set aside (the same for every run: the reference's).
long tangent_pixels_of(const std::vector<CompareRun>& runs) {
  long tangent = 0;
  for (const auto& r : runs)
    if (r.error.empty()) tangent = r.metrics.tangent_pixels;
  return tangent;
}

}  // namespace

std::string compare_report_json(const CompareSetup& setup, const std::vector<CompareRun>& runs) {
  return json(setup, runs, tangent_pixels_of(runs));
}

void write_compare_report(const std::string& dir, const CompareSetup& setup,
                          const std::vector<CompareRun>& runs) {
  const long tangent = tangent_pixels_of(runs);
  const fs::path d(dir);
  write_file_atomically((d / "report.md").string(), markdown(setup, runs, tangent));
  write_file_atomically((d / "report.csv").string(), csv(runs));
  write_file_atomically((d / "report.json").string(), json(setup, runs, tangent));
  const std::string svg = pareto_svg(runs);
  write_file_atomically((d / "pareto.svg").string(), svg);
  write_file_atomically((d / "report.html").string(), html(dir, setup, runs, tangent, svg));
}

}  // namespace zs
