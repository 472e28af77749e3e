#include "math/transform.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace zs {

double max_abs(const glm::dvec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

bool is_finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::dvec3 unit_vector(const glm::dvec3& v) {
  const double m = max_abs(v);
  if (!(m > 0) || !std::isfinite(m)) return glm::dvec3(std::nan(""));
  // Scaled by the power of two nearest 1/m, component by component (exact, and 2^1074 for a
  // subnormal m would overflow as one factor).
  const int e = std::ilogb(m);
  const glm::dvec3 s(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
  return s / glm::length(s);
}

glm::dmat4 translation(const glm::dvec3& t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

glm::dmat4 scaling(const glm::dvec3& s) {
  glm::dmat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return m;
}

glm::dmat4 rotation(const glm::dvec3& axis, double degrees) {
  const glm::dvec3 k = unit_vector(axis);
  const double theta = degrees * M_PI / 180.0;
  const double s = std::sin(theta), c = 1 - std::cos(theta);
  // K v = k × v; GLM matrices are indexed [column][row].
  glm::dmat3 K(0.0);
  K[1][0] = -k.z;
  K[2][0] = k.y;
  K[0][1] = k.z;
  K[2][1] = -k.x;
  K[0][2] = -k.y;
  K[1][2] = k.x;
  const glm::dmat3 R = glm::dmat3(1.0) + s * K + c * (K * K);
  return glm::dmat4(R);
}

glm::dmat4 from_rows(const double rows[4][4]) {
  glm::dmat4 m;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) m[column][row] = rows[row][column];
  return m;
}

glm::dmat3 normal_matrix(const glm::dmat4& world_from_object) {
  return glm::transpose(glm::inverse(glm::dmat3(world_from_object)));
}

}  // namespace zs
