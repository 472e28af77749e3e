// `zeroset povray SCENE -o out.pov`: the same scene for POV-Ray 3.7 — each polynomial object
// as `polynomial { N, xyz(i,j,k): c }` with `sturm`, clipped by its bounds, with the same
// camera, lights, background and a comparable Phong finish. bench/vs_povray.sh renders both.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"
#include "expr/expand.h"
#include "scene/scene.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

std::string vec(const glm::dvec3& v) { return fmt::format("<{:.17g}, {:.17g}, {:.17g}>", v.x, v.y, v.z); }

std::string rgb(const glm::dvec3& c) { return fmt::format("rgb <{:.6g}, {:.6g}, {:.6g}>", c.r, c.g, c.b); }

std::string camera(const Scene& scene) {
  const CameraDesc& c = scene.desc.camera;
  const double aspect = static_cast<double>(scene.desc.render.width) / scene.desc.render.height;
  // POV-Ray is left-handed; a negative `right` makes it right-handed like zeroset (POV-Ray
  // docs, "camera": right <-1.33, 0, 0>). `angle` is the horizontal field of view.
  if (c.orthographic)
    return fmt::format("camera {{\n  orthographic\n  location {}\n  sky {}\n  up y*{:.17g}\n"
                       "  right -x*{:.17g}\n  look_at {}\n}}\n",
                       vec(c.eye), vec(c.up), c.height, c.height * aspect, vec(c.target));
  const double half = std::tan(0.5 * c.fov * M_PI / 180.0);
  const double horizontal = 2 * std::atan(half * aspect) * 180.0 / M_PI;
  return fmt::format("camera {{\n  perspective\n  location {}\n  sky {}\n  up y\n"
                     "  right -x*{:.17g}\n  angle {:.17g}\n  look_at {}\n}}\n",
                     vec(c.eye), vec(c.up), aspect, horizontal, vec(c.target));
}

std::string finish(const Material& m) {
  auto mean = [](const glm::dvec3& c) { return (c.r + c.g + c.b) / 3; };
  // POV-Ray's ambient is a fraction of the pigment; zeroset's is a colour of its own.
  const double ambient = mean(m.diffuse) > 0 ? mean(m.ambient) / mean(m.diffuse) : 0;
  // POV-Ray's two highlights are the two models: `phong` (r·v)^phong_size and `specular`
  // (n·h)^(1/roughness).
  if (m.model == &blinn_phong_model())
    return fmt::format("pigment {{ color {} }} finish {{ ambient {:.6g} diffuse 1 "
                       "specular {:.6g} roughness {:.6g} }}",
                       rgb(m.diffuse), ambient, mean(m.specular),
                       m.shininess > 0 ? 1 / m.shininess : 1.0);
  return fmt::format("pigment {{ color {} }} finish {{ ambient {:.6g} diffuse 1 "
                     "phong {:.6g} phong_size {:.6g} }}",
                     rgb(m.diffuse), ambient, mean(m.specular), m.shininess);
}

/// Where the scene file wrote the object called `name` (its equation), for errors; else the file.
SourceLoc equation_loc(const Scene& scene, const std::string& name, const std::string& path) {
  for (const ObjectDesc& d : scene.desc.objects)
    if (d.name == name && !d.mesh) return d.equation.loc.file.empty() ? d.loc : d.equation.loc;
  return SourceLoc{path};
}

std::string object(const Scene& scene, const ImplicitObject& o, const std::string& path) {
  const auto terms = expr::expand_polynomial(o.field());
  if (!terms || o.field().degree() < 2)
    throw Error(equation_loc(scene, o.name(), path), fmt::format("object '{}' is not a polynomial of degree 2 or more: POV-Ray's "
                                "polynomial object cannot take it", o.name()));
  std::string s = fmt::format("// {}\npolynomial {{ {},\n", o.name(), o.field().degree());
  for (size_t n = 0; n < terms->size(); ++n) {
    const expr::Monomial& m = (*terms)[n];
    s += fmt::format("  xyz({},{},{}): {:.17g}{}\n", m.i, m.j, m.k, m.c,
                     n + 1 < terms->size() ? "," : "");
  }
  const Bounds& b = o.bounds();
  const std::string clip = b.kind == Bounds::Kind::sphere
                               ? fmt::format("sphere {{ 0, {:.17g} }}", b.radius)
                               : fmt::format("box {{ {}, {} }}", vec(b.lo), vec(b.hi));
  s += fmt::format("  sturm\n  clipped_by {{ {} }}\n  bounded_by {{ clipped_by }}\n", clip);
  s += "  texture { " + finish(scene.materials[o.front_material]) + " }\n";
  s += "  interior_texture { " + finish(scene.materials[o.back_material]) + " }\n";
  const glm::dmat4& m = o.world_from_object();
  s += "  matrix <";
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) s += fmt::format("{:.17g}{}", m[c][r], c == 3 && r == 2 ? ">\n" : ", ");
  return s + "}\n";
}

}  // namespace

int run_povray(const PovrayArgs& args) {
  const Scene scene = build_scene(read_any_scene_file(args.scene));
  for (const ObjectDesc& d : scene.desc.objects)
    if (d.mesh)
      throw Error(d.mesh->loc, "zeroset povray exports polynomial objects only; this object is a mesh");
  const RenderDesc& r = scene.desc.render;
  std::string pov = fmt::format(
      "// POV-Ray 3.7 version of {} (zeroset povray). Render with:\n"
      "//   povray +I<this file> +W{} +H{} +WT<threads> -D -A\n"
      "#version 3.7;\nglobal_settings {{ assumed_gamma 1.0 ambient_light rgb <1, 1, 1> }}\n"
      "background {{ color {} }}\n",
      args.scene, r.width, r.height, rgb(r.background));
  pov += camera(scene);
  for (const Light& l : scene.lights) {
    if (l.directional)
      pov += fmt::format("light_source {{ {} color {} parallel point_at {} }}\n",
                         vec(-1e4 * l.direction), rgb(l.radiance), vec(glm::dvec3(0)));
    else
      pov += fmt::format("light_source {{ {} color {} }}\n", vec(l.position), rgb(l.radiance));
  }
  for (const auto& o : scene.objects) pov += object(scene, *o, args.scene);
  write_file_atomically(args.output, pov);
  return 0;
}

}  // namespace zs
