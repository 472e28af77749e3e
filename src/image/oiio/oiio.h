// image/oiio: the OpenImageIO implementation of image/image_backend.h. Only this directory
// includes OpenImageIO headers; it is built into the module zeroset-oiio.so (for the
// executable) and into zs_image_oiio (for the unit tests).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "image/image_backend.h"

namespace zs::oiio {

// oiio_io.cpp
void write_image(const std::string& path, const Film& film);
LoadedImage read_image(const std::string& path, bool decode_srgb);

// oiio_compare.cpp
CompareResult compare_images(const std::string& result_path, const std::string& reference_path,
                             const CompareThresholds& thresholds, int threads);
bool write_difference_image(const std::string& result_path, const std::string& reference_path,
                            const std::string& out_path, double gain, int threads);

// oiio_check.cpp
ImageExtent check_image_file(const std::string& path, const SourceLoc& where);
ImageExtent image_extent(const std::string& path, const SourceLoc& where);

// oiio_draw.cpp
std::vector<float> text_coverage(int w, int h, int x, int y, const std::string& text, int size,
                                 const std::string& font);
Film resized(const Film& film, int n);
Film contact_sheet(const ContactSheetLayout& layout);
std::string cut_cube_cross(const std::string& path, const int (&cells)[6][2],
                           const std::filesystem::path& dir,
                           std::array<std::string, 6>& files);

// oiio_texture.cpp
std::unique_ptr<TextureBackend> make_texture_system();

/// The backend object over the functions above (oiio_backend.cpp).
const ImageBackend& backend();

}  // namespace zs::oiio
