#include "engine/render/offscreen_context.h"

#include <GL/osmesa.h>

#include <vector>

#include "engine/render/gl.h"

namespace evacsim::engine {

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a buffer to be current; drawing goes to framebuffer objects.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4 * 4);
};

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw RenderError("OSMesa: cannot create an OpenGL 3.3 core context");
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    OSMesaDestroyContext(impl_->context);
    throw RenderError("OSMesa: cannot make the context current");
  }
}

OffscreenContext::~OffscreenContext() {
  OSMesaDestroyContext(impl_->context);
}

std::string OffscreenContext::Version() const {
  return reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

std::string OffscreenContext::Renderer() const {
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

}  // namespace evacsim::engine
