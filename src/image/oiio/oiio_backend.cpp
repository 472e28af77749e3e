// image/oiio/oiio_backend: the ImageBackend object over the OpenImageIO functions of oiio.h.
#include "image/oiio/oiio.h"

namespace zs::oiio {
namespace {

class OiioBackend final : public ImageBackend {
 public:
  void write_image(const std::string& path, const Film& film) const override {
    oiio::write_image(path, film);
  }
  LoadedImage read_image(const std::string& path, bool decode_srgb) const override {
    return oiio::read_image(path, decode_srgb);
  }
  CompareResult compare_images(const std::string& result_path, const std::string& reference_path,
                               const CompareThresholds& thresholds, int threads) const override {
    return oiio::compare_images(result_path, reference_path, thresholds, threads);
  }
  bool write_difference_image(const std::string& result_path, const std::string& reference_path,
                              const std::string& out_path, double gain,
                              int threads) const override {
    return oiio::write_difference_image(result_path, reference_path, out_path, gain, threads);
  }
  ImageExtent check_image_file(const std::string& path, const SourceLoc& where) const override {
    return oiio::check_image_file(path, where);
  }
  ImageExtent image_extent(const std::string& path, const SourceLoc& where) const override {
    return oiio::image_extent(path, where);
  }
  std::vector<float> text_coverage(int w, int h, int x, int y, const std::string& text, int size,
                                   const std::string& font) const override {
    return oiio::text_coverage(w, h, x, y, text, size, font);
  }
  Film resized(const Film& film, int n) const override { return oiio::resized(film, n); }
  Film contact_sheet(const ContactSheetLayout& layout) const override {
    return oiio::contact_sheet(layout);
  }
  std::string cut_cube_cross(const std::string& path, const int (&cells)[6][2],
                             const std::filesystem::path& dir,
                             std::array<std::string, 6>& files) const override {
    return oiio::cut_cube_cross(path, cells, dir, files);
  }
  std::unique_ptr<TextureBackend> make_texture_system() const override {
    return oiio::make_texture_system();
  }
};

}  // namespace

const ImageBackend& backend() {
  static const OiioBackend instance;
  return instance;
}

}  // namespace zs::oiio
