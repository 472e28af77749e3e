// scene/jsurf_reader: the reader of SURFER's .jsurf files — Java properties text into keys and
// values with their places, and typed access to them (numbers, colours, matrices, enum words)
// that warns as SURFER's own reader would silently cope. What the keys mean is scene/jsurf's.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/error.h"

namespace zs {

/// Something in a .jsurf file that was read but is not taken over exactly (an unknown key, a
/// duplicate, an ignored extra number); printed by the caller as "file:line:col: warning: …".
struct JsurfWarning {
  SourceLoc loc;
  std::string message;
  /// "file:line:col: warning: message".
  std::string to_string() const;
};

/// One `key = value` of a Java properties text, after escapes and line continuations.
struct Property {
  std::string key;
  std::string value;
  SourceLoc key_loc;
  SourceLoc value_loc;  ///< the value's first character (or where it would be when empty)
  /// The source position of each byte of `value` (escapes and continuations move them apart).
  std::vector<SourceLoc> value_char_locs;
};

/// Java `Properties.load` syntax (java.util.Properties#load(Reader)): `#`/`!` comment lines,
/// `key=value`, `key: value` or `key value`, backslash escapes (\t \n \r \f \uXXXX, else the
/// character itself) and lines continued by an odd number of trailing backslashes. Properties in
/// file order; a malformed \u escape is an input error at its place.
std::vector<Property> parse_properties(std::string_view text, const std::string& path);

/// A whitespace-separated token of a value, with its place.
struct ValueToken {
  std::string text;
  SourceLoc loc;
};

/// The properties by key (the last of a duplicated key wins, with a warning, as in
/// Properties.load), read as the values SURFER's BasicIO reads; a malformed value is an input
/// error at its token. Remembers which keys were read, for warn_unknown.
class JsurfReader {
 public:
  JsurfReader(std::vector<Property> properties, std::vector<JsurfWarning>& warnings);

  /// The property, or null; marks the key as read.
  const Property* get(const std::string& key);
  std::optional<double> number(const std::string& key);
  /// `n` numbers; fewer is an error (Scanner would throw), more a warning (Scanner ignores them).
  std::optional<std::vector<double>> numbers(const std::string& key, size_t n);
  std::optional<glm::dvec3> vec3(const std::string& key);
  /// A colour: three numbers in [0, 1] as SURFER's colour chooser writes them.
  std::optional<glm::dvec3> color(const std::string& key);
  /// Sixteen numbers, row by row (BasicIO.fromMatrix4dString), as a glm (column-major) matrix.
  std::optional<glm::dmat4> matrix(const std::string& key);
  /// One of `names` (an enum value, matched exactly as Java's valueOf does).
  std::optional<std::string> word(const std::string& key, const std::vector<std::string>& names);

  void warn(const SourceLoc& loc, std::string message);
  /// Every key not read, in file order, with a "did you mean" among the keys that were read.
  void warn_unknown(const std::vector<std::string>& known, const std::vector<Property>& in_order);

  const std::map<std::string, Property>& all() const { return by_key_; }

 private:
  void extra(const Property& p, const std::vector<ValueToken>& tokens, size_t n);

  std::map<std::string, Property> by_key_;
  std::set<std::string> used_;
  std::vector<JsurfWarning>& warnings_;
};

}  // namespace zs
