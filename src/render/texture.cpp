// render/texture: the cache forwards to the image backend's TextureSystem
// (image/image_backend.h, src/image/oiio/oiio_texture.cpp). See texture.h.
#include "render/texture.h"

#include "image/image_backend.h"

namespace zs {
namespace {

TextureInterp interp(TextureFilter filter) {
  switch (filter) {
    case TextureFilter::bicubic: return TextureInterp::bicubic;
    case TextureFilter::closest: return TextureInterp::closest;
    case TextureFilter::bilinear: break;
  }
  return TextureInterp::bilinear;
}

}  // namespace

struct TextureCache::Impl {
  std::unique_ptr<TextureBackend> system;
};

TextureCache::TextureCache() : impl_(std::make_unique<Impl>()) {
  impl_->system = image_backend().make_texture_system();
}

TextureCache::~TextureCache() = default;

int TextureCache::open(const std::string& path, const SourceLoc& where) {
  return impl_->system->open(path, where);
}

glm::dvec3 TextureCache::lookup(int id, double s, double t, TextureWrap wrap, TextureFilter filter,
                                const TextureFootprint& f) const {
  TextureQuery q;
  q.s = s;
  q.t = t;
  q.dsdx = f.dsdx;
  q.dtdx = f.dtdx;
  q.dsdy = f.dsdy;
  q.dtdy = f.dtdy;
  q.interp = interp(filter);
  q.periodic = wrap == TextureWrap::periodic;
  return impl_->system->lookup(id, q);
}

glm::dvec3 TextureCache::environment(int id, const glm::dvec3& d, TextureFilter filter,
                                     const glm::dvec3& ddx, const glm::dvec3& ddy) const {
  return impl_->system->environment(id, d, ddx, ddy, interp(filter));
}

}  // namespace zs
