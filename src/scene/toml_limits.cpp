#include "scene/toml_limits.h"

#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace zs {
namespace {

/// A lexer that knows only what bounds need: where keys are, where strings and comments are
/// (their dots and brackets do not count), and how deep arrays and inline tables are open.
class StructureScanner {
 public:
  StructureScanner(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  void run() {
    bool expect_key = true;  // at the start of a top-level line, or after '{' or ',' in one
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == ' ' || c == '\t' || c == '\r') {
        advance();
      } else if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
      } else if (c == '\n') {
        advance();
        if (open_.empty()) expect_key = true;
      } else if (expect_key) {
        expect_key = false;
        if (open_.empty() && c == '[') {  // [table] or [[array of tables]]
          advance();
          if (peek() == '[') advance();
          scan_key();
        } else if (!open_.empty() && open_.back() == '{' && c == '}') {
          close();
        } else {
          scan_key();
          if (peek() == '=') advance();
        }
      } else if (c == '"' || c == '\'') {
        skip_string();
      } else if (c == '[' || c == '{') {
        if (open_.size() >= kMaxTomlNesting)
          throw Error(here(), fmt::format("arrays and inline tables are nested more than {} deep",
                                          kMaxTomlNesting));
        open_.push_back(c);
        advance();
        expect_key = c == '{';
      } else if (c == ']' || c == '}') {
        close();
      } else {
        advance();
        if (c == ',' && !open_.empty() && open_.back() == '{') expect_key = true;
      }
    }
  }

 private:
  char peek(size_t ahead = 0) const {
    return i_ + ahead < text_.size() ? text_[i_ + ahead] : '\0';
  }

  /// Columns count code points, as toml++'s do: a UTF-8 continuation byte is no new column.
  void advance() {
    const char c = text_[i_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else if (i_ >= text_.size() || (static_cast<unsigned char>(text_[i_]) & 0xC0) != 0x80) {
      ++column_;
    }
  }

  SourceLoc here() const { return SourceLoc{path_, line_, column_}; }

  void close() {
    if (!open_.empty()) open_.pop_back();
    advance();
  }

  /// A bare, quoted or dotted key, up to what ends it ('=', ']', the line, …).
  void scan_key() {
    const SourceLoc start = here();
    const size_t begin = i_;
    size_t parts = 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '=' || c == ']' || c == '}' || c == '[' || c == '{' || c == ',' || c == '#' ||
          c == '\n')
        break;
      if (c == '"' || c == '\'') {
        skip_string();
      } else {
        if (c == '.' && ++parts > kMaxTomlKeyParts)
          throw Error(start, fmt::format("a dotted key or table header of more than {} parts",
                                         kMaxTomlKeyParts));
        advance();
      }
      if (i_ - begin > kMaxTomlKeyLength)
        throw Error(start, fmt::format("a key longer than {} bytes", kMaxTomlKeyLength));
    }
  }

  /// A basic or literal string, single- or multi-line; an unterminated one ends the scan.
  void skip_string() {
    const char quote = text_[i_];
    const bool multi = peek(1) == quote && peek(2) == quote;
    for (int k = 0; k < (multi ? 3 : 1); ++k) advance();
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\\' && quote == '"') {
        advance();
        if (i_ < text_.size()) advance();
      } else if (c == quote && (!multi || (peek(1) == quote && peek(2) == quote))) {
        // A multi-line string may end in up to two more quotes (""""" is legal): take them.
        for (int k = 0; k < (multi ? 3 : 1); ++k) advance();
        while (multi && peek() == quote) advance();
        return;
      } else if (c == '\n' && !multi) {
        return;  // unterminated: the parser says so
      } else {
        advance();
      }
    }
  }

  std::string_view text_;
  const std::string& path_;
  size_t i_ = 0;
  int line_ = 1, column_ = 1;
  std::vector<char> open_;  ///< '[' or '{' for each array or inline table open
};

}  // namespace

void check_toml_structure(std::string_view text, const std::string& path) {
  StructureScanner(text, path).run();
}

}  // namespace zs
