// scene/toml_limits: bounds on a TOML text's structure, checked before toml++ sees it. toml++
// parses a dotted key or table header recursively, one frame per component, so ~30 000
// components overflow the stack; a bound here turns that into a located error.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace zs {

/// Components of one dotted key or table header (`a.b.c` has 3).
constexpr std::size_t kMaxTomlKeyParts = 64;
/// Characters of one key, dots and quotes included.
constexpr std::size_t kMaxTomlKeyLength = 1024;
/// Arrays and inline tables open inside one another.
constexpr std::size_t kMaxTomlNesting = 64;

/// Throws an input zs::Error at `path`:line:col (columns in code points, as toml++ counts them)
/// when a key, header or value of `text` is past the limits above. Text that is not valid TOML
/// passes whenever it is within them: the parser reports it.
void check_toml_structure(std::string_view text, const std::string& path);

}  // namespace zs
