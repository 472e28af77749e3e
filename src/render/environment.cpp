#include "render/environment.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "core/error.h"
#include "image/image_backend.h"
#include "image/image_check.h"
#include "math/transform.h"
#include "render/footprint.h"

namespace zs {

namespace fs = std::filesystem;

namespace {

constexpr const char* face_names[6] = {"px", "nx", "py", "ny", "pz", "nz"};

/// Cell (column, row) of each face in a 4×3 horizontal cross:
///        +y
///    −x  +z  +x  −z
///        −y
constexpr int cross_cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};

[[noreturn]] void texture_error(const EnvironmentDesc& desc, const std::string& what) {
  throw Error(desc.path.loc, fmt::format("environment '{}': {}", desc.path.value, what));
}

/// Splits a horizontal-cross image into six face images in `scratch`; returns their paths.
std::array<std::string, 6> cut_cross(const EnvironmentDesc& desc, fs::path& scratch) {
  static std::atomic<int> counter{0};
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("zeroset-cubemap-{}-{}", getpid(), counter++);
  std::array<std::string, 6> files;
  for (int f = 0; f < 6; ++f) files[f] = face_names[f];
  const std::string why = image_backend().cut_cube_cross(desc.path.value, cross_cell, dir, files);
  if (!why.empty()) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    texture_error(desc, why);
  }
  scratch = dir;
  return files;
}

}  // namespace

int cube_face(const glm::dvec3& d, double& s, double& t) {
  const glm::dvec3 a = glm::abs(d);
  int face;
  double sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x > 0 ? 0 : 1;
    ma = a.x;
    sc = d.x > 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (a.y >= a.z) {
    face = d.y > 0 ? 2 : 3;
    ma = a.y;
    sc = d.x;
    tc = d.y > 0 ? d.z : -d.z;
  } else {
    face = d.z > 0 ? 4 : 5;
    ma = a.z;
    sc = d.z > 0 ? d.x : -d.x;
    tc = -d.y;
  }
  s = 0.5 * (sc / ma + 1);
  t = 0.5 * (tc / ma + 1);
  return face;
}

void face_coordinates(int face, const glm::dvec3& d, double& s, double& t) {
  double sc, tc, ma;
  switch (face) {
    case 0: ma = d.x, sc = -d.z, tc = -d.y; break;
    case 1: ma = -d.x, sc = d.z, tc = -d.y; break;
    case 2: ma = d.y, sc = d.x, tc = d.z; break;
    case 3: ma = -d.y, sc = d.x, tc = -d.z; break;
    case 4: ma = d.z, sc = d.x, tc = -d.y; break;
    default: ma = -d.z, sc = -d.x, tc = -d.y; break;
  }
  s = 0.5 * (sc / ma + 1);
  t = 0.5 * (tc / ma + 1);
}

Environment::Environment(const EnvironmentDesc& desc, TextureCache* textures)
    : kind_(desc.kind),
      color_(desc.color),
      intensity_(desc.intensity),
      filter_(desc.filter),
      env_from_world_(glm::dmat3(rotation({0, 1, 0}, -desc.rotate))),
      textures_(textures) {
  if (kind_ != EnvironmentDesc::Kind::latlong && kind_ != EnvironmentDesc::Kind::cubemap) return;
  if (!textures_) texture_error(desc, "no texture cache to read it with");
  if (kind_ == EnvironmentDesc::Kind::latlong) {
    latlong_ = textures_->open(desc.path.value, desc.path.loc);
    return;
  }
  std::array<std::string, 6> files;
  if (desc.path.value.find("{face}") == std::string::npos) {
    files = cut_cross(desc, scratch_);
  } else {
    const size_t at = desc.path.value.find("{face}");
    for (int f = 0; f < 6; ++f) {
      files[f] = desc.path.value;
      files[f].replace(at, 6, face_names[f]);
      const ImageExtent e = image_extent(files[f], desc.path.loc);
      const ImageExtent first = f == 0 ? e : image_extent(files[0], desc.path.loc);
      if (e.width != e.height)
        texture_error(desc, fmt::format("cube face '{}' is {}×{}, not square", files[f], e.width,
                                        e.height));
      if (e.width != first.width)
        texture_error(desc, fmt::format("cube face '{}' is {}×{}, but '{}' is {}×{}: the faces "
                                        "must be the same size",
                                        files[f], e.width, e.height, files[0], first.width,
                                        first.height));
    }
  }
  for (int f = 0; f < 6; ++f) faces_[f] = textures_->open(files[f], desc.path.loc);
}

Environment::~Environment() {
  std::error_code ignored;
  if (!scratch_.empty()) fs::remove_all(scratch_, ignored);
}

glm::dvec3 Environment::radiance(const glm::dvec3& direction, double spread) const {
  if (kind_ == EnvironmentDesc::Kind::none) return glm::dvec3(0);
  if (kind_ == EnvironmentDesc::Kind::color) return color_ * intensity_;
  const glm::dvec3 d = env_from_world_ * direction;
  // The cone's directions about d: what the lookup filters over (its MIP level).
  glm::dvec3 ddx(0), ddy(0);
  if (spread > 0) direction_footprint(glm::normalize(d), spread, ddx, ddy);
  if (kind_ == EnvironmentDesc::Kind::latlong)
    return textures_->environment(latlong_, d, filter_, ddx, ddy) * intensity_;
  double s, t;
  const int face = cube_face(d, s, t);
  TextureFootprint footprint;
  if (spread > 0) {
    // The face's (s, t) of the cone's edge directions, on this face, less the centre's.
    const glm::dvec3 unit = glm::normalize(d);
    double sx, tx, sy, ty;
    face_coordinates(face, unit + ddx, sx, tx);
    face_coordinates(face, unit + ddy, sy, ty);
    double s0, t0;
    face_coordinates(face, unit, s0, t0);
    footprint = {sx - s0, tx - t0, sy - s0, ty - t0};
  }
  return textures_->lookup(faces_[face], s, t, TextureWrap::clamp, filter_, footprint) *
         intensity_;
}

}  // namespace zs
