#include "geom/inr_reader.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file.h"

// INRIMAGE-4 (INRIA's image format, as CGAL's ImageIO reads and writes it): the file starts
// with "#INRIMAGE-4#{\n", then one KEY=VALUE per line, lines starting with '#' being comments,
// then newlines as padding and "##}\n" so that the header is a multiple of 256 bytes long —
// usually: CGAL's own small-scalar.inr has a 240-byte header, and CGAL's ImageIO reads it, so
// the header ends at "##}\n" whatever its length, and the voxel count checks the rest.
// The voxels follow, x fastest, then y, then z.

namespace zs {
namespace {

constexpr std::string_view magic = "#INRIMAGE-4#{\n";
constexpr std::string_view terminator = "##}\n";

struct Field {
  std::string value;
  SourceLoc loc;  ///< where the value starts
};

SourceLoc at(const std::string& path, int line, size_t column) {
  return SourceLoc{path, line, static_cast<int>(column) + 1};
}

int positive_dimension(const std::map<std::string, Field>& fields, const std::string& key,
                       const std::string& path) {
  const auto it = fields.find(key);
  if (it == fields.end()) fail(SourceLoc{path, 1, 1}, fmt::format("INRIMAGE header has no {}", key));
  int value = 0;
  const std::string& text = it->second.value;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < 1 || value > 65536)
    fail(it->second.loc, fmt::format("{} must be a whole number from 1 to 65536, got '{}'", key, text));
  return value;
}

double spacing(const std::map<std::string, Field>& fields, const std::string& key) {
  const auto it = fields.find(key);
  if (it == fields.end()) return 1;
  double value = 0;
  const std::string& text = it->second.value;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !(value > 0) ||
      !(value < std::numeric_limits<double>::infinity()))
    fail(it->second.loc, fmt::format("{} (voxel size) must be a positive number, got '{}'", key, text));
  return value;
}

enum class Sample { f32, f64, u8, u16, u32, i8, i16, i32 };

size_t sample_size(Sample s) {
  switch (s) {
    case Sample::u8: case Sample::i8: return 1;
    case Sample::u16: case Sample::i16: return 2;
    case Sample::f32: case Sample::u32: case Sample::i32: return 4;
    case Sample::f64: return 8;
  }
  return 1;
}

template <class T>
float load(const char* p, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<float>(value);
}

float decode(const char* p, Sample s, bool swap) {
  switch (s) {
    case Sample::f32: return load<float>(p, swap);
    case Sample::f64: return load<double>(p, swap);
    case Sample::u8: return load<uint8_t>(p, swap);
    case Sample::u16: return load<uint16_t>(p, swap);
    case Sample::u32: return load<uint32_t>(p, swap);
    case Sample::i8: return load<int8_t>(p, swap);
    case Sample::i16: return load<int16_t>(p, swap);
    case Sample::i32: return load<int32_t>(p, swap);
  }
  return 0;
}

}  // namespace

