// scene/jsurf_reader: Java properties text into located keys and values, and their typed reading.
#include "scene/jsurf_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "core/text.h"

namespace zs {

std::string JsurfWarning::to_string() const {
  return fmt::format("{}: warning: {}", loc.to_string(), message);
}

namespace {

// ---------------------------------------------------------------------------------------------
// Java properties

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void append_utf8(std::string& out, unsigned code) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

/// A logical line: its characters with the source position of each.
struct LogicalLine {
  std::string text;
  std::vector<SourceLoc> locs;
};

/// Splits `text` into logical lines as Properties.load does (LineReader): comment and blank
/// lines dropped, a line ending in an odd number of backslashes joined with the next one minus
/// that line's leading blanks.
std::vector<LogicalLine> logical_lines(std::string_view text, const std::string& path) {
  // Natural lines, each with its 1-based number; \n, \r and \r\n end a line.
  std::vector<std::pair<std::string_view, int>> natural;
  size_t start = 0;
  int number = 1;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\n' || text[i] == '\r') {
      natural.emplace_back(text.substr(start, i - start), number++);
      if (i + 1 < text.size() && text[i] == '\r' && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  std::vector<LogicalLine> lines;
  bool continuing = false;
  for (const auto& [raw, line_number] : natural) {
    size_t first = 0;
    while (first < raw.size() && is_blank(raw[first])) ++first;
    if (!continuing) {
      if (first == raw.size()) continue;                        // blank
      if (raw[first] == '#' || raw[first] == '!') continue;     // comment
      lines.emplace_back();
    }
    // An odd run of trailing backslashes continues the line; the last one is dropped.
    size_t end = raw.size();
    size_t slashes = 0;
    while (slashes < end && raw[end - 1 - slashes] == '\\') ++slashes;
    continuing = slashes % 2 == 1;
    if (continuing) --end;
    LogicalLine& line = lines.back();
    for (size_t i = first; i < end; ++i) {
      line.text += raw[i];
      line.locs.push_back(SourceLoc{path, line_number, static_cast<int>(i) + 1});
    }
  }
  return lines;
}

/// Unescapes chars [from, to) of `line` into `out` (with positions); `\uXXXX` must be complete.
void unescape(const LogicalLine& line, size_t from, size_t to, std::string& out,
              std::vector<SourceLoc>* locs) {
  for (size_t i = from; i < to; ++i) {
    const SourceLoc& at = line.locs[i];
    char c = line.text[i];
    if (c != '\\' || i + 1 >= to) {
      out += c;
      if (locs) locs->push_back(at);
      continue;
    }
    c = line.text[++i];
    if (c == 'u') {
      unsigned code = 0;
      for (int k = 0; k < 4; ++k) {
        const int h = i + 1 < to ? hex_value(line.text[i + 1]) : -1;
        if (h < 0) fail(at, "malformed \\uXXXX escape: expected four hexadecimal digits");
        code = code * 16 + static_cast<unsigned>(h);
        ++i;
      }
      const size_t before = out.size();
      append_utf8(out, code);
      if (locs) locs->insert(locs->end(), out.size() - before, at);
      continue;
    }
    switch (c) {
      case 't': out += '\t'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 'f': out += '\f'; break;
      default: out += c; break;  // \\ \= \: \# \! \  and any other character stand for themselves
    }
    if (locs) locs->push_back(at);
  }
}
// ---------------------------------------------------------------------------------------------
// Values

using Token = ValueToken;

std::vector<Token> tokens_of(const Property& p) {
  std::vector<Token> tokens;
  const std::string& v = p.value;
  size_t i = 0;
  while (i < v.size()) {
    while (i < v.size() && std::isspace(static_cast<unsigned char>(v[i]))) ++i;
    if (i == v.size()) break;
    const size_t start = i;
    while (i < v.size() && !std::isspace(static_cast<unsigned char>(v[i]))) ++i;
    tokens.push_back({v.substr(start, i - start), p.value_char_locs[start]});
  }
  return tokens;
}

/// A number as Java's Double.parseDouble / Scanner read it (decimal, optional exponent, an
/// optional trailing f/F/d/D as Java allows); anything else is an error at the token.
double to_number(const Token& token, const std::string& key) {
  std::string text = token.text;
  if (!text.empty() && std::strchr("fFdD", text.back()) != nullptr) text.pop_back();
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  const bool hexadecimal = text.find_first_of("xX") != std::string::npos;
  if (text.empty() || end != begin + text.size() || hexadecimal || !std::isfinite(value)) {
    fail(token.loc, fmt::format("{}: expected a number, got '{}'", key, token.text));
  }
  return value;
}

}  // namespace

std::vector<Property> parse_properties(std::string_view text, const std::string& path) {
  std::vector<Property> properties;
  for (const LogicalLine& line : logical_lines(text, path)) {
    // The key ends at the first unescaped '=', ':' or blank (Properties.load).
    const std::string& t = line.text;
    size_t i = 0;
    bool escaped = false;
    for (; i < t.size(); ++i) {
      if (escaped) { escaped = false; continue; }
      if (t[i] == '\\') { escaped = true; continue; }
      if (t[i] == '=' || t[i] == ':' || is_blank(t[i])) break;
    }
    Property p;
    p.key_loc = line.locs.front();
    unescape(line, 0, i, p.key, nullptr);
    // Blanks, then at most one '=' or ':', then blanks.
    size_t v = i;
    while (v < t.size() && is_blank(t[v])) ++v;
    if (v < t.size() && (t[v] == '=' || t[v] == ':')) {
      ++v;
      while (v < t.size() && is_blank(t[v])) ++v;
    }
    if (v < t.size()) {
      p.value_loc = line.locs[v];
    } else {
      p.value_loc = line.locs.back();
      ++p.value_loc.column;
    }
    unescape(line, v, t.size(), p.value, &p.value_char_locs);
    properties.push_back(std::move(p));
  }
  return properties;
}

JsurfReader::JsurfReader(std::vector<Property> properties, std::vector<JsurfWarning>& warnings)
    : warnings_(warnings) {
  for (Property& p : properties) {
    auto [it, inserted] = by_key_.try_emplace(p.key, p);
    if (!inserted) {
      // Properties.load keeps the last value of a key.
      warn(p.key_loc, fmt::format("'{}' is given again (first at line {}); the later value "
                                  "wins, as in SURFER",
                                  p.key, it->second.key_loc.line));
      it->second = p;
    }
  }
}

const Property* JsurfReader::get(const std::string& key) {
  used_.insert(key);
  const auto it = by_key_.find(key);
  return it == by_key_.end() ? nullptr : &it->second;
}

std::optional<double> JsurfReader::number(const std::string& key) {
  const Property* p = get(key);
  if (!p) return std::nullopt;
  const auto tokens = tokens_of(*p);
  if (tokens.empty()) fail(p->value_loc, fmt::format("{}: expected a number, got nothing", key));
  extra(*p, tokens, 1);
  return to_number(tokens[0], key);
}

std::optional<std::vector<double>> JsurfReader::numbers(const std::string& key, size_t n) {
  const Property* p = get(key);
  if (!p) return std::nullopt;
  const auto tokens = tokens_of(*p);
  if (tokens.size() < n) {
    fail(tokens.empty() ? p->value_loc : tokens.back().loc,
         fmt::format("{}: expected {} numbers, got {}", key, n, tokens.size()));
  }
  extra(*p, tokens, n);
  std::vector<double> values;
  for (size_t i = 0; i < n; ++i) values.push_back(to_number(tokens[i], key));
  return values;
}

std::optional<glm::dvec3> JsurfReader::vec3(const std::string& key) {
  auto v = numbers(key, 3);
  if (!v) return std::nullopt;
  return glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<glm::dvec3> JsurfReader::color(const std::string& key) {
  const auto c = vec3(key);
  if (!c) return std::nullopt;
  for (int i = 0; i < 3; ++i) {
    if ((*c)[i] < 0) {
      fail(tokens_of(*get(key))[static_cast<size_t>(i)].loc,
           fmt::format("{}: colour components must not be negative, got {}", key, (*c)[i]));
    }
  }
  return c;
}

std::optional<glm::dmat4> JsurfReader::matrix(const std::string& key) {
  const auto v = numbers(key, 16);
  if (!v) return std::nullopt;
  glm::dmat4 m(1.0);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m[col][row] = (*v)[static_cast<size_t>(row * 4 + col)];
  return m;
}

std::optional<std::string> JsurfReader::word(const std::string& key,
                                             const std::vector<std::string>& names) {
  const Property* p = get(key);
  if (!p) return std::nullopt;
  const auto tokens = tokens_of(*p);
  if (tokens.size() != 1 || std::find(names.begin(), names.end(), tokens[0].text) == names.end()) {
    const std::string got = tokens.empty() ? std::string() : tokens[0].text;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : " or ") + n;
    fail(tokens.empty() ? p->value_loc : tokens[0].loc,
         fmt::format("{}: expected {}, got '{}'{}", key, list, p->value, did_you_mean(got, names)));
  }
  return tokens[0].text;
}

void JsurfReader::warn(const SourceLoc& loc, std::string message) {
  warnings_.push_back({loc, std::move(message)});
}

void JsurfReader::warn_unknown(const std::vector<std::string>& known,
                               const std::vector<Property>& in_order) {
  for (const Property& p : in_order) {
    if (used_.count(p.key) != 0) continue;
    used_.insert(p.key);  // a duplicate was warned about already
    warn(p.key_loc, fmt::format("unknown key '{}' is ignored{}", p.key, did_you_mean(p.key, known)));
  }
}

void JsurfReader::extra(const Property& p, const std::vector<ValueToken>& tokens, size_t n) {
  if (tokens.size() > n)
    warn(tokens[n].loc, fmt::format("{}: {} number{} expected; the rest ('{}'…) is ignored, as "
                                    "in SURFER",
                                    p.key, n, n == 1 ? "" : "s", tokens[n].text));
}

}  // namespace zs
