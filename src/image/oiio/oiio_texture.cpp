// image/oiio/oiio_texture: one OpenImageIO TextureSystem behind TextureBackend (render/texture's
// TextureCache forwards to it).
#include <algorithm>
#include <vector>

#include <fmt/format.h>
#include <glm/common.hpp>
// Imath before texture.h, or texture.h leaves Imath::V3f incomplete (docs/architecture.md §11).
#include <OpenImageIO/Imath.h>
#include <OpenImageIO/texture.h>

#include "image/oiio/oiio.h"

namespace zs::oiio {
namespace {

class Textures final : public TextureBackend {
 public:
  Textures() {
    system_ = OIIO::TextureSystem::create(/*shared=*/false);
    // Untiled images (PNG, JPEG, plain EXR) get MIP levels made on the fly.
    system_->attribute("automip", 1);
    system_->attribute("autotile", 64);
  }
  ~Textures() override {
    if (system_) OIIO::TextureSystem::destroy(system_);
  }
  Textures(const Textures&) = delete;
  Textures& operator=(const Textures&) = delete;

  int open(const std::string& path, const SourceLoc& where) override {
    for (size_t i = 0; i < entries_.size(); ++i)
      if (entries_[i].name == path) return static_cast<int>(i);
    oiio::check_image_file(path, where);  // the TextureSystem reads lazily and hides truncation
    Entry entry{OIIO::ustring(path), false};
    OIIO::ImageSpec spec;
    if (!system_->get_imagespec(entry.name, 0, spec))
      throw Error(where, fmt::format("cannot read texture '{}': {}", path, system_->geterror()));
    if (spec.nchannels < 3)
      throw Error(where, fmt::format("texture '{}' has {} channel(s); RGB is needed", path,
                                     spec.nchannels));
    entry.srgb = spec.format == OIIO::TypeDesc::UINT8 ||
                 OIIO::Strutil::iequals(spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
    entries_.push_back(entry);
    return static_cast<int>(entries_.size() - 1);
  }

  glm::dvec3 lookup(int id, double s, double t, bool periodic) const override {
    const Entry& e = entries_[static_cast<size_t>(id)];
    OIIO::TextureOpt options;
    options.swrap = options.twrap =
        periodic ? OIIO::TextureOpt::WrapPeriodic : OIIO::TextureOpt::WrapClamp;
    float rgb[3] = {0, 0, 0};
    if (!system_->texture(e.name, options, static_cast<float>(s), static_cast<float>(t), 0, 0, 0,
                          0, 3, rgb))
      return glm::dvec3(0);
    return linear(e, rgb);
  }

  glm::dvec3 environment(int id, const glm::dvec3& d) const override {
    const Entry& e = entries_[static_cast<size_t>(id)];
    OIIO::TextureOpt options;
    options.swrap = OIIO::TextureOpt::WrapPeriodic;
    options.twrap = OIIO::TextureOpt::WrapClamp;
    const Imath::V3f r(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z));
    const Imath::V3f zero(0, 0, 0);
    float rgb[3] = {0, 0, 0};
    if (!system_->environment(e.name, options, r, zero, zero, 3, rgb)) return glm::dvec3(0);
    return linear(e, rgb);
  }

 private:
  struct Entry {
    OIIO::ustring name;
    bool srgb = false;  ///< 8-bit images store sRGB-encoded values: decode lookups to linear
  };

  static glm::dvec3 linear(const Entry& e, float rgb[3]) {
    if (e.srgb)
      for (int k = 0; k < 3; ++k) rgb[k] = srgb_decode(std::clamp(rgb[k], 0.0f, 1.0f));
    // HDR images may hold small negative values from their encoders: clamp them.
    return glm::max(glm::dvec3(rgb[0], rgb[1], rgb[2]), glm::dvec3(0));
  }

  OIIO::TextureSystem* system_ = nullptr;
  std::vector<Entry> entries_;
};

}  // namespace

std::unique_ptr<TextureBackend> make_texture_system() { return std::make_unique<Textures>(); }

}  // namespace zs::oiio
