#include "render/texture.h"

#include <algorithm>
#include <vector>

#include <fmt/format.h>
#include <glm/common.hpp>
// Imath before texture.h, or texture.h leaves Imath::V3f incomplete (DESIGN.md §6).
#include <OpenImageIO/Imath.h>
#include <OpenImageIO/texture.h>

#include "image/image_check.h"
#include "image/image_io.h"

namespace zs {

struct TextureCache::Impl {
  struct Entry {
    OIIO::ustring name;
    bool srgb = false;  ///< 8-bit images store sRGB-encoded values: decode lookups to linear
  };
  OIIO::TextureSystem* system = nullptr;
  std::vector<Entry> entries;

  glm::dvec3 linear(const Entry& e, float rgb[3]) const {
    if (e.srgb)
      for (int k = 0; k < 3; ++k) rgb[k] = srgb_decode(std::clamp(rgb[k], 0.0f, 1.0f));
    // HDR images may hold small negative values from their encoders: clamp them.
    return glm::max(glm::dvec3(rgb[0], rgb[1], rgb[2]), glm::dvec3(0));
  }
};

TextureCache::TextureCache() : impl_(std::make_unique<Impl>()) {
  impl_->system = OIIO::TextureSystem::create(/*shared=*/false);
  // Untiled images (PNG, JPEG, plain EXR) get MIP levels made on the fly.
  impl_->system->attribute("automip", 1);
  impl_->system->attribute("autotile", 64);
}

TextureCache::~TextureCache() {
  if (impl_->system) OIIO::TextureSystem::destroy(impl_->system);
}

int TextureCache::open(const std::string& path, const SourceLoc& where) {
  for (size_t i = 0; i < impl_->entries.size(); ++i)
    if (impl_->entries[i].name == path) return static_cast<int>(i);
  check_image_file(path, where);  // the TextureSystem reads lazily and hides truncation
  Impl::Entry entry{OIIO::ustring(path), false};
  OIIO::ImageSpec spec;
  if (!impl_->system->get_imagespec(entry.name, 0, spec))
    throw Error(where, fmt::format("cannot read texture '{}': {}", path, impl_->system->geterror()));
  if (spec.nchannels < 3)
    throw Error(where, fmt::format("texture '{}' has {} channel(s); RGB is needed", path,
                                   spec.nchannels));
  entry.srgb = spec.format == OIIO::TypeDesc::UINT8 ||
               OIIO::Strutil::iequals(spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
  impl_->entries.push_back(entry);
  return static_cast<int>(impl_->entries.size() - 1);
}

glm::dvec3 TextureCache::lookup(int id, double s, double t, TextureWrap wrap) const {
  const Impl::Entry& e = impl_->entries[static_cast<size_t>(id)];
  OIIO::TextureOpt options;
  options.swrap = options.twrap =
      wrap == TextureWrap::clamp ? OIIO::TextureOpt::WrapClamp : OIIO::TextureOpt::WrapPeriodic;
  float rgb[3] = {0, 0, 0};
  if (!impl_->system->texture(e.name, options, static_cast<float>(s), static_cast<float>(t), 0, 0,
                              0, 0, 3, rgb))
    return glm::dvec3(0);
  return impl_->linear(e, rgb);
}

glm::dvec3 TextureCache::environment(int id, const glm::dvec3& d) const {
  const Impl::Entry& e = impl_->entries[static_cast<size_t>(id)];
  OIIO::TextureOpt options;
  options.swrap = OIIO::TextureOpt::WrapPeriodic;
  options.twrap = OIIO::TextureOpt::WrapClamp;
  const Imath::V3f r(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z));
  const Imath::V3f zero(0, 0, 0);
  float rgb[3] = {0, 0, 0};
  if (!impl_->system->environment(e.name, options, r, zero, zero, 3, rgb)) return glm::dvec3(0);
  return impl_->linear(e, rgb);
}

}  // namespace zs
