// core/text: small string helpers shared by the parsers: "did you mean" suggestions, lower case.
#pragma once

#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace zs {

/// Edit distance (insert, delete, substitute, swap adjacent) between two strings, case-sensitive.
int edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` if it is close enough to be a plausible misspelling
/// (distance ≤ max(1, |word|/3)), else an empty string.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" when a close candidate exists, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// `text` with ASCII letters in lower case (file extensions, colour-space names); inline, so the
/// image module's own copy of core needs no more of it.
inline std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// `text` with &, <, >, " escaped for HTML.
std::string html_escape(std::string_view text);

/// `text` as a JSON string literal, quotes included.
std::string json_quote(std::string_view text);

}  // namespace zs
