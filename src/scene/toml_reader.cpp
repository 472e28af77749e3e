#include "scene/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/text.h"
#include "scene/toml_limits.h"

namespace zs {

namespace {

constexpr std::string_view utf8_bom = "\xEF\xBB\xBF";

bool is_continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

/// "Error while parsing array: expected ..." → "TOML syntax error while parsing array: expected ...".
std::string syntax_message(std::string_view description) {
  constexpr std::string_view prefix = "Error ";
  if (description.substr(0, prefix.size()) == prefix) {
    return "TOML syntax error " + std::string(description.substr(prefix.size()));
  }
  return "TOML syntax error: " + std::string(description);
}

SourceLoc make_loc(const std::string& path, const toml::source_position& pos) {
  return SourceLoc{path, static_cast<int>(pos.line), static_cast<int>(pos.column)};
}

bool before(const SourceLoc& a, const SourceLoc& b) {
  return std::pair(a.line, a.column) < std::pair(b.line, b.column);
}

}  // namespace

TomlDocument::TomlDocument(std::string_view text, std::string path)
    : path_(std::move(path)), text_(text) {
  line_starts_.push_back(0);
  for (size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
  check_toml_structure(text_, path_);  // toml++ recurses per key part (toml_limits.h)
  try {
    // A std::string path, not a literal: parse(sv, "literal") is ambiguous (preflight [4]).
    root_ = toml::parse(text_, std::string(path_));
  } catch (const toml::parse_error& e) {
    throw Error(make_loc(path_, e.source().begin), syntax_message(e.description()));
  }
}

SourceLoc TomlDocument::loc(const toml::node& node) const {
  return make_loc(path_, node.source().begin);
}

SourceLoc TomlDocument::loc(const toml::key& key) const {
  return make_loc(path_, key.source().begin);
}

size_t TomlDocument::offset_of(int line, int column) const {
  if (line < 1 || static_cast<size_t>(line) > line_starts_.size()) return text_.size();
  size_t p = line_starts_[static_cast<size_t>(line) - 1];
  // toml++ does not count a byte order mark as a column.
  if (line == 1 && std::string_view(text_).substr(0, utf8_bom.size()) == utf8_bom) {
    p += utf8_bom.size();
  }
  for (int c = 1; c < column && p < text_.size() && text_[p] != '\n'; ++c) {
    ++p;
    while (p < text_.size() && is_continuation_byte(text_[p])) ++p;
  }
  return p;
}

SourceLoc TomlDocument::string_contents_loc(const toml::node& string_node) const {
  SourceLoc at = loc(string_node);
  size_t p = offset_of(at.line, at.column);
  const std::string_view rest = std::string_view(text_).substr(std::min(p, text_.size()));
  const bool multi_line = rest.substr(0, 3) == R"(""")" || rest.substr(0, 3) == "'''";
  if (!multi_line) {
    if (!rest.empty() && (rest[0] == '"' || rest[0] == '\'')) ++at.column;
    return at;
  }
  const bool basic = rest[0] == '"';
  p += 3;
  at.column += 3;
  auto newline_at = [&](size_t q) {
    return q < text_.size() &&
           (text_[q] == '\n' || (text_[q] == '\r' && q + 1 < text_.size() && text_[q + 1] == '\n'));
  };
  auto skip_newline = [&] {
    p += text_[p] == '\r' ? 2 : 1;
    ++at.line;
    at.column = 1;
  };
  // TOML trims a newline right after the opening delimiter.
  if (newline_at(p)) skip_newline();
  // In a basic string a `\` that ends a line is trimmed with all whitespace and newlines after it.
  while (basic && p < text_.size() && text_[p] == '\\') {
    size_t q = p + 1;
    while (q < text_.size() && (text_[q] == ' ' || text_[q] == '\t')) ++q;
    if (!newline_at(q)) break;  // an escape such as \t: the contents start at the backslash
    at.column += static_cast<int>(q - p);
    p = q;
    while (p < text_.size()) {
      if (newline_at(p)) {
        skip_newline();
      } else if (text_[p] == ' ' || text_[p] == '\t') {
        ++p;
        ++at.column;
      } else {
        break;
      }
    }
  }
  return at;
}

std::string source_line(std::string_view text, int line) {
  if (line < 1) return {};
  if (text.substr(0, utf8_bom.size()) == utf8_bom) text.remove_prefix(utf8_bom.size());
  for (int l = 1; l < line; ++l) {
    const size_t newline = text.find('\n');
    if (newline == std::string_view::npos) return {};
    text.remove_prefix(newline + 1);
  }
  std::string out(text.substr(0, text.find('\n')));
  if (!out.empty() && out.back() == '\r') out.pop_back();
  std::replace(out.begin(), out.end(), '\t', ' ');
  return out;
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

Located<double> read_number(const TomlDocument& doc, const toml::node& node,
                            std::string_view what) {
  if (!node.is_number()) {
    fail(doc.loc(node), fmt::format("expected a number for {}, got {}", what, type_name(node)));
  }
  const double value = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                         : node.as_floating_point()->get();
  if (!std::isfinite(value)) {
    fail(doc.loc(node), fmt::format("expected a finite number for {}, got {}", what, value));
  }
  return {value, doc.loc(node)};
}

Located<std::int64_t> read_integer(const TomlDocument& doc, const toml::node& node,
                                   std::string_view what) {
  if (const auto* integer = node.as_integer()) return {integer->get(), doc.loc(node)};
  if (const auto* real = node.as_floating_point()) {
    fail(doc.loc(node),
         fmt::format("expected an integer for {}, got float {}", what, real->get()));
  }
  fail(doc.loc(node), fmt::format("expected an integer for {}, got {}", what, type_name(node)));
}

Located<std::string> read_string(const TomlDocument& doc, const toml::node& node,
                                 std::string_view what) {
  if (const auto* text = node.as_string()) return {text->get(), doc.loc(node)};
  fail(doc.loc(node), fmt::format("expected a string for {}, got {}", what, type_name(node)));
}

glm::dvec3 nonnegative(const Vec3Value& value, std::string_view key) {
  for (int i = 0; i < 3; ++i) {
    if (value.value[i] < 0)
      fail(value.component_locs[static_cast<size_t>(i)],
           fmt::format("{} components must not be negative, got {}", key, value.value[i]));
    if (value.value[i] > kMaxSceneQuantity)
      fail(value.component_locs[static_cast<size_t>(i)],
           fmt::format("{} components must be at most {:.0e}, got {}", key, kMaxSceneQuantity,
                       value.value[i]));
  }
  return value.value;
}

Vec3Value read_vec3(const TomlDocument& doc, const toml::node& node, std::string_view what) {
  const auto* array = node.as_array();
  if (array == nullptr) {
    fail(doc.loc(node),
         fmt::format("expected an array of 3 numbers for {}, got {}", what, type_name(node)));
  }
  if (array->size() != 3) {
    fail(doc.loc(node), fmt::format("expected 3 numbers [x, y, z] for {}, got {}", what,
                                    array->size()));
  }
  Vec3Value out;
  out.loc = doc.loc(node);
  for (int i = 0; i < 3; ++i) {
    Located<double> component = read_number(doc, (*array)[static_cast<size_t>(i)], what);
    out.value[i] = component.value;
    out.component_locs[static_cast<size_t>(i)] = component.loc;
  }
  return out;
}

const toml::table& read_table(const TomlDocument& doc, const toml::node& node,
                              std::string_view what) {
  if (const auto* table = node.as_table()) return *table;
  fail(doc.loc(node), fmt::format("expected a table for {}, got {}", what, type_name(node)));
}

std::vector<std::pair<const toml::key*, const toml::node*>> entries_in_file_order(
    const TomlDocument& doc, const toml::table& table) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (const auto& [key, value] : table) entries.emplace_back(&key, &value);
  std::stable_sort(entries.begin(), entries.end(), [&](const auto& a, const auto& b) {
    return before(doc.loc(*a.first), doc.loc(*b.first));
  });
  return entries;
}

TableReader::TableReader(const TomlDocument& doc, const toml::table& table, std::string context)
    : doc_(doc), table_(table), context_(std::move(context)) {}

const toml::node* TableReader::get(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  return table_.get(key);
}

SourceLoc TableReader::key_loc(std::string_view key) const {
  auto it = table_.find(key);
  return it == table_.end() ? loc() : doc_.loc(it->first);
}

static std::string quoted(std::string_view key) { return fmt::format("'{}'", key); }

std::optional<Located<double>> TableReader::number(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  return read_number(doc_, *node, quoted(key));
}

std::optional<Located<std::int64_t>> TableReader::integer(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  return read_integer(doc_, *node, quoted(key));
}

std::optional<Located<std::string>> TableReader::string(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  return read_string(doc_, *node, quoted(key));
}

std::optional<Vec3Value> TableReader::vec3(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  return read_vec3(doc_, *node, quoted(key));
}

const toml::table* TableReader::table(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return nullptr;
  return &read_table(doc_, *node, quoted(key));
}

void TableReader::reject_unsupported(std::string_view key, std::string_view detail) {
  if (get(key) == nullptr) return;
  std::string message = fmt::format("'{}' in {} is not supported yet", key, context_);
  if (!detail.empty()) message += fmt::format(" ({})", detail);
  fail(key_loc(key), message);
}

std::vector<const toml::key*> TableReader::unknown_keys() const {
  std::vector<const toml::key*> unknown;
  for (const auto& [key, value] : entries_in_file_order(doc_, table_)) {
    if (std::find(known_.begin(), known_.end(), key->str()) == known_.end()) {
      unknown.push_back(key);
    }
  }
  return unknown;
}

void TableReader::reject_unknown() const {
  const auto unknown = unknown_keys();
  if (unknown.empty()) return;
  const std::string name(unknown.front()->str());
  fail(doc_.loc(*unknown.front()),
       fmt::format("unknown key '{}' in {}{}", name, context_, did_you_mean(name, known_)));
}

}  // namespace zs
