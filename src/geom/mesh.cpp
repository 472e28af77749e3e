#include "geom/mesh.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <system_error>

#include "core/text.h"
#include "geom/mesh_import.h"
#include "geom/off_reader.h"

namespace zs {

namespace {

glm::dvec3 corner(const TriangleMesh& mesh, uint32_t i) { return glm::dvec3(mesh.positions[i]); }

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// Unnormalised normal (p1 − p0) × (p2 − p0) of a triangle, in double.
glm::dvec3 triangle_cross(const TriangleMesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  const glm::dvec3 p0 = corner(mesh, a);
  return glm::cross(corner(mesh, b) - p0, corner(mesh, c) - p0);
}

std::string lower_extension(const std::string& path) {
  return lowercase(std::filesystem::path(path).extension().string());
}

}  // namespace

bool is_degenerate_triangle(const TriangleMesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  if (a == b || b == c || a == c) return true;
  if (!finite(mesh.positions[a]) || !finite(mesh.positions[b]) || !finite(mesh.positions[c])) {
    return true;
  }
  const glm::dvec3 p0 = corner(mesh, a), p1 = corner(mesh, b), p2 = corner(mesh, c);
  const double longest = std::max(
      {glm::dot(p1 - p0, p1 - p0), glm::dot(p2 - p1, p2 - p1), glm::dot(p0 - p2, p0 - p2)});
  // |e1 × e2| = longest edge × height: a height below one float ulp of the edge length means the
  // stored triangle is a segment, and its normal is rounding noise.
  const double area2 = glm::length(glm::cross(p1 - p0, p2 - p0));
  return !(area2 > static_cast<double>(FLT_EPSILON) * longest);
}

glm::vec3 face_normal(const TriangleMesh& mesh, std::size_t tri) {
  const uint32_t* t = &mesh.indices[3 * tri];
  if (is_degenerate_triangle(mesh, t[0], t[1], t[2])) return glm::vec3(0);
  return glm::vec3(glm::normalize(triangle_cross(mesh, t[0], t[1], t[2])));
}

std::vector<glm::vec3> angle_weighted_normals(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.positions.size();
  std::vector<glm::dvec3> sum(nv, glm::dvec3(0));
  std::vector<glm::dvec3> fallback(nv, glm::dvec3(0));
  for (std::size_t tri = 0; tri < mesh.triangle_count(); ++tri) {
    const uint32_t* t = &mesh.indices[3 * tri];
    if (is_degenerate_triangle(mesh, t[0], t[1], t[2])) continue;
    const glm::dvec3 p0 = corner(mesh, t[0]), p1 = corner(mesh, t[1]), p2 = corner(mesh, t[2]);
    const glm::dvec3 e01 = p1 - p0, e12 = p2 - p1, e20 = p0 - p2;
    const glm::dvec3 cross = glm::cross(e01, -e20);
    const double twice_area = glm::length(cross);
    const glm::dvec3 n = cross / twice_area;
    // |u × v| is twice the area at every corner, so angle_k = atan2(2·area, u·v) (accurate near
    // 0 and π, unlike acos).
    const double angles[3] = {std::atan2(twice_area, -glm::dot(e01, e20)),
                              std::atan2(twice_area, -glm::dot(e12, e01)),
                              std::atan2(twice_area, -glm::dot(e20, e12))};
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = t[k];
      sum[v] += angles[k] * n;
      if (fallback[v] == glm::dvec3(0)) fallback[v] = n;
    }
  }
  std::vector<glm::vec3> normals(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double length = glm::length(sum[v]);
    // A vanishing sum (two triangles back to back) is not a direction; any incident face is.
    if (length > 1e-12 && std::isfinite(length)) {
      normals[v] = glm::vec3(sum[v] / length);
    } else if (fallback[v] != glm::dvec3(0)) {
      normals[v] = glm::vec3(fallback[v]);
    } else {
      normals[v] = glm::vec3(0, 0, 1);
    }
  }
  return normals;
}

void check_mesh_size(std::size_t vertices, std::size_t triangles, const SourceLoc& where) {
  if (vertices > kMaxMeshVertices) {
    throw Error(where, fmt::format("the mesh has {} vertices, more than the limit of {} (32-bit "
                                   "indices)",
                                   vertices, kMaxMeshVertices));
  }
  if (triangles > kMaxMeshTriangles) {
    throw Error(where, fmt::format("the mesh has {} triangles, more than the limit of {}",
                                   triangles, kMaxMeshTriangles));
  }
}

