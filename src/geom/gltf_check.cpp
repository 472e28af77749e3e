#include "geom/gltf_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "core/error.h"
#include "core/file.h"
#include "core/text.h"
#include "geom/mesh.h"

namespace zs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint32_t little_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

/// The JSON of a glTF and where it came from.
struct GltfText {
  std::string json;
  bool binary = false;         ///< a GLB: locations are the file's, not lines of the JSON
  std::optional<double> bin;   ///< a GLB 2's BIN chunk length, when it has one
};

GltfText read_glb(const std::string& path) {
  const SourceLoc where{path};
  std::ifstream file(path, std::ios::binary);
  file.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(std::max<std::streamoff>(file.tellg(), 0));
  file.seekg(0);
  std::array<unsigned char, 20> head{};
  if (size < head.size() || !file.read(reinterpret_cast<char*>(head.data()), head.size()))
    throw Error(where, fmt::format("the GLB file is {} bytes, shorter than its 20-byte header", size));
  if (little_u32(&head[0]) != kGlbMagic)
    throw Error(where, "not a GLB file: it does not start with 'glTF'");
  const std::uint32_t version = little_u32(&head[4]);
  if (version != 1 && version != 2)
    throw Error(where, fmt::format("GLB version {} is not read (only 1 and 2)", version));
  // Both versions put the JSON's length at byte 12 and the JSON at byte 20 (version 2 as the
  // first chunk, whose type must be JSON; version 1 with format 0).
  const std::uint64_t json_length = little_u32(&head[12]);
  if (version == 2 && little_u32(&head[16]) != kJsonChunk)
    throw Error(where, "the GLB's first chunk is not its JSON");
  // assimp allocates the chunk as declared before reading it: 4 GB for a 600-byte file.
  if (json_length > size - 20)
    throw Error(where, fmt::format("the GLB header declares a JSON chunk of {} bytes, but only {} "
                                   "bytes follow the header",
                                   json_length, size - 20));
  if (json_length > kMaxGltfJsonBytes)
    throw Error(where, fmt::format("the GLB's JSON chunk is {} bytes, more than the limit of {}",
                                   json_length, kMaxGltfJsonBytes));
  GltfText text;
  text.binary = true;
  text.json.resize(json_length);
  if (!file.read(text.json.data(), static_cast<std::streamsize>(json_length)))
    throw Error(where, "cannot read the GLB's JSON chunk");
  const std::uint64_t bin_at = 20 + json_length;
  std::array<unsigned char, 8> chunk{};
  if (version == 2 && size >= bin_at + 8 &&
      file.read(reinterpret_cast<char*>(chunk.data()), chunk.size()) &&
      little_u32(&chunk[4]) == kBinChunk) {
    const std::uint64_t bin_length = little_u32(&chunk[0]);
    if (bin_length > size - bin_at - 8)
      throw Error(where, fmt::format("the GLB declares a BIN chunk of {} bytes, but only {} bytes "
                                     "follow its header",
                                     bin_length, size - bin_at - 8));
    text.bin = static_cast<double>(bin_length);
  }
  return text;
}

/// The line and column (from 1; columns count bytes) of byte `offset` of a .gltf's text.
SourceLoc text_loc(const std::string& path, std::string_view text, std::size_t offset) {
  SourceLoc loc{path, 1, 1};
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++loc.line;
      loc.column = 1;
    } else {
      ++loc.column;
    }
  }
  return loc;
}

/// The offset of the first bracket that opens level kMaxGltfNesting + 1, or npos.
std::size_t too_deep_at(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxGltfNesting) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string_view::npos;
}

/// Reads the glTF's declarations: the element `ref` of the collection `name` (an array indexed
/// by number in glTF 2, an object keyed by id in glTF 1), and non-negative integer fields.
struct Declarations {
  const json& doc;
  SourceLoc where;

  const json* element(const char* name, const json& ref) const {
    const auto it = doc.find(name);
    if (it == doc.end()) return nullptr;
    if (it->is_array() && ref.is_number_unsigned()) {
      const auto i = ref.get<std::uint64_t>();
      return i < it->size() ? &(*it)[i] : nullptr;
    }
    if (it->is_object() && ref.is_string()) {
      const auto e = it->find(ref.get<std::string>());
      return e == it->end() ? nullptr : &*e;
    }
    return nullptr;
  }

  /// `object[key]` as a non-negative integer (a double: counts of 2^64 and more must compare
  /// too); nullopt when absent; throws when it is anything else.
  std::optional<double> whole(const json& object, const char* key, const std::string& what) const {
    if (!object.is_object()) return std::nullopt;
    const auto it = object.find(key);
    if (it == object.end()) return std::nullopt;
    const double v = it->is_number() ? it->get<double>() : -1;
    // Integers up to 2^53 are exact in a double and far beyond any limit they are checked against.
    if (!(v >= 0 && v <= 0x1p53) || v != std::floor(v))
      throw Error(where, fmt::format("{}: '{}' must be a non-negative integer (at most 2^53), got {}",
                                     what, key, clipped(it->dump())));
    return v;
  }

