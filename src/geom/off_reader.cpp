#include "geom/off_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>

namespace zs {
namespace {

struct Token {
  std::string_view text;
  int column = 0;  // 1-based byte column in the line
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Walks the text line by line, skipping blank and comment-only lines, and splits the content of
/// each line (before any '#') into whitespace-separated tokens with their columns.
class LineReader {
 public:
  LineReader(std::string_view text, const std::string& file_name) : text_(text), file_(file_name) {
    if (text_.starts_with("\xEF\xBB\xBF")) text_.remove_prefix(3);  // UTF-8 byte order mark
  }

  /// Bytes not yet read.
  std::size_t remaining() const { return text_.size() - std::min(pos_, text_.size()); }

  /// Advances to the next line with content; false at the end of the text.
  bool next() {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      line_ = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_no_;
      if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
      tokenize();
      if (!tokens_.empty()) return true;
    }
    tokens_.clear();
    line_ = {};
    at_end_ = true;
    return false;
  }

  const std::vector<Token>& tokens() const { return tokens_; }
  int line_no() const { return line_no_; }
  bool at_end() const { return at_end_; }

  /// Throws an input error at this line (and `column`, 0 for none) with the line as excerpt.
  [[noreturn]] void fail_at(int column, const std::string& message) const {
    Error error(SourceLoc{file_, line_no_, column}, message);
    if (!at_end_ && !line_.empty()) error.with_excerpt(std::string(line_), column);
    throw error;
  }
  [[noreturn]] void fail_at(const Token& token, const std::string& message) const {
    fail_at(token.column, message);
  }