VoxelGrid parse_inr(std::string_view bytes, const std::string& path) {
  if (bytes.size() >= 2 && bytes[0] == '\x1f' && bytes[1] == '\x8b')
    fail(SourceLoc{path}, "the file is gzip-compressed (.inr.gz): unpack it with gunzip first");
  if (bytes.substr(0, magic.size()) != magic)
    fail(SourceLoc{path, 1, 1}, "not an INRIMAGE-4 file: it must begin with \"#INRIMAGE-4#{\" "
                                "and a newline");
  const size_t end = bytes.find(terminator);
  if (end == std::string_view::npos)
    fail(SourceLoc{path, 1, 1}, "INRIMAGE header has no end: \"##}\" and a newline not found");
  const size_t header_size = end + terminator.size();

  // KEY=VALUE lines; remember where each value starts for messages.
  std::map<std::string, Field> fields;
  int line = 2;
  size_t p = magic.size();
  while (p < end) {
    const size_t eol = std::min(bytes.find('\n', p), end);
    const std::string_view text = bytes.substr(p, eol - p);
    if (!text.empty() && text[0] != '#') {
      const size_t eq = text.find('=');
      if (eq == std::string_view::npos || eq == 0)
        fail(at(path, line, 0), fmt::format("INRIMAGE header line '{}' is not KEY=VALUE", text));
      fields[std::string(text.substr(0, eq))] = {std::string(text.substr(eq + 1)),
                                                 at(path, line, eq + 1)};
    }
    p = eol + 1;
    ++line;
  }

  VoxelGrid grid;
  grid.nx = positive_dimension(fields, "XDIM", path);
  grid.ny = positive_dimension(fields, "YDIM", path);
  grid.nz = positive_dimension(fields, "ZDIM", path);
  if (auto v = fields.find("VDIM"); v != fields.end() && v->second.value != "1")
    fail(v->second.loc, fmt::format("VDIM={}: only one value per voxel (VDIM=1) is supported",
                                    v->second.value));
  grid.spacing = {spacing(fields, "VX"), spacing(fields, "VY"), spacing(fields, "VZ")};

  const auto type = fields.find("TYPE");
  if (type == fields.end()) fail(SourceLoc{path, 1, 1}, "INRIMAGE header has no TYPE");
  const auto pixsize = fields.find("PIXSIZE");
  if (pixsize == fields.end()) fail(SourceLoc{path, 1, 1}, "INRIMAGE header has no PIXSIZE");
  const std::string& bits = pixsize->second.value;
  Sample sample{};
  const std::string& kind = type->second.value;
  if (kind == "float") {
    if (bits == "32 bits") sample = Sample::f32;
    else if (bits == "64 bits") sample = Sample::f64;
    else fail(pixsize->second.loc, fmt::format("PIXSIZE={} for TYPE=float: use 32 bits or 64 bits", bits));
  } else if (kind == "unsigned fixed" || kind == "signed fixed") {
    const bool is_signed = kind == "signed fixed";
    if (bits == "8 bits") sample = is_signed ? Sample::i8 : Sample::u8;
    else if (bits == "16 bits") sample = is_signed ? Sample::i16 : Sample::u16;
    else if (bits == "32 bits") sample = is_signed ? Sample::i32 : Sample::u32;
    else fail(pixsize->second.loc, fmt::format("PIXSIZE={} for TYPE={}: use 8, 16 or 32 bits", bits, kind));
  } else {
    fail(type->second.loc, fmt::format("TYPE={}: use float, unsigned fixed or signed fixed", kind));
  }

  // CPU names the byte order: decm, alpha, pc little-endian; sun, sgi big-endian.
  bool big_endian = false;
  if (auto cpu = fields.find("CPU"); cpu != fields.end()) {
    const std::string& c = cpu->second.value;
    if (c == "sun" || c == "sgi") big_endian = true;
    else if (c != "decm" && c != "alpha" && c != "pc")
      fail(cpu->second.loc, fmt::format("CPU={}: byte order unknown (decm, alpha, pc, sun, sgi)", c));
  }
  const bool swap = big_endian != (std::endian::native == std::endian::big);

  const size_t count = static_cast<size_t>(grid.nx) * grid.ny * grid.nz;
  const size_t size = sample_size(sample);
  const size_t expected = count * size;
  const size_t found = bytes.size() - header_size;
  if (found != expected)
    fail(SourceLoc{path},
         fmt::format("{} × {} × {} voxels of {} bytes need {} bytes after the {}-byte header, the "
                     "file has {}",
                     grid.nx, grid.ny, grid.nz, size, expected, header_size, found));
  grid.values.resize(count);
  const char* data = bytes.data() + header_size;
  for (size_t i = 0; i < count; ++i) {
    grid.values[i] = decode(data + i * size, sample, swap);
    // A NaN or Inf voxel would be NaN wherever the volume is seen through it.
    if (!std::isfinite(grid.values[i])) {
      const size_t x = i % grid.nx, y = i / grid.nx % grid.ny, z = i / grid.nx / grid.ny;
      fail(SourceLoc{path}, fmt::format("voxel ({}, {}, {}) is {}: every density must be finite",
                                        x, y, z, grid.values[i]));
    }
  }
  return grid;
}

VoxelGrid read_inr(const std::string& path) {
  // 2 GiB: 512³ voxels of double; a grid is held as float, so a larger file would not fit.
  return parse_inr(read_file(path, std::size_t{2} << 30, "the INR volume"), path);
}

std::string format_inr(const VoxelGrid& grid) {
  std::string header = fmt::format(
      "#INRIMAGE-4#{{\nXDIM={}\nYDIM={}\nZDIM={}\nVDIM=1\nTYPE=float\nPIXSIZE=32 bits\nCPU=decm\n"
      "VX={}\nVY={}\nVZ={}\n",
      grid.nx, grid.ny, grid.nz, grid.spacing.x, grid.spacing.y, grid.spacing.z);
  const size_t padded = (header.size() + terminator.size() + 255) / 256 * 256;
  header.append(padded - header.size() - terminator.size(), '\n');
  header += terminator;
  std::string out = header;
  out.resize(header.size() + grid.values.size() * 4);
  for (size_t i = 0; i < grid.values.size(); ++i) {
    uint32_t word = std::bit_cast<uint32_t>(grid.values[i]);
    if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap32(word);
    std::memcpy(out.data() + header.size() + 4 * i, &word, 4);
  }
  return out;
}

}  // namespace zs
