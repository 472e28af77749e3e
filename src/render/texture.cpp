// render/texture: the cache forwards to the image backend's TextureSystem
// (image/image_backend.h, src/image/oiio/oiio_texture.cpp). See texture.h.
#include "render/texture.h"

#include "image/image_backend.h"

namespace zs {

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

glm::dvec3 TextureCache::lookup(int id, double s, double t, TextureWrap wrap) const {
  return impl_->system->lookup(id, s, t, wrap == TextureWrap::periodic);
}

glm::dvec3 TextureCache::environment(int id, const glm::dvec3& d) const {
  return impl_->system->environment(id, d);
}

}  // namespace zs
