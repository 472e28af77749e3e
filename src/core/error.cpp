#include "core/error.h"

#include <algorithm>

#include <fmt/format.h>

namespace zs {

std::string SourceLoc::to_string() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += fmt::format(":{}", line);
    if (column > 0) out += fmt::format(":{}", column);
  }
  return out;
}

static std::string compose(const SourceLoc& loc, const std::string& message) {
  return fmt::format("{}: error: {}", loc.to_string(), message);
}

Error::Error(SourceLoc loc, const std::string& message, ErrorKind kind)
    : std::runtime_error(compose(loc, message)),
      loc_(std::move(loc)),
      message_(message),
      kind_(kind) {}

Error& Error::with_excerpt(std::string excerpt, int column) {
  excerpt_ = std::move(excerpt);
  excerpt_column_ = column;
  return *this;
}

namespace {

/// The byte offset of code point `n` (0-based) of UTF-8 `text`, or its size.
size_t offset_of_code_point(const std::string& text, size_t n) {
  size_t i = 0;
  for (; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;
    if (n-- == 0) return i;
  }
  return text.size();
}

}  // namespace

std::string Error::report() const {
  std::string out = what();
  if (excerpt_.empty()) return out;
  // A window of the line around the column, so that a line of megabytes gives a line of text.
  size_t length = 0;
  for (const char c : excerpt_) length += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  const size_t column = excerpt_column_ > 0 ? static_cast<size_t>(excerpt_column_) : 1;
  size_t first = 0, last = length;  // code points shown: [first, last)
  if (length > kMaxExcerptWidth) {
    first = column > kMaxExcerptWidth / 2 ? column - kMaxExcerptWidth / 2 : 0;
    first = std::min(first, length - kMaxExcerptWidth);
    last = first + kMaxExcerptWidth;
  }
  const std::string before = first > 0 ? "…" : "";
  const std::string after = last < length ? "…" : "";
  const size_t begin = offset_of_code_point(excerpt_, first);
  out += "\n    " + before + excerpt_.substr(begin, offset_of_code_point(excerpt_, last) - begin) + after;
  if (excerpt_column_ > 0)
    out += "\n    " + std::string(column - 1 - first + (first > 0 ? 1 : 0), ' ') + "^";
  return out;
}

void fail(const SourceLoc& loc, const std::string& message) { throw Error(loc, message); }

}  // namespace zs
