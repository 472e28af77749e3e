// core/error: the one exception type of zeroset and the place it points at.
// Every bad input is reported as "file:line:col: error: message" (docs/architecture.md §4).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace zs {

/// A position in an input text; line and column are 1-based, 0 means "unknown".
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:col", dropping the parts that are unknown.
  std::string to_string() const;
};

/// What kind of failure an error is; decides the exit code of the program.
enum class ErrorKind {
  input,    ///< bad input (scene, equation, option): exit code 2
  runtime,  ///< a failure while running (I/O, out of memory, ...): exit code 1
};

/// How many characters of an excerpt report() shows, around the column.
constexpr size_t kMaxExcerptWidth = 120;

/// A located error. `excerpt` is an optional line of text (an equation, a source line) to print
/// under the message with a caret at `excerpt_column` (1-based; 0 prints no caret).
class Error : public std::runtime_error {
 public:
  Error(SourceLoc loc, const std::string& message, ErrorKind kind = ErrorKind::input);

  const SourceLoc& loc() const { return loc_; }
  const std::string& message() const { return message_; }
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return kind_ == ErrorKind::input ? 2 : 1; }

  /// Attach a line of text with a caret under `column` (1-based).
  Error& with_excerpt(std::string excerpt, int column);
  const std::string& excerpt() const { return excerpt_; }
  int excerpt_column() const { return excerpt_column_; }

  /// The full report: "file:line:col: error: message", then the excerpt and caret if any (at
  /// most kMaxExcerptWidth characters of it around the column, "…" marking what is cut).
  std::string report() const;

 private:
  SourceLoc loc_;
  std::string message_;
  ErrorKind kind_;
  std::string excerpt_;
  int excerpt_column_ = 0;
};

/// Throws an input error at `loc`.
[[noreturn]] void fail(const SourceLoc& loc, const std::string& message);

}  // namespace zs
