// Vertex and face colours of meshes (COFF, OFF face colours, OBJ and PLY vertex colours) as the
// diffuse colour: each pixel of a two-triangle quad against the barycentric interpolation of its
// corners' colours computed here, face colours flat, the mean on flat-shaded meshes, and the
// default ambient following the colour. One directional light along the view, no specular, the
// material's diffuse white and its ambient the default 0.15 × diffuse: a lit pixel is exactly
// 1.15 × colour (n·l = 1), an unlit one 0.15 × colour.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

// The quad's corners (z = 0, facing +z) and their colours; triangles (0 1 2) and (0 2 3).
const glm::dvec3 kCorner[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
const glm::dvec3 kColor[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
const int kTriangle[2][3] = {{0, 1, 2}, {0, 2, 3}};

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_mesh_color_" + std::to_string(getpid()));
  Scratch() {
    fs::create_directories(dir);
    // COFF: colours as bytes on two vertices and reals on the others (Geomview allows both).
    std::ofstream(dir / "quad.off") << "COFF\n4 2 0\n-1 -1 0 255 0 0 255\n1 -1 0 0 255 0 255\n"
                                       "1 1 0 0 0 1.0 1\n-1 1 0 1.0 1 1 1\n3 0 1 2\n3 0 2 3\n";
    std::ofstream(dir / "faces.off") << "OFF\n4 2 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n"
                                        "3 0 1 2 255 128 0\n3 0 2 3 0 0.5 1 1\n";
    std::ofstream(dir / "quad.obj") << "v -1 -1 0 1 0 0\nv 1 -1 0 0 1 0\nv 1 1 0 0 0 1\n"
                                       "v -1 1 0 1 1 1\nf 1 2 3\nf 1 3 4\n";
    std::ofstream(dir / "quad.ply")
        << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
           "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
           "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
           "-1 -1 0 255 0 0\n1 -1 0 0 255 0\n1 1 0 0 0 255\n-1 1 0 255 255 255\n"
           "3 0 1 2\n3 0 2 3\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  RenderResult render_mesh(const std::string& file, const std::string& extra = "",
                           const std::string& light = "[0, 0, -1]") const {
    const std::string text = R"toml(
[render]
width = 32
height = 32
samples = 1
background = [0, 0, 0]
[camera]
eye = [0, 0, 5]
projection = "orthographic"
height = 2.4
[[light]]
direction = )toml" + light + R"toml(
[material.plain]
diffuse = [1, 1, 1]
specular = [0, 0, 0]
[[object]]
material = "plain"
mesh = ")toml" + file + "\"\n" + extra;
    return render(build_scene(parse_scene_text(text, (dir / "scene.toml").string())));
  }
};

/// The pixel centre (i, j) on the z = 0 plane (orthographic along −z, 2.4 high).
glm::dvec3 pixel_point(int i, int j) {
  return {(2 * (i + 0.5) / 32 - 1) * 1.2, (1 - 2 * (j + 0.5) / 32) * 1.2, 0};
}

/// Which triangle holds p (the diagonal from corner 0 to 2 splits the quad), and p's
/// barycentric weights in it.
int barycentric(const glm::dvec3& p, double w[3]) {
  const int t = p.y <= p.x ? 0 : 1;
  const glm::dvec3 a = kCorner[kTriangle[t][0]], b = kCorner[kTriangle[t][1]],
                   c = kCorner[kTriangle[t][2]];
  const double area = glm::cross(b - a, c - a).z;
  w[0] = glm::cross(b - p, c - p).z / area;
  w[1] = glm::cross(c - p, a - p).z / area;
  w[2] = 1 - w[0] - w[1];
  return t;
}

glm::dvec3 pixel(const RenderResult& r, int i, int j) {
  const auto& c = r.film.rgba(i, j);
  return {c[0], c[1], c[2]};
}

constexpr double kLit = 1 + ambient_per_diffuse;

/// Every pixel well inside the quad against scale × `want(triangle, weights)`.
/// Pixels on the diagonal are left out: they may hit either triangle, which matters where the
/// colour is flat per triangle.
template <class F>
void check_quad(const RenderResult& r, F want, const std::string& what, double scale = kLit) {
  int checked = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const glm::dvec3 p = pixel_point(i, j);
      if (std::abs(p.x) > 0.95 || std::abs(p.y) > 0.95 || std::abs(p.x - p.y) < 0.05) continue;
      double w[3];
      const int t = barycentric(p, w);
      const glm::dvec3 expected = scale * want(t, w), got = pixel(r, i, j);
      // Embree's barycentrics are float: a few ulps of 1.
      EXPECT_NEAR(glm::length(got - expected), 0, 1e-5)
          << what << " pixel (" << i << ", " << j << "): got (" << got.x << ", " << got.y << ", "
          << got.z << "), want (" << expected.x << ", " << expected.y << ", " << expected.z << ")";
      ++checked;
    }
  EXPECT_GT(checked, 500) << what;
}

glm::dvec3 interpolated(int t, const double w[3]) {
  return w[0] * kColor[kTriangle[t][0]] + w[1] * kColor[kTriangle[t][1]] +
         w[2] * kColor[kTriangle[t][2]];
}

TEST(MeshColor, VertexColoursInterpolateBarycentrically) {
  Scratch s;
  check_quad(s.render_mesh("quad.off"), interpolated, "COFF");
  check_quad(s.render_mesh("quad.obj"), interpolated, "OBJ");
  check_quad(s.render_mesh("quad.ply"), interpolated, "PLY");
}

TEST(MeshColor, FaceColoursAreFlat) {
  Scratch s;
  const glm::dvec3 face[2] = {{1, 128 / 255.0, 0}, {0, 0.5, 1}};
  check_quad(s.render_mesh("faces.off"), [&](int t, const double*) { return face[t]; },
             "OFF face colours");
}

TEST(MeshColor, FlatShadingTakesTheTriangleMean) {
  Scratch s;
  check_quad(
      s.render_mesh("quad.off", "shading = \"flat\"\n"),
      [](int t, const double*) {
        return (kColor[kTriangle[t][0]] + kColor[kTriangle[t][1]] + kColor[kTriangle[t][2]]) / 3.0;
      },
      "flat COFF");
}

TEST(MeshColor, DefaultAmbientFollowsTheColour) {
  // The light shines from behind the quad: only the ambient, 0.15 × diffuse × colour, is left.
  Scratch s;
  check_quad(s.render_mesh("quad.off", "", "[0, 0, 1]"), interpolated, "ambient", ambient_per_diffuse);
}

}  // namespace
}  // namespace zs
