#include "geom/volume.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/matrix.hpp>

namespace zs {

TransferFunction::TransferFunction(std::vector<TransferPoint> points) : points_(std::move(points)) {
  for (const TransferPoint& p : points_) max_opacity_ = std::max(max_opacity_, p.opacity);
}

TransferPoint TransferFunction::at(double density) const {
  if (points_.empty()) return {density, glm::dvec3(0), 0};
  if (density <= points_.front().density) return points_.front();
  if (density >= points_.back().density) return points_.back();
  // First point above `density`; the one before it is at or below.
  const auto above = std::upper_bound(
      points_.begin(), points_.end(), density,
      [](double d, const TransferPoint& p) { return d < p.density; });
  const TransferPoint& b = *above;
  const TransferPoint& a = *(above - 1);
  const double s = (density - a.density) / (b.density - a.density);
  return {density, a.color + s * (b.color - a.color), a.opacity + s * (b.opacity - a.opacity)};
}

double trilinear(const VoxelGrid& grid, const glm::dvec3& lo, const glm::dvec3& hi,
                 const glm::dvec3& p) {
  const int n[3] = {grid.nx, grid.ny, grid.nz};
  int i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    // Continuous voxel coordinate: voxel centres at whole numbers.
    const double u = (p[a] - lo[a]) / (hi[a] - lo[a]) * n[a] - 0.5;
    const double c = std::clamp(u, 0.0, static_cast<double>(n[a] - 1));
    const double base = std::floor(c);
    i0[a] = static_cast<int>(base);
    i1[a] = std::min(i0[a] + 1, n[a] - 1);
    f[a] = c - base;
  }
  auto lerp = [](double x, double y, double t) { return x + t * (y - x); };
  const double c00 = lerp(grid.at(i0[0], i0[1], i0[2]), grid.at(i1[0], i0[1], i0[2]), f[0]);
  const double c10 = lerp(grid.at(i0[0], i1[1], i0[2]), grid.at(i1[0], i1[1], i0[2]), f[0]);
  const double c01 = lerp(grid.at(i0[0], i0[1], i1[2]), grid.at(i1[0], i0[1], i1[2]), f[0]);
  const double c11 = lerp(grid.at(i0[0], i1[1], i1[2]), grid.at(i1[0], i1[1], i1[2]), f[0]);
  return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
}

Volume::Volume(std::string name, expr::Tape density, Bounds bounds, TransferFunction transfer,
               double step, const glm::dmat4& world_from_object)
    : name_(std::move(name)),
      density_(std::move(density)),
      bounds_(bounds),
      transfer_(std::move(transfer)),
      step_(step),
      object_from_world_(glm::inverse(world_from_object)) {}

Volume::Volume(std::string name, std::shared_ptr<const VoxelGrid> grid, Bounds bounds,
               TransferFunction transfer, double step, const glm::dmat4& world_from_object)
    : name_(std::move(name)),
      grid_(std::move(grid)),
      bounds_(bounds),
      transfer_(std::move(transfer)),
      step_(step),
      object_from_world_(glm::inverse(world_from_object)) {}

double Volume::density(const glm::dvec3& p, bool& nonfinite) const {
  if (grid_) return trilinear(*grid_, bounds_.lo, bounds_.hi, p);
  const double value = density_.eval(p.x, p.y, p.z);
  if (std::isfinite(value)) return value;
  nonfinite = true;
  return 0;
}

void Volume::to_object(const glm::dvec3& o, const glm::dvec3& d, glm::dvec3& local_o,
                       glm::dvec3& local_d) const {
  local_o = glm::dvec3(object_from_world_ * glm::dvec4(o, 1.0));
  local_d = glm::dvec3(object_from_world_ * glm::dvec4(d, 0.0));
}

}  // namespace zs
