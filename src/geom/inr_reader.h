// geom/inr_reader: 3D voxel grids from INRIMAGE-4 files (.inr), the format of CGAL's sample
// volumes: a text header padded to a multiple of 256 bytes, then the raw voxels.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace zs {

/// A scalar grid of nx × ny × nz voxels, x fastest, converted to float.
struct VoxelGrid {
  int nx = 0, ny = 0, nz = 0;
  glm::dvec3 spacing{1};      ///< voxel size (VX, VY, VZ), in the file's units (CGAL: mm)
  std::vector<float> values;  ///< nx·ny·nz values, index i + nx·(j + ny·k)

  float at(int i, int j, int k) const {
    return values[static_cast<size_t>(i) + static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k)];
  }
};

/// Parses an INRIMAGE-4 image held in `bytes`; `path` names it in messages. Header errors are
/// located as `path:line:col` in the header text; a short or long voxel block names the bytes
/// expected and found. Supports one value per voxel (VDIM=1) of TYPE float (32/64 bits) or
/// unsigned/signed fixed (8/16/32 bits), either byte order (CPU). Throws an input zs::Error.
VoxelGrid parse_inr(std::string_view bytes, const std::string& path);

/// Reads and parses an .inr file; an input zs::Error when it cannot be read or parsed.
VoxelGrid read_inr(const std::string& path);

/// An INRIMAGE-4 file of `grid` as 32-bit little-endian floats (for tests and conversions).
std::string format_inr(const VoxelGrid& grid);

}  // namespace zs
