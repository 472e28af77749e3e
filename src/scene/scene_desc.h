// scene/scene_desc: the scene file as plain data, every value already checked for type and range
// and carrying where it was written. scene_file fills it from TOML; scene turns it into objects.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/error.h"

namespace zs {

/// The largest colour component, intensity, shininess or texture scale (and the inverse of the
/// smallest scale) a scene may give: products of a few of them stay far inside double and
/// float, so radiance never overflows to Inf (scene-format.md, Limits).
inline constexpr double kMaxSceneQuantity = 1e9;

/// A value with the place in the scene file it came from (default-constructed loc = a default).
template <class T>
struct Located {
  T value{};
  SourceLoc loc;
};

/// Root-finding strategy as written: a name plus numeric options, validated later against the
/// strategy registry (which knows each strategy's options) with the locations kept here.
struct StrategyDesc {
  Located<std::string> name;
  std::map<std::string, Located<double>> options;
  std::optional<Located<std::string>> precision;  ///< "float" or "double"; unset: [render]'s
};

/// [environment]: what rays that leave the scene see — the background and what mirrors reflect.
/// How an image texture is sampled between texels (`filter = "…"`): OpenImageIO's
/// InterpBilinear, InterpBicubic (a cubic B-spline) or InterpClosest, with MIP levels by the
/// ray footprint in every case.
enum class TextureFilter { bilinear, bicubic, closest };

struct EnvironmentDesc {
  enum class Kind { none, color, latlong, cubemap } kind = Kind::none;
  glm::dvec3 color{0};
  /// latlong: the image; cubemap: a pattern with {face} (px nx py ny pz nz) or one image in a
  /// horizontal-cross layout. Resolved against the scene file's directory and checked to exist.
  Located<std::string> path;
  double intensity = 1;
  double rotate = 0;  ///< degrees about +y
  TextureFilter filter = TextureFilter::bilinear;
  SourceLoc loc;
};

/// [render]: image size, sampling, and scene-wide defaults.
struct RenderDesc {
  int width = 800;
  int height = 800;
  int samples = 4;                     ///< per pixel, deterministic stratified pattern
  StrategyDesc strategy{{"march-bisect", {}}, {}, {}};  ///< default for implicit objects
  Located<std::string> precision{"double", {}};  ///< "float" or "double": root finding arithmetic
  glm::dvec3 background{0.05, 0.05, 0.07};  ///< linear RGB seen where rays miss
  int tile_size = 16;                  ///< pixels per tile edge for the parallel loop
  static constexpr int max_tile_size = 256;  ///< the largest tile_size a scene file may ask for
  int max_depth = 4;                   ///< mirror reflections followed per camera ray
  bool shadows = true;                 ///< `shadows = false`: no light casts shadow rays
  /// Where colours are added up (docs/scene-format.md, Colour): `linear` light, or `display`
  /// values as SURFER does — a pixel's shaded samples clamped to 1, averaged and written as the
  /// sRGB-encoded value (the film holds their decoded, linear equivalent).
  enum class ShadingSpace { linear, display } shading_space = ShadingSpace::linear;
  SourceLoc loc;                       ///< the [render] table, for size errors
};

/// [camera] (docs/architecture.md §4): perspective with `fov` or orthographic with `height`.
struct CameraDesc {
  glm::dvec3 eye{0, 0, 6};
  glm::dvec3 target{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fov = 40;             ///< vertical field of view in degrees (perspective)
  bool orthographic = false;   ///< `projection = "orthographic"`
  double height = 4;           ///< view height in world units (orthographic)
  SourceLoc loc;
  /// `stereo = { separation, convergence }`: a left and a right view (render/stereo).
  struct Stereo {
    double separation = 0;   ///< distance between the two eyes, world units
    double convergence = 0;  ///< distance along the view where the two views coincide
    bool anaglyph = false;   ///< `stereo_output = "anaglyph"` (red–cyan); else a side-by-side pair
    SourceLoc loc;
  };
  std::optional<Stereo> stereo;
};

/// [[light]]: a point light (position) or a directional light (direction it shines along).
struct LightDesc {
  bool directional = false;
  glm::dvec3 position{4, 5, 6};
  glm::dvec3 direction{0, -1, 0};  ///< direction light travels, for directional lights
  glm::dvec3 color{1, 1, 1};
  double intensity = 1;
  bool shadows = true;  ///< `shadows = false`: this light casts no shadow rays
  SourceLoc loc;
};

/// An image texture for a material's diffuse colour, and how surface points find their texel.
struct TextureDesc {
  Located<std::string> path;  ///< resolved against the scene file's directory
  enum class Mapping {
    automatic,  ///< meshes with UVs: uv; everything else: spherical
    uv,         ///< the mesh's texture coordinates
    spherical,  ///< (φ, ϑ) of the object-space point about the object's origin
    triplanar,  ///< three axis projections blended by the object-space normal
  } mapping = Mapping::automatic;
  double scale = 1;  ///< texture repeats per object unit (triplanar) or per turn (spherical)
  TextureFilter filter = TextureFilter::bilinear;
  SourceLoc loc;
};

/// [material.NAME]: coefficients per colour channel (linear RGB, or display values under
/// `shading_space = "display"`) and the shading model that uses them.
struct MaterialDesc {
  std::string name;
  Located<std::string> model{"phong", {}};  ///< a scene/shading_model name, checked when read
  glm::dvec3 diffuse{0.8, 0.8, 0.8};
  std::optional<glm::dvec3> ambient;   ///< unset: 0.15 × diffuse
  glm::dvec3 specular{0.4, 0.4, 0.4};
  double shininess = 40;
  glm::dvec3 reflect{0};               ///< mirror reflectance per channel (0: none)
  std::optional<TextureDesc> diffuse_texture;  ///< `diffuse = { texture = "…" }`
  std::optional<Located<std::string>> back;  ///< material seen from inside an implicit surface
  SourceLoc loc;
};

/// An object's bounds in its own coordinates: an axis-aligned box or a sphere about the origin.
struct BoundsDesc {
  enum class Kind { none, box, sphere } kind = Kind::none;
  glm::dvec3 lo{0}, hi{0};  ///< box corners
  double radius = 0;        ///< sphere radius
  SourceLoc loc;
};

/// [[object]]: an implicit surface (`equation`, `bounds`, …) or a triangle mesh (`mesh`).
struct ObjectDesc {
  std::string name;                      ///< `name`, or "object N" (1-based) when unnamed
  Located<std::string> equation;         ///< loc points at the first character inside the quotes
  std::map<std::string, Located<double>> params;
  BoundsDesc bounds;
  std::optional<StrategyDesc> strategy;  ///< unset: the [render] strategy
  std::optional<Located<std::string>> material;  ///< unset: the default material
  glm::dmat4 world_from_object{1.0};     ///< `transform`, composed
  std::optional<Located<std::string>> mesh;  ///< a mesh file, resolved against the scene file
  bool flat_shading = false;             ///< meshes: face normals instead of interpolated ones
  std::string surface;                   ///< `surface = "<id>"`: the catalog entry; else empty
  /// A catalog surface's recommended camera, carried into world space by `transform`; the scene
  /// uses the first one when the file has no [camera].
  std::optional<CameraDesc> surface_camera;
  SourceLoc loc;                         ///< the [[object]] header
};

/// One point of a [[volume]]'s transfer function: density → colour and opacity.
struct TransferPointDesc {
  double density = 0;
  glm::dvec3 color{1};
  double opacity = 0;  ///< extinction per world unit of length
  SourceLoc loc;
};

/// [[volume]]: a density field — an expression of x, y, z or a voxel grid file — inside bounds,
/// seen through a transfer function.
struct VolumeDesc {
  std::string name;                      ///< `name`, or "volume N" (1-based)
  Located<std::string> density;          ///< the expression (loc inside the quotes); empty: grid
  std::map<std::string, Located<double>> params;
  std::optional<Located<std::string>> grid;  ///< an INRIMAGE-4 file, resolved against the scene
  BoundsDesc bounds;
  std::vector<TransferPointDesc> transfer;   ///< strictly increasing density
  std::optional<Located<double>> step;   ///< marching step, world units; unset: diagonal / 256
  glm::dmat4 world_from_object{1.0};
  bool lit = false;                      ///< `shading = "lit"` (gradient-lit) or "emission"
  bool jitter = true;                    ///< `jitter = false`: samples at step midpoints
  SourceLoc loc;                         ///< the [[volume]] header
};

/// A whole scene file.
struct SceneDesc {
  std::string path;
  RenderDesc render;
  CameraDesc camera;
  EnvironmentDesc environment;
  std::vector<LightDesc> lights;   ///< empty in the file: two default lights are supplied
  std::map<std::string, MaterialDesc> materials;
  std::vector<ObjectDesc> objects;
  std::vector<VolumeDesc> volumes;
};

}  // namespace zs