  static std::string clipped(const std::string& s) {
    return s.size() <= 40 ? s : s.substr(0, 40) + "…";
  }
};

std::string name_of(const char* collection, const json& ref) {
  return ref.is_string() ? fmt::format("{}[\"{}\"]", collection, ref.get<std::string>())
                         : fmt::format("{}[{}]", collection, ref.dump());
}

/// The faces assimp makes of `n` vertices or indices drawn in glTF primitive mode `mode`.
double faces_of(double n, double mode) {
  if (mode == 0 || mode == 2) return n;             // points; line loop
  if (mode == 1) return std::floor(n / 2);          // lines
  if (mode == 3) return std::max(n - 1, 0.0);       // line strip
  if (mode == 5 || mode == 6) return std::max(n - 2, 0.0);  // triangle strip and fan
  return std::floor(n / 3);                         // triangles (4, the default)
}

std::size_t to_size(double v) {
  return v >= 1.8e19 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(v);
}

/// Bytes of one element of an accessor (unpadded: a lower bound), 0 when its type is unknown.
double element_bytes(const json& accessor) {
  static const std::array<std::pair<std::string_view, int>, 7> types{
      {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}}};
  int components = 0, bytes = 0;
  if (const auto t = accessor.find("type"); t != accessor.end() && t->is_string())
    for (const auto& [name, n] : types)
      if (name == t->get<std::string>()) components = n;
  if (const auto c = accessor.find("componentType"); c != accessor.end() && c->is_number_unsigned()) {
    const auto code = c->get<std::uint64_t>();
    if (code == 5120 || code == 5121) bytes = 1;
    if (code == 5122 || code == 5123) bytes = 2;
    if (code == 5125 || code == 5126) bytes = 4;
  }
  return static_cast<double>(components) * bytes;
}

/// The bytes behind buffer `buffer` (of glTF `path`): a GLB's BIN chunk, a base64 data: URI's
/// decoded length, an external file's size; nullopt when unknown (assimp reports what is missing).
std::optional<std::pair<double, std::string>> buffer_backing(const json& buffer,
                                                             const std::string& path,
                                                             const GltfText& text) {
  const auto uri = buffer.find("uri");
  if (uri == buffer.end()) {
    if (text.bin) return std::pair{*text.bin, std::string("the GLB's BIN chunk")};
    return std::nullopt;
  }
  if (!uri->is_string()) return std::nullopt;
  const std::string& u = uri->get_ref<const std::string&>();
  if (u.rfind("data:", 0) == 0) {
    const auto comma = u.find(";base64,");
    if (comma == std::string::npos) return std::nullopt;
    const double chars = static_cast<double>(u.size() - comma - 8);
    return std::pair{std::floor(chars / 4) * 3, std::string("its data: URI")};
  }
  std::error_code ec;
  const fs::path file = fs::path(path).parent_path() / u;
  const auto size = fs::file_size(file, ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  return std::pair{static_cast<double>(size), "the file " + u};
}

}  // namespace

