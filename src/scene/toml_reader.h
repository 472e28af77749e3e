// scene/toml_reader: typed, located reads from a parsed TOML document — the generic half of
// scene_file. A TableReader remembers every key it was asked for; any other key is an error.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <toml++/toml.h>

#include "core/error.h"
#include "scene/scene_desc.h"

namespace zs {

/// A vec3 read from `[x, y, z]`, with the place of the array and of each component.
struct Vec3Value {
  glm::dvec3 value{0};
  SourceLoc loc;
  std::array<SourceLoc, 3> component_locs;
};

/// A parsed TOML text that still knows its path and raw text, so that nodes can be located
/// exactly (file:line:col) and string contents can be located inside their quotes.
class TomlDocument {
 public:
  /// Parses `text`; a TOML syntax error throws zs::Error at the parser's line:column.
  TomlDocument(std::string_view text, std::string path);

  const toml::table& root() const { return root_; }
  const std::string& path() const { return path_; }

  /// Where a node begins (for a string: its opening quote; for a table: its header).
  SourceLoc loc(const toml::node& node) const;
  /// Where a key is written.
  SourceLoc loc(const toml::key& key) const;
  /// Where the contents of a string value begin: just inside the quotes, or for a multi-line
  /// string the first character TOML keeps (after the trimmed newline and `\` line continuations).
  SourceLoc string_contents_loc(const toml::node& string_node) const;

 private:
  /// Byte offset of (line, column) in the text; toml++ counts columns in code points.
  size_t offset_of(int line, int column) const;

  std::string path_;
  std::string text_;
  std::vector<size_t> line_starts_;
  toml::table root_;
};

/// Line `line` (1-based) of `text` without its line break or byte order mark, tabs shown as one
/// space (toml++ counts a tab as one column, so a caret under column c still lines up); "" if out
/// of range. For the excerpt under an error message.
std::string source_line(std::string_view text, int line);

/// A TOML node's type as a user would name it: "string", "integer", "float", "table", ...
std::string_view type_name(const toml::node& node);

// Typed reads of one node. `what` names the value in messages, e.g. "'fov'" or
// "strategy option 'step'"; each error is at the node.

/// An integer or a float, finite.
Located<double> read_number(const TomlDocument& doc, const toml::node& node, std::string_view what);
/// An integer (a float is rejected even when it is whole: `width = 800.0`).
Located<std::int64_t> read_integer(const TomlDocument& doc, const toml::node& node,
                                   std::string_view what);
/// A string; `loc` is the opening quote (use TomlDocument::string_contents_loc for the inside).
Located<std::string> read_string(const TomlDocument& doc, const toml::node& node,
                                 std::string_view what);
/// An array of exactly three numbers.
Vec3Value read_vec3(const TomlDocument& doc, const toml::node& node, std::string_view what);
/// The vector of a colour-like key: each component in [0, kMaxSceneQuantity], else an error at
/// that component naming `key`.
glm::dvec3 nonnegative(const Vec3Value& value, std::string_view key);
/// A table (standard or inline).
const toml::table& read_table(const TomlDocument& doc, const toml::node& node,
                              std::string_view what);

/// A table's entries in the order they are written (a toml::table iterates in key order), so that
/// of several bad entries the first one in the file is reported.
std::vector<std::pair<const toml::key*, const toml::node*>> entries_in_file_order(
    const TomlDocument& doc, const toml::table& table);

/// Reads one table of a document, recording which keys were asked for (present or not), so that
/// the rest can be rejected as unknown with a "did you mean" among the asked-for ones — the idea of
/// pbrt-v4's ParameterDictionary::ReportUnused.
class TableReader {
 public:
  /// `context` names the table in messages: "[render]", "[[object]]", "bounds".
  TableReader(const TomlDocument& doc, const toml::table& table, std::string context);

  const TomlDocument& doc() const { return doc_; }
  const toml::table& table() const { return table_; }
  const std::string& context() const { return context_; }
  /// Where the table is written (its header, or the `{` of an inline table).
  SourceLoc loc() const { return doc_.loc(table_); }

  /// The value under `key`, or null; `key` becomes known either way.
  const toml::node* get(std::string_view key);
  /// Where `key` is written (the table's location if it is absent).
  SourceLoc key_loc(std::string_view key) const;

  std::optional<Located<double>> number(std::string_view key);
  std::optional<Located<std::int64_t>> integer(std::string_view key);
  std::optional<Located<std::string>> string(std::string_view key);
  std::optional<Vec3Value> vec3(std::string_view key);
  /// A sub-table (standard or inline); null when absent.
  const toml::table* table(std::string_view key);

  /// If `key` is present: an error at the key, "'key' is not supported yet" plus `detail`.
  void reject_unsupported(std::string_view key, std::string_view detail = {});
  /// The keys never asked for, in the order they are written in the file.
  std::vector<const toml::key*> unknown_keys() const;
  /// Throws at the first unknown key: "unknown key 'widht' in [render] (did you mean 'width'?)".
  void reject_unknown() const;
  /// The keys asked for so far, in the order they were asked.
  const std::vector<std::string>& known_keys() const { return known_; }

 private:
  const TomlDocument& doc_;
  const toml::table& table_;
  std::string context_;
  std::vector<std::string> known_;
};

}  // namespace zs