 private:
  void tokenize() {
    tokens_.clear();
    const std::size_t hash = line_.find('#');
    const std::string_view content = line_.substr(0, hash);
    std::size_t i = 0;
    while (i < content.size()) {
      while (i < content.size() && is_space(content[i])) ++i;
      if (i >= content.size()) break;
      const std::size_t start = i;
      while (i < content.size() && !is_space(content[i])) ++i;
      tokens_.push_back({content.substr(start, i - start), static_cast<int>(start) + 1});
    }
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  bool at_end_ = false;
  std::string_view line_;
  std::vector<Token> tokens_;
};

std::optional<long long> parse_integer(std::string_view s) {
  if (s.starts_with('+')) s.remove_prefix(1);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
  return value;
}

std::optional<double> parse_real(std::string_view s) {
  if (s.starts_with('+')) s.remove_prefix(1);
  double value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range && ptr == s.data() + s.size()) {
    // Overflow or underflow of double (rare): strtod gives ±HUGE_VAL or the rounded tiny value,
    // which the caller reports as not finite or keeps.
    return std::strtod(std::string(s).c_str(), nullptr);
  }
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
  return value;
}

bool is_integer_literal(std::string_view s) {
  if (s.starts_with('+') || s.starts_with('-')) s.remove_prefix(1);
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// The header keyword: [ST][C][N][4][n]OFF, the prefixes in any order (NCOFF is common).
struct OffFormat {
  bool texcoords = false;
  bool colors = false;
  bool normals = false;
};

std::optional<OffFormat> parse_keyword(std::string_view word, const LineReader& in,
                                       const Token& token) {
  if (!word.ends_with("OFF")) return std::nullopt;
  std::string_view prefix = word.substr(0, word.size() - 3);
  OffFormat format;
  bool four = false, ndim = false;
  while (!prefix.empty()) {
    bool* flag = nullptr;
    std::size_t length = 1;
    if (prefix.starts_with("ST")) {
      flag = &format.texcoords;
      length = 2;
    } else if (prefix[0] == 'C') {
      flag = &format.colors;
    } else if (prefix[0] == 'N') {
      flag = &format.normals;
    } else if (prefix[0] == '4') {
      flag = &four;
    } else if (prefix[0] == 'n') {
      flag = &ndim;
    }
    if (flag == nullptr || *flag) return std::nullopt;
    *flag = true;
    prefix.remove_prefix(length);
  }
  if (four || ndim) {
    in.fail_at(token, fmt::format("'{}' is a 4-D or n-D OFF file; only 3-D OFF meshes are "
                                  "supported",
                                  word));
  }
  return format;
}

class OffParser {
 public:
  OffParser(std::string_view text, const std::string& file_name) : in_(text, file_name) {}

  TriangleMesh parse() {
    if (!in_.next()) in_.fail_at(0, "empty OFF file: expected the OFF keyword and counts");
    std::size_t first_count = 0;  // index of the first count token on the current line
    const Token& head = in_.tokens()[0];
    if (auto format = parse_keyword(head.text, in_, head)) {
      format_ = *format;
      first_count = 1;
    } else if (!is_integer_literal(head.text)) {
      in_.fail_at(head, fmt::format("expected an OFF header (OFF, COFF, NOFF, NCOFF, STOFF), "
                                    "found '{}'",
                                    head.text));
    }  // else: geomview allows the keyword to be left out; the line holds the counts.
    if (first_count < in_.tokens().size() && in_.tokens()[first_count].text == "BINARY") {
      in_.fail_at(in_.tokens()[first_count], "binary OFF files are not supported");
    }
    if (first_count == in_.tokens().size()) {
      if (!in_.next()) in_.fail_at(0, "file ends before the vertex and face counts");
      first_count = 0;
    }
    read_counts(first_count);
    read_vertices();
    read_faces();
    if (in_.next()) {
      in_.fail_at(in_.tokens()[0],
                  fmt::format("unexpected '{}' after the last of the {} faces the header declares",
                              in_.tokens()[0].text, face_count_));
    }
    mesh_.stats.declared_vertices = vertex_count_;
    mesh_.stats.declared_faces = face_count_;
    mesh_.stats.triangles = mesh_.triangle_count();
    return std::move(mesh_);
  }

 private:
  void read_counts(std::size_t first) {
    const auto& tokens = in_.tokens();
    const std::size_t n = tokens.size() - first;
    if (n < 2 || n > 3) {
      in_.fail_at(tokens[first], fmt::format("expected the counts 'vertices faces [edges]', found "
                                             "{} value{}",
                                             n, n == 1 ? "" : "s"));
    }
    long long counts[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const Token& t = tokens[first + i];
      const auto value = parse_integer(t.text);
      if (!value) {
        in_.fail_at(t,
                    fmt::format("expected a count (a non-negative integer), found '{}'", t.text));
      }
      if (*value < 0) in_.fail_at(t, fmt::format("negative count {}", *value));
      counts[i] = *value;
    }
    if (static_cast<unsigned long long>(counts[0]) > kMaxMeshVertices) {
      in_.fail_at(tokens[first],
                  fmt::format("{} vertices exceed the limit of {}", counts[0], kMaxMeshVertices));
    }
    if (static_cast<unsigned long long>(counts[1]) > kMaxMeshTriangles) {
      in_.fail_at(tokens[first + 1], fmt::format("{} faces exceed the limit of {} triangles",
                                                 counts[1], kMaxMeshTriangles));
    }
    vertex_count_ = static_cast<std::size_t>(counts[0]);
    face_count_ = static_cast<std::size_t>(counts[1]);
    try {
      check_mesh_memory(vertex_count_, face_count_, {});
    } catch (const Error& e) {
      in_.fail_at(tokens[first], e.message());
    }
  }

  float coordinate(const Token& t, const char* what) const {
    const auto value = parse_real(t.text);
    if (!value) in_.fail_at(t, fmt::format("expected a number ({}), found '{}'", what, t.text));
    if (!std::isfinite(*value)) {
      in_.fail_at(t, fmt::format("{} is not finite: '{}'", what, t.text));
    }
    if (std::abs(*value) > static_cast<double>(FLT_MAX)) {
      in_.fail_at(t, fmt::format("{} {} is out of float range", what, t.text));
    }
    return static_cast<float>(*value);
  }

  void read_vertices() {
    // Guard the reservation: a header may declare far more vertices than the file holds, and a
    // vertex line takes at least 6 bytes ("0 0 0\n"). (fuzz_off found a 202-byte file that
    // declared 10^7 faces: reserving 120 MB for them made each run 200 times slower under ASan.)
    const std::size_t reserve =
        std::min<std::size_t>({vertex_count_, 1 << 24, in_.remaining() / 6 + 1});
    mesh_.positions.reserve(reserve);
    if (format_.normals) mesh_.normals.reserve(reserve);
    if (format_.colors) mesh_.colors.reserve(reserve);
    if (format_.texcoords) mesh_.uvs.reserve(reserve);
    const std::size_t fixed = 3 + (format_.normals ? 3 : 0);
    const std::size_t tex = format_.texcoords ? 2 : 0;
    for (std::size_t v = 0; v < vertex_count_; ++v) {
      if (!in_.next()) {
        in_.fail_at(0, fmt::format("expected {} vertices, file ends after {}", vertex_count_, v));
      }
      const auto& t = in_.tokens();
      if (t.size() < fixed) {
        in_.fail_at(t.back().column + static_cast<int>(t.back().text.size()),
                    fmt::format("vertex {} has {} value{}, expected {} ({})", v, t.size(),
                                t.size() == 1 ? "" : "s", fixed,
                                format_.normals ? "x y z nx ny nz" : "x y z"));
      }
      mesh_.positions.emplace_back(coordinate(t[0], "x coordinate"),
                                   coordinate(t[1], "y coordinate"),
                                   coordinate(t[2], "z coordinate"));
      if (format_.normals) {
        mesh_.normals.emplace_back(coordinate(t[3], "normal x"), coordinate(t[4], "normal y"),
                                   coordinate(t[5], "normal z"));
      }
      const std::size_t rest = t.size() - fixed;
      std::size_t next = fixed;
      if (format_.colors) {
        const std::size_t channels = rest >= tex ? rest - tex : 0;
        if (channels != 3 && channels != 4) {
          in_.fail_at(t[std::min(next, t.size() - 1)].column,
                      fmt::format("COFF vertex {} needs 3 or 4 colour values (r g b [a]){}, found "
                                  "{} value{} after {}",
                                  v, tex ? " then s t" : "", rest, rest == 1 ? "" : "s",
                                  format_.normals ? "x y z nx ny nz" : "x y z"));
        }
        // Geomview colours are integers in 0..255 or reals in 0..1.
        const bool bytes = std::all_of(t.begin() + static_cast<std::ptrdiff_t>(next),
                                       t.begin() + static_cast<std::ptrdiff_t>(next + channels),
                                       [](const Token& c) { return is_integer_literal(c.text); });
        glm::vec3 rgb;
        for (int c = 0; c < 3; ++c) rgb[c] = coordinate(t[next + c], "colour value");
        for (std::size_t c = 3; c < channels; ++c) coordinate(t[next + c], "colour value");
        mesh_.colors.push_back(bytes ? rgb / 255.0f : rgb);
        next += channels;
      } else if (rest != tex) {
        const Token& extra = t[fixed + tex < t.size() ? fixed + tex : t.size() - 1];
        in_.fail_at(extra, fmt::format("unexpected '{}' after vertex {} (a{} vertex line holds {})",
                                       extra.text, v, format_.texcoords ? "n STOFF" : "n OFF",
                                       format_.normals ? "x y z nx ny nz" : "x y z"));
      }
      if (format_.texcoords) {
        mesh_.uvs.emplace_back(coordinate(t[next], "texture s"),
                               coordinate(t[next + 1], "texture t"));
      }
    }
  }

  void read_faces() {
    // A triangle's line takes at least 8 bytes ("3 0 1 2\n"): reserve no more than the rest holds.
    mesh_.indices.reserve(3 * std::min<std::size_t>({face_count_, 1 << 24, in_.remaining() / 8 + 1}));
    std::vector<uint32_t> polygon;
    std::vector<glm::vec3> corners;
    for (std::size_t f = 0; f < face_count_; ++f) {
      if (!in_.next()) {
        in_.fail_at(0, fmt::format("expected {} faces, file ends after {}", face_count_, f));
      }
      const auto& t = in_.tokens();
      // A first "face" holding reals is most likely one vertex more than the header declares.
      const std::string hint =
          f == 0 && std::any_of(t.begin(), t.end(),
                                [](const Token& x) {
                                  return !is_integer_literal(x.text) && parse_real(x.text);
                                })
              ? fmt::format(" (are there more than the {} vertices the header declares?)",
                            vertex_count_)
              : std::string();
      const auto n = parse_integer(t[0].text);
      if (!n) {
        in_.fail_at(t[0], fmt::format("expected face {} to start with its vertex count, found "
                                      "'{}'{}",
                                      f, t[0].text, hint));
      }
      if (*n < 3) {
        in_.fail_at(t[0],
                    fmt::format("face {} has {} vertices; a face needs at least 3{}", f, *n, hint));
      }
      // Ear clipping is quadratic in the corners: 20 000 took 5 s, a million would take hours.
      constexpr long long max_corners = 4096;
      if (*n > max_corners) {
        in_.fail_at(t[0], fmt::format("face {} has {} vertices, above the limit of {} for one "
                                      "polygon",
                                      f, *n, max_corners));
      }
      if (static_cast<unsigned long long>(*n) + 1 > t.size()) {
        in_.fail_at(
            t.back().column + static_cast<int>(t.back().text.size()),
            fmt::format("face {} declares {} vertices but lists {}{}", f, *n, t.size() - 1, hint));
      }
      const std::size_t count = static_cast<std::size_t>(*n);
      polygon.clear();
      for (std::size_t i = 1; i <= count; ++i) {
        const auto index = parse_integer(t[i].text);
        if (!index) {
          in_.fail_at(t[i], fmt::format("expected a vertex index, found '{}'{}", t[i].text, hint));
        }
        if (*index < 0) in_.fail_at(t[i], fmt::format("negative vertex index {}", *index));
        if (static_cast<unsigned long long>(*index) >= vertex_count_) {
          in_.fail_at(t[i], fmt::format("vertex index {} is out of range: the file has {} "
                                        "vertices",
                                        *index, vertex_count_));
        }
        polygon.push_back(static_cast<uint32_t>(*index));
      }
      // Per-face colour: nothing, a colour-map index, r g b, or r g b a.
      const std::size_t extra = t.size() - 1 - count;
      if (extra == 2 || extra > 4) {
        in_.fail_at(t[1 + count], fmt::format("unexpected {} value{} after the {} indices of face "
                                              "{} (a face colour has 1, 3 or 4)",
                                              extra, extra == 1 ? "" : "s", count, f));
      }
      for (std::size_t i = 1 + count; i < t.size(); ++i) coordinate(t[i], "face colour value");
      const std::size_t before = mesh_.indices.size() / 3;
      add_polygon(polygon, corners, f);
      // r g b [a] is the face's colour (Geomview: integers 0..255 or reals 0..1); a colour-map
      // index names a map the file does not carry, so it gives none (white). Face colours are
      // kept from the first face that has one; the faces before it get white.
      if (extra < 3 && !any_face_color_) continue;
      glm::vec3 rgb(1.0f);
      if (extra >= 3) {
        const bool bytes = std::all_of(t.begin() + static_cast<std::ptrdiff_t>(1 + count),
                                       t.end(),
                                       [](const Token& c) { return is_integer_literal(c.text); });
        for (int c = 0; c < 3; ++c) rgb[c] = coordinate(t[1 + count + c], "face colour value");
        if (bytes) rgb /= 255.0f;
        any_face_color_ = true;
      }
      mesh_.face_colors.resize(before, glm::vec3(1.0f));
      mesh_.face_colors.resize(mesh_.indices.size() / 3, rgb);
    }
  }

  void add_polygon(const std::vector<uint32_t>& polygon, std::vector<glm::vec3>& corners,
                   std::size_t f) {
    ++mesh_.stats.loaded_polygons;
    if (polygon.size() == 3) {
      mesh_.indices.insert(mesh_.indices.end(), polygon.begin(), polygon.end());
    } else {
      ++mesh_.stats.polygons_triangulated;
      corners.clear();
      for (uint32_t i : polygon) corners.push_back(mesh_.positions[i]);
      const PolygonTriangulation tri = triangulate_polygon(corners);
      if (!tri.simple) ++mesh_.stats.nonsimple_polygons;
      for (uint32_t c : tri.corners) mesh_.indices.push_back(polygon[c]);
    }
    if (mesh_.indices.size() / 3 > kMaxMeshTriangles) {
      in_.fail_at(0, fmt::format("face {} takes the mesh beyond the limit of {} triangles", f,
                                 kMaxMeshTriangles));
    }
  }

  LineReader in_;
  OffFormat format_;
  bool any_face_color_ = false;  ///< some face gave r g b: keep face_colors
  std::size_t vertex_count_ = 0;
  std::size_t face_count_ = 0;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh parse_off(std::string_view text, const std::string& file_name) {
  return OffParser(text, file_name).parse();
}

TriangleMesh read_off(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(SourceLoc{path}, "cannot open the OFF file for reading");
  file.seekg(0, std::ios::end);
  const std::streamoff size = file.tellg();
  file.seekg(0, std::ios::beg);
  std::string text(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!file) throw Error(SourceLoc{path}, "cannot read the OFF file", ErrorKind::runtime);
  return parse_off(text, path);
}

}  // namespace zs
