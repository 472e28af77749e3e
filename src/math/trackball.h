// math/trackball: the virtual trackball — a drag between two screen points turned into a
// rotation (the course notes, Section 8; Shoemake's arcball with Holroyd's hyperbolic sheet).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace zs {

/// The point of the virtual trackball under screen point p, in coordinates where the ball of
/// radius r sits at the origin, x right, y up and z towards the viewer: on the sphere
/// z = √(r² − |p|²) while |p|² ≤ r²/2, beyond that on the hyperbolic sheet z = r²/(2|p|), which
/// meets the sphere there with the same height and slope, so a drag off the ball keeps turning.
glm::dvec3 trackball_point(const glm::dvec2& p, double radius = 1);

/// The rotation (orthonormal, det 1, in the same coordinates) that a drag from screen point a
/// to b gives: the axis is a × b of their trackball points, the angle the arc between them, and
/// the matrix Rodrigues' formula (math/transform's rotation). No motion gives the identity;
/// points on opposite sides (the arc near 180°, where a × b vanishes) turn about an axis
/// perpendicular to both, so the result is finite and orthonormal for any finite a and b.
glm::dmat3 trackball_rotation(const glm::dvec2& a, const glm::dvec2& b, double radius = 1);

}  // namespace zs