void check_mesh_memory(std::size_t vertices, std::size_t triangles, const SourceLoc& where) {
  std::size_t available = 0;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  while (meminfo >> key >> kib) {
    if (key == "MemAvailable:") {
      available = kib * 1024;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  if (available == 0) return;  // unknown: the other limits still hold
  const double need = static_cast<double>(vertices) * kMeshBytesPerVertex +
                      static_cast<double>(triangles) * kMeshBytesPerTriangle;
  if (need > static_cast<double>(available)) {
    throw Error(where, fmt::format("a mesh of {} vertices and {} faces needs about {:.1f} GB, more "
                                   "than the {:.1f} GB of memory available",
                                   vertices, triangles, need / 1e9,
                                   static_cast<double>(available) / 1e9));
  }
}

void finish_mesh(TriangleMesh& mesh, const std::string& file_name) {
  const SourceLoc where{file_name};
  const std::size_t nv = mesh.positions.size();
  check_mesh_size(nv, mesh.triangle_count(), where);
  if (mesh.indices.size() % 3 != 0) {
    throw Error(where, "internal: index count is not a multiple of 3", ErrorKind::runtime);
  }
  for (uint32_t i : mesh.indices) {
    if (i >= nv) {
      throw Error(where,
                  fmt::format("vertex index {} is out of range: the mesh has {} vertices", i, nv));
    }
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != nv) mesh.uvs.clear();
  if (!mesh.colors.empty() && mesh.colors.size() != nv) mesh.colors.clear();
  if (!mesh.face_colors.empty() && mesh.face_colors.size() != mesh.triangle_count())
    mesh.face_colors.clear();

  // Drop degenerate triangles in place, keeping the order of the others.
  std::size_t kept = 0;
  const std::size_t count = mesh.triangle_count();
  for (std::size_t tri = 0; tri < count; ++tri) {
    const uint32_t a = mesh.indices[3 * tri], b = mesh.indices[3 * tri + 1],
                   c = mesh.indices[3 * tri + 2];
    if (is_degenerate_triangle(mesh, a, b, c)) continue;
    mesh.indices[3 * kept] = a;
    mesh.indices[3 * kept + 1] = b;
    mesh.indices[3 * kept + 2] = c;
    if (!mesh.face_colors.empty()) mesh.face_colors[kept] = mesh.face_colors[tri];
    ++kept;
  }
  mesh.stats.degenerate_dropped += count - kept;
  mesh.indices.resize(3 * kept);
  mesh.indices.shrink_to_fit();
  if (!mesh.face_colors.empty()) mesh.face_colors.resize(kept);
  mesh.stats.triangles = kept;
  if (kept == 0) {
    if (count == 0) throw Error(where, "the mesh has no faces");
    // Say which vertex is at fault when one is: a NaN corner of a polygon spoils every triangle
    // assimp's fan makes of it, which "degenerate" alone does not explain.
    std::size_t nonfinite = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (!finite(mesh.positions[v]) && nonfinite++ == 0) first = v;
    if (nonfinite == 0)
      throw Error(where, fmt::format("all {} triangles of the mesh are degenerate (zero area, "
                                     "repeated or non-finite vertices)",
                                     count));
    throw Error(where, fmt::format("all {} triangles of the mesh are degenerate: {} of the {} "
                                   "vertices {} not finite, the first vertex {} ({}, {}, {}), and "
                                   "every triangle has one as a corner",
                                   count, nonfinite, nv, nonfinite == 1 ? "is" : "are", first + 1,
                                   mesh.positions[first].x, mesh.positions[first].y,
                                   mesh.positions[first].z));
  }

  // Normals: generate them all when the file had none; replace the unusable ones otherwise.
  if (mesh.normals.size() != nv) {
    mesh.normals = angle_weighted_normals(mesh);
    mesh.stats.normals_generated = true;
    return;
  }
  std::vector<glm::vec3> generated;
  for (std::size_t v = 0; v < nv; ++v) {
    glm::vec3& n = mesh.normals[v];
    const float length = glm::length(n);
    if (std::isfinite(length) && length > 1e-20f) {
      n /= length;
      continue;
    }
    if (generated.empty()) {
      generated = angle_weighted_normals(mesh);
      mesh.stats.normals_generated = true;
    }
    n = generated[v];
  }
}

TriangleMesh load_mesh(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw Error(SourceLoc{path}, "cannot open the mesh file: no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw Error(SourceLoc{path}, "cannot open the mesh file: it is a directory");
  }
  const std::string ext = lower_extension(path);
  TriangleMesh mesh;
  if (ext == ".off") {
    mesh = read_off(path);
  } else if (is_assimp_mesh_extension(ext)) {
    mesh = import_mesh(path);
  } else {
    throw Error(SourceLoc{path},
                fmt::format("unknown mesh file extension '{}' (supported: .off .obj .ply .stl "
                            ".glb .gltf)",
                            ext));
  }
  finish_mesh(mesh, path);
  mesh.stats.load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mesh;
}

// ---- Polygon triangulation ------------------------------------------------------------------

namespace {

struct Point2 {
  double x, y;
};

/// Twice the signed area of (a, b, c): > 0 when counter-clockwise.
double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool same_point(const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }

double distance(const Point2& a, const Point2& b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace

PolygonTriangulation triangulate_polygon(std::span<const glm::vec3> polygon) {
  PolygonTriangulation out;
  const std::size_t n = polygon.size();
  if (n < 3) {
    out.simple = false;
    return out;
  }
  out.corners.reserve(3 * (n - 2));
  if (n == 3) {
    out.corners = {0, 1, 2};
    return out;
  }
  // Newell's normal of the polygon about its centroid: the best-fit plane's normal, pointing
  // where the polygon runs counter-clockwise (Sutherland, Sproull & Schumacker 1974).
  glm::dvec3 centroid(0);
  for (const glm::vec3& p : polygon) centroid += glm::dvec3(p);
  centroid /= static_cast<double>(n);
  glm::dvec3 normal(0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 a = glm::dvec3(polygon[i]) - centroid;
    const glm::dvec3 b = glm::dvec3(polygon[(i + 1) % n]) - centroid;
    normal += glm::cross(a, b);
  }
  const double length = glm::length(normal);
  if (!(length > 0) || !std::isfinite(length)) {
    // No plane (all corners on a line or not finite): a fan, whose triangles are degenerate
    // and will be dropped and counted by finish_mesh.
    out.simple = false;
    for (uint32_t i = 1; i + 1 < n; ++i) out.corners.insert(out.corners.end(), {0, i, i + 1});
    return out;
  }
  normal /= length;
  // Orthonormal (u, v) in the plane with u × v = normal, so the polygon is counter-clockwise in
  // (u, v) coordinates.
  const glm::dvec3 helper = std::abs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(helper, normal));
  const glm::dvec3 v = glm::cross(normal, u);
  std::vector<Point2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 d = glm::dvec3(polygon[i]) - centroid;
    p[i] = {glm::dot(d, u), glm::dot(d, v)};
  }

  // Ear clipping (Meisters 1975) on a circular doubly linked list. An ear is a convex corner
  // whose triangle holds no other corner, boundary included, so that a corner on the
  // diagonal (a collinear vertex) cannot leave a zero-area triangle behind.
  std::vector<uint32_t> prev(n), next(n);
  for (uint32_t i = 0; i < n; ++i) {
    prev[i] = static_cast<uint32_t>((i + n - 1) % n);
    next[i] = static_cast<uint32_t>((i + 1) % n);
  }
  // `slack` is the sine of an angle: with float input, corners meant to be collinear come out
  // bent by ~1e-7, so the first search treats sin(angle) ≤ 1e-6 as flat (never an ear tip) and
  // a corner within that angle of an ear's edge as on it. Only if that finds no ear does a
  // second, exact search run, so slivers are cut only when nothing better exists.
  auto is_ear = [&](uint32_t i, double slack) {
    const uint32_t a = prev[i], c = next[i];
    const double ai = distance(p[a], p[i]), ic = distance(p[i], p[c]), ca = distance(p[c], p[a]);
    if (!(orient(p[a], p[i], p[c]) > slack * ai * ic)) return false;
    for (uint32_t j = next[c]; j != a; j = next[j]) {
      if (same_point(p[j], p[a]) || same_point(p[j], p[i]) || same_point(p[j], p[c])) continue;
      if (orient(p[a], p[i], p[j]) >= -slack * ai * distance(p[a], p[j]) &&
          orient(p[i], p[c], p[j]) >= -slack * ic * distance(p[i], p[j]) &&
          orient(p[c], p[a], p[j]) >= -slack * ca * distance(p[c], p[j])) {
        return false;
      }
    }
    return true;
  };
  auto clip = [&](uint32_t i) {
    out.corners.insert(out.corners.end(), {prev[i], i, next[i]});
    next[prev[i]] = next[i];
    prev[next[i]] = prev[i];
  };

  uint32_t current = 0;
  for (std::size_t remaining = n; remaining > 3; --remaining) {
    uint32_t i = current;
    bool found = false;
    for (const double slack : {1e-6, 0.0}) {
      i = current;
      for (std::size_t step = 0; step < remaining && !found; ++step) {
        if (is_ear(i, slack)) {
          found = true;
        } else {
          i = next[i];
        }
      }
      if (found) break;
    }
    if (!found) {
      // Not a simple polygon (or numerically too flat): cut the first convex corner, or any.
      out.simple = false;
      i = current;
      for (std::size_t step = 0; step < remaining; ++step, i = next[i]) {
        if (orient(p[prev[i]], p[i], p[next[i]]) > 0) break;
      }
    }
    current = next[i];
    clip(i);
  }
  out.corners.insert(out.corners.end(), {prev[current], current, next[current]});
  return out;
}

}  // namespace zs
