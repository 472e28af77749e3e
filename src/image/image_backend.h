// image/image_backend: everything zeroset does through OpenImageIO, behind one interface, so
// the `zeroset` executable need not link OpenImageIO. Debian's libOpenImageIO pulls in some 260
// shared libraries whose relocation and static initialisers cost ~0.4 s at every process start;
// the executable loads the OpenImageIO side (the module zeroset-oiio.so, src/image/oiio/) only
// when it first touches an image. Unit tests link the same implementation directly.
//
// Callers use the public functions of image_io.h, compare.h, image_check.h, heatmap.h,
// render/texture.h, render/environment.h and the gallery; only those forward to this interface.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/error.h"
#include "image/compare.h"
#include "image/film.h"
#include "image/image_check.h"
#include "image/image_io.h"

namespace zs {

/// Bumped whenever ImageBackend, TextureBackend or a type they pass changes: the loader refuses
/// a module built against another version.
inline constexpr int kImageBackendVersion = 2;

/// Sampling between texels: OpenImageIO's InterpBilinear, InterpBicubic, InterpClosest.
enum class TextureInterp { bilinear, bicubic, closest };

/// One texture lookup at (s, t) (t = 0 at the image top). The derivatives are how (s, t)
/// change across the pixel's footprint, which chooses the MIP level (all zero: level 0).
struct TextureQuery {
  double s = 0, t = 0;
  double dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
  TextureInterp interp = TextureInterp::bilinear;
  bool periodic = false;  ///< else clamped to the edge
};

/// One OpenImageIO TextureSystem (render/texture's TextureCache forwards to it).
class TextureBackend {
 public:
  virtual ~TextureBackend() = default;
  virtual int open(const std::string& path, const SourceLoc& where) = 0;
  virtual glm::dvec3 lookup(int id, const TextureQuery& query) const = 0;
  /// A lat-long map along `direction`; `ddx`, `ddy` span the footprint's directions (zero:
  /// level 0).
  virtual glm::dvec3 environment(int id, const glm::dvec3& direction, const glm::dvec3& ddx,
                                 const glm::dvec3& ddy, TextureInterp interp) const = 0;
};

/// A contact sheet (zeroset gallery): `tiles` films (nullptr: a failed entry, drawn as a dark
/// red square), each resized to `tile`×`tile` and labelled under it.
struct ContactSheetLayout {
  int tile = 0, label = 0, gap = 0, columns = 1;
  std::vector<const Film*> tiles;
  std::vector<std::string> labels;
};

class ImageBackend {
 public:
  virtual ~ImageBackend() = default;
  // image_io.h
  virtual void write_image(const std::string& path, const Film& film) const = 0;
  virtual LoadedImage read_image(const std::string& path, bool decode_srgb) const = 0;
  // compare.h
  virtual CompareResult compare_images(const std::string& result_path,
                                       const std::string& reference_path,
                                       const CompareThresholds& thresholds, int threads) const = 0;
  virtual bool write_difference_image(const std::string& result_path,
                                      const std::string& reference_path,
                                      const std::string& out_path, double gain,
                                      int threads) const = 0;
  // image_check.h
  virtual ImageExtent check_image_file(const std::string& path, const SourceLoc& where) const = 0;
  virtual ImageExtent image_extent(const std::string& path, const SourceLoc& where) const = 0;
  /// Coverage in [0, 1] of `text` drawn at (x, y) (baseline) on a w×h canvas, w·h values
  /// row-major; empty when the font cannot be used.
  virtual std::vector<float> text_coverage(int w, int h, int x, int y, const std::string& text,
                                           int size, const std::string& font) const = 0;
  /// `film` resized to n×n, filtered in linear light (alpha 1).
  virtual Film resized(const Film& film, int n) const = 0;
  virtual Film contact_sheet(const ContactSheetLayout& layout) const = 0;
  /// Cuts the 4×3 horizontal cross `path` into six square faces: checks the layout, creates
  /// `dir` and writes face f from the cell cells[f] = (column, row) to dir/files[f] plus an
  /// extension, in the cross's pixel type (8- and 16-bit: PNG, so still sRGB-decoded; else
  /// float EXR); files[f] becomes that path. Returns an error text ("" on success); on an
  /// error `dir` may exist and the caller removes it.
  virtual std::string cut_cube_cross(const std::string& path, const int (&cells)[6][2],
                                     const std::filesystem::path& dir,
                                     std::array<std::string, 6>& files) const = 0;
  // render/texture.h
  virtual std::unique_ptr<TextureBackend> make_texture_system() const = 0;
};

/// The backend: in the executable, loads the module on the first call (or joins the load that
/// preload_image_backend started); throws an input zs::Error naming the module file and
/// dlerror() when it cannot be loaded. In unit tests, the directly linked implementation.
const ImageBackend& image_backend();

/// Starts loading the backend on a background thread, so that it overlaps parsing and
/// rendering; image_backend() joins it. Does nothing where the backend is linked directly.
void preload_image_backend();

/// Waits for a load preload_image_backend started, if one is still running. main() calls it
/// before returning: a command that finishes before the ~0.4 s load would otherwise exit while
/// the loading thread runs OpenImageIO's plugins' static constructors (gdcm asserts and
/// aborts when its globals are destroyed and built at once). A load never started stays so.
void settle_image_backend();

/// Wall seconds the calling program has spent blocked in image_backend() waiting for the
/// module, and seconds the load itself took (0 for a linked backend or before the first load).
double image_backend_wait_seconds();
double image_backend_load_seconds();

}  // namespace zs