GltfCounts check_gltf(const std::string& path) {
  const SourceLoc where{path};
  const std::string ext = lowercase(fs::path(path).extension().string());
  GltfText text;
  if (ext == ".glb") text = read_glb(path);
  else text.json = read_file(path, kMaxGltfJsonBytes, "the glTF file");
  auto loc_at = [&](std::size_t offset) {
    return text.binary ? where : text_loc(path, text.json, offset);
  };
  if (const std::size_t deep = too_deep_at(text.json); deep != std::string_view::npos)
    throw Error(loc_at(deep), fmt::format("the glTF JSON nests arrays and objects deeper than {}",
                                          kMaxGltfNesting));
  json doc;
  try {
    doc = json::parse(text.json);
  } catch (const json::parse_error& e) {
    std::string why = e.what();
    if (const auto colon = why.find(": "); colon != std::string::npos) why = why.substr(colon + 2);
    for (char& c : why)  // the message quotes what it read, which may be any bytes
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    throw Error(loc_at(e.byte > 0 ? e.byte - 1 : 0), "the glTF JSON is not valid: " + why);
  } catch (const json::exception& e) {  // a number beyond double: "number overflow parsing '1e400'"
    std::string why = e.what();
    if (const auto bracket = why.find("] "); bracket != std::string::npos) why = why.substr(bracket + 2);
    throw Error(where, "the glTF JSON is not valid: " + why.substr(0, 200));
  }
  if (!doc.is_object()) throw Error(where, "the glTF JSON is not an object");
  const Declarations decl{doc, where};

  // The declared size of the meshes first: the count is what a user needs to hear.
  GltfCounts counts;
  double vertices = 0, faces = 0;
  if (const auto meshes = doc.find("meshes"); meshes != doc.end() && meshes->is_structured()) {
    for (const json& mesh : *meshes) {
      const auto primitives = mesh.is_object() ? mesh.find("primitives") : mesh.end();
      if (!mesh.is_object() || primitives == mesh.end() || !primitives->is_array()) continue;
      for (const json& primitive : *primitives) {
        if (!primitive.is_object()) continue;
        double n_vertices = 0;
        if (const auto attributes = primitive.find("attributes");
            attributes != primitive.end() && attributes->is_object()) {
          if (const auto position = attributes->find("POSITION"); position != attributes->end())
            if (const json* accessor = decl.element("accessors", *position))
              n_vertices = decl.whole(*accessor, "count", name_of("accessors", *position)).value_or(0);
        }
        double n = n_vertices;
        if (const auto indices = primitive.find("indices"); indices != primitive.end())
          if (const json* accessor = decl.element("accessors", *indices))
            n = decl.whole(*accessor, "count", name_of("accessors", *indices)).value_or(0);
        vertices += n_vertices;
        faces += faces_of(n, decl.whole(primitive, "mode", "a mesh primitive").value_or(4));
      }
    }
  }
  counts.vertices = to_size(vertices);
  counts.faces = to_size(faces);
  check_mesh_size(counts.vertices, counts.faces, where);
  check_mesh_memory(counts.vertices, counts.faces, where);

  // Then that each accessor fits its view, each view its buffer, each buffer its bytes.
  if (const auto accessors = doc.find("accessors"); accessors != doc.end() && accessors->is_structured()) {
    std::size_t i = 0;
    for (auto it = accessors->begin(); it != accessors->end(); ++it, ++i) {
      const json& accessor = *it;
      const json ref = accessors->is_array() ? json(i) : json(it.key());
      const std::string name = name_of("accessors", ref);
      const double count = decl.whole(accessor, "count", name).value_or(0);
      const double element = element_bytes(accessor);
      const auto view_ref = accessor.is_object() ? accessor.find("bufferView") : accessor.end();
      if (count == 0 || element == 0 || view_ref == accessor.end()) continue;
      const json* view = decl.element("bufferViews", *view_ref);
      if (!view) continue;
      const std::string view_name = name_of("bufferViews", *view_ref);
      const double stride = std::max(
          element, decl.whole(*view, "byteStride", view_name)
                       .value_or(decl.whole(accessor, "byteStride", name).value_or(element)));
      const double offset = decl.whole(accessor, "byteOffset", name).value_or(0);
      const double needed = offset + (count - 1) * stride + element;
      const auto view_bytes = decl.whole(*view, "byteLength", view_name);
      if (view_bytes && needed > *view_bytes)
        throw Error(where, fmt::format("{} declares {} elements of {} bytes (to byte {} of its "
                                       "view), more than the {} bytes of {}",
                                       name, to_size(count), to_size(element), to_size(needed),
                                       to_size(*view_bytes), view_name));
    }
  }
  if (const auto views = doc.find("bufferViews"); views != doc.end() && views->is_array()) {
    for (std::size_t i = 0; i < views->size(); ++i) {
      const json& view = (*views)[i];
      const std::string view_name = fmt::format("bufferViews[{}]", i);
      const auto buffer_ref = view.is_object() ? view.find("buffer") : view.end();
      if (buffer_ref == view.end()) continue;
      const json* buffer = decl.element("buffers", *buffer_ref);
      const auto length = decl.whole(view, "byteLength", view_name);
      if (!buffer || !length) continue;
      const double end = decl.whole(view, "byteOffset", view_name).value_or(0) + *length;
      const auto buffer_bytes = decl.whole(*buffer, "byteLength", name_of("buffers", *buffer_ref));
      if (buffer_bytes && end > *buffer_bytes)
        throw Error(where, fmt::format("{} ends at byte {}, beyond the {} bytes of {}", view_name,
                                       to_size(end), to_size(*buffer_bytes),
                                       name_of("buffers", *buffer_ref)));
    }
  }
  if (const auto buffers = doc.find("buffers"); buffers != doc.end() && buffers->is_array()) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const json& buffer = (*buffers)[i];
      if (!buffer.is_object()) continue;
      const std::string name = fmt::format("buffers[{}]", i);
      const auto declared = decl.whole(buffer, "byteLength", name);
      const auto backing = buffer_backing(buffer, path, text);
      if (declared && backing && *declared > backing->first)
        throw Error(where, fmt::format("{} declares {} bytes, but {} holds only {}", name,
                                       to_size(*declared), backing->second,
                                       to_size(backing->first)));
    }
  }
  return counts;
}

}  // namespace zs
