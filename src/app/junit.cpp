// JUnit XML of a batch run, in the shape Jenkins' JUnit plugin and GitLab's test reports read:
// <testsuites> holding one <testsuite> with a <testcase> per scene; a difference or a missing
// reference is a <failure>, a scene that could not be read or rendered an <error>, and the
// numbers go to <system-out>. A scene whose reference --update wrote counts as passed (the
// exit code agrees), its <system-out> saying what it was.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "app/batch.h"

namespace zs {
namespace {

/// `text` escaped for XML text and double-quoted attributes; characters XML 1.0 cannot hold
/// (controls other than tab, newline, carriage return) become '?'. In attributes, newlines and
/// tabs are written as character references so that they survive attribute normalisation.
std::string xml_escape(std::string_view text, bool attribute = true) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += attribute ? "&#10;" : "\n"; break;
      case '\t': out += attribute ? "&#9;" : "\t"; break;
      case '\r': out += "&#13;"; break;
      default:
        out += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
    }
  }
  return out;
}

/// The same for element text, where newlines and tabs stay as they are.
std::string xml_text(std::string_view text) { return xml_escape(text, false); }

std::string seconds(double s) { return fmt::format("{:.3f}", s); }

/// "zeroset.batch.scenes" for tests/scenes or tests/scenes.toml: groups the cases in CI views.
std::string class_name(const std::string& source) {
  std::string stem = std::filesystem::path(source).lexically_normal().filename().stem().string();
  if (stem.empty()) stem = std::filesystem::path(source).lexically_normal().parent_path().filename().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  return "zeroset.batch." + stem;
}

std::string numbers(const BatchOutcome& o) {
  // No time here: it is the testcase's time attribute, and runs differ only in their times.
  std::string out = fmt::format("scene: {}\nsize: {}x{}\n", o.file, o.width, o.height);
  if (o.status == BatchStatus::pass || o.status == BatchStatus::warn ||
      o.status == BatchStatus::fail) {
    const CompareResult& c = o.compare;
    out += fmt::format(
        "max error: {:.6g}\nmean error: {:.6g}\nPSNR: {}\nfailing pixels: {} of {} (> {:.6g})\n"
        "warning pixels: {} (> {:.6g})\n",
        c.max_error, c.mean_error, std::isfinite(c.psnr) ? fmt::format("{:.2f} dB", c.psnr) : "inf",
        c.failing_pixels, c.pixels, o.thresholds.fail, c.warning_pixels, o.thresholds.warn);
  }
  out += fmt::format("status: {}{}\n", status_name(o.status), o.updated ? " (reference updated)" : "");
  if (!o.message.empty()) out += "message: " + o.message + "\n";
  return out;
}

std::string testcase(const BatchOutcome& o, const std::string& classname) {
  std::string out = fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"{}\" file=\"{}\">\n",
                                xml_escape(o.name), xml_escape(classname), seconds(o.render_seconds),
                                xml_escape(o.file));
  const bool difference = o.status == BatchStatus::fail || o.status == BatchStatus::missing_reference;
  if (difference && !o.updated)
    out += fmt::format("      <failure message=\"{}\" type=\"{}\">{}</failure>\n",
                       xml_escape(o.message), status_name(o.status), xml_text(o.message));
  if (o.status == BatchStatus::error)
    out += fmt::format("      <error message=\"{}\" type=\"error\">{}</error>\n",
                       xml_escape(o.message), xml_text(o.message));
  out += fmt::format("      <system-out>{}</system-out>\n", xml_text(numbers(o)));
  return out + "    </testcase>\n";
}

}  // namespace

std::string junit_xml(const BatchRun& run) {
  int failures = 0, errors = 0;
  for (const BatchOutcome& o : run.scenes) {
    const bool difference =
        o.status == BatchStatus::fail || o.status == BatchStatus::missing_reference;
    if (difference && !o.updated) ++failures;
    if (o.status == BatchStatus::error) ++errors;
  }
  const std::string counts =
      fmt::format("tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" time=\"{}\"",
                  run.scenes.size(), failures, errors, seconds(run.seconds));
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format("<testsuites name=\"zeroset batch\" {}>\n", counts);
  out += fmt::format("  <testsuite name=\"{}\" {}>\n", xml_escape(run.source), counts);
  const std::string classname = class_name(run.source);
  for (const BatchOutcome& o : run.scenes) out += testcase(o, classname);
  out += "  </testsuite>\n</testsuites>\n";
  return out;
}

}  // namespace zs
