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

  glm::dvec3 lookup(int id, const TextureQuery& q) const override {
    const Entry& e = entries_[static_cast<size_t>(id)];
    OIIO::TextureOpt options = with_interp(q.interp);
    options.swrap = options.twrap =
        q.periodic ? OIIO::TextureOpt::WrapPeriodic : OIIO::TextureOpt::WrapClamp;
    auto f = [](double v) { return static_cast<float>(v); };
    float rgb[3] = {0, 0, 0};
    if (!system_->texture(e.name, options, f(q.s), f(q.t), f(q.dsdx), f(q.dtdx), f(q.dsdy),
                          f(q.dtdy), 3, rgb))
      return glm::dvec3(0);
    return linear(e, rgb);
  }

  glm::dvec3 environment(int id, const glm::dvec3& d, const glm::dvec3& ddx,
                         const glm::dvec3& ddy, TextureInterp interp) const override {
    const Entry& e = entries_[static_cast<size_t>(id)];
    OIIO::TextureOpt options = with_interp(interp);
    options.swrap = OIIO::TextureOpt::WrapPeriodic;
    options.twrap = OIIO::TextureOpt::WrapClamp;
    auto v = [](const glm::dvec3& a) {
      return Imath::V3f(static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z));
    };
    float rgb[3] = {0, 0, 0};
    if (!system_->environment(e.name, options, v(d), v(ddx), v(ddy), 3, rgb)) return glm::dvec3(0);
    return linear(e, rgb);
  }

 private:
  struct Entry {
    OIIO::ustring name;
    bool srgb = false;  ///< 8-bit images store sRGB-encoded values: decode lookups to linear
  };

  /// Options with the filter asked for: OpenImageIO 2.4's own default is SmartBicubic (a
  /// B-spline when magnifying), not the bilinear interpolation the docs promise.
  static OIIO::TextureOpt with_interp(TextureInterp interp) {
    OIIO::TextureOpt options;
    switch (interp) {
      case TextureInterp::bilinear: options.interpmode = OIIO::TextureOpt::InterpBilinear; break;
      case TextureInterp::bicubic: options.interpmode = OIIO::TextureOpt::InterpBicubic; break;
      case TextureInterp::closest: options.interpmode = OIIO::TextureOpt::InterpClosest; break;
    }
    return options;
  }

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
