// math/transform: object ↔ world placement as 4×4 matrices (GLM, column vectors, double) and
// the matrices a scene file composes them from. Rotations by axis–angle use Rodrigues' formula.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace zs {

/// v / |v| computed at v's own scale (divided by its largest component first), so that a vector
/// of 1e-200 or 1e300 normalises where glm::normalize under- or overflows to NaN. NaN for a zero
/// or non-finite v: callers refuse those first, and check the result with is_unit.
glm::dvec3 unit_vector(const glm::dvec3& v);
/// True when every component of v is finite.
bool is_finite(const glm::dvec3& v);
/// The largest |component| of v.
double max_abs(const glm::dvec3& v);

/// Translation by t.
glm::dmat4 translation(const glm::dvec3& t);
/// Scale by s per axis.
glm::dmat4 scaling(const glm::dvec3& s);
/// Rotation by `degrees` about `axis` (any non-zero length), right-handed, by Rodrigues'
/// formula R = I + sin θ K + (1 − cos θ) K² with K the cross-product matrix of the unit axis.
glm::dmat4 rotation(const glm::dvec3& axis, double degrees);
/// The matrix written row by row (rows[i][j] = row i, column j), as scene files write it.
glm::dmat4 from_rows(const double rows[4][4]);

/// The matrix that takes normals from object to world space: (M⁻¹)ᵀ of M's linear part.
glm::dmat3 normal_matrix(const glm::dmat4& world_from_object);

}  // namespace zs
