// geom/volume: a participating medium — a density field inside bounds (an expression of x, y, z
// or a voxel grid, trilinearly interpolated) and the transfer function that maps density to
// colour and opacity. Rendering (ray marching, compositing) is render/volume's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "expr/expr.h"
#include "geom/bounds.h"
#include "geom/inr_reader.h"

namespace zs {

/// One point of a transfer function.
struct TransferPoint {
  double density = 0;
  glm::dvec3 color{1};  ///< linear RGB emitted per unit opacity
  double opacity = 0;   ///< extinction coefficient μ per world unit of length (Lambert–Beer)
};

/// Piecewise linear density → (colour, opacity), constant beyond the first and last points.
class TransferFunction {
 public:
  TransferFunction() = default;
  /// `points` sorted by strictly increasing density, at least one.
  explicit TransferFunction(std::vector<TransferPoint> points);

  /// Colour and opacity at `density`, interpolated linearly between the points around it.
  TransferPoint at(double density) const;
  /// The largest opacity any density can get.
  double max_opacity() const { return max_opacity_; }
  const std::vector<TransferPoint>& points() const { return points_; }

 private:
  std::vector<TransferPoint> points_;
  double max_opacity_ = 0;
};

/// Trilinear interpolation of a cell-centred grid stretched over the box [lo, hi]: voxel
/// (i, j, k) is the value at lo + (i + ½, j + ½, k + ½)·cell; within half a cell of a face the
/// nearest layer's values hold.
double trilinear(const VoxelGrid& grid, const glm::dvec3& lo, const glm::dvec3& hi,
                 const glm::dvec3& p);

/// A density field placed in the world.
class Volume {
 public:
  /// Density from an expression.
  Volume(std::string name, expr::Tape density, Bounds bounds, TransferFunction transfer,
         double step, const glm::dmat4& world_from_object);
  /// Density from a grid over `bounds`' box.
  Volume(std::string name, std::shared_ptr<const VoxelGrid> grid, Bounds bounds,
         TransferFunction transfer, double step, const glm::dmat4& world_from_object);

  /// Density at an object-space point inside the bounds. An expression that is not finite
  /// there (log of a negative, 0/0) gives 0 and sets `nonfinite`.
  double density(const glm::dvec3& object_point, bool& nonfinite) const;
  /// ∇density at an object-space point: dual numbers for an expression, central differences
  /// one voxel wide for a grid.
  glm::dvec3 gradient(const glm::dvec3& object_point) const;
  /// An object-space gradient as a world-space normal direction (not normalised).
  glm::dvec3 normal_to_world(const glm::dvec3& g) const { return normal_to_world_ * g; }
  /// The world ray o + t·d in object space (same t; the transform is affine).
  void to_object(const glm::dvec3& o, const glm::dvec3& d, glm::dvec3& local_o,
                 glm::dvec3& local_d) const;

  const std::string& name() const { return name_; }
  const Bounds& bounds() const { return bounds_; }
  const TransferFunction& transfer() const { return transfer_; }
  /// Marching step in world units along the ray.
  double step() const { return step_; }
  bool is_grid() const { return grid_ != nullptr; }
  const VoxelGrid* grid() const { return grid_.get(); }
  const expr::Tape& expression() const { return density_; }

  /// `shading = "lit"`: samples are lit by the scene's lights with −∇density as the normal
  /// (Levoy 1988); otherwise the transfer colour is emitted as it is.
  bool lit = false;
  /// Samples at a per-ray offset within each step (a hash of the ray, so still deterministic)
  /// instead of at the midpoints: the bands of a fixed step pattern become fine noise that
  /// sampling averages out. Off: the midpoint rule.
  bool jitter = true;

 private:
  std::string name_;
  expr::Tape density_;
  std::shared_ptr<const VoxelGrid> grid_;
  Bounds bounds_;
  TransferFunction transfer_;
  double step_;
  glm::dmat4 object_from_world_;
  glm::dmat3 normal_to_world_;
};

}  // namespace zs
