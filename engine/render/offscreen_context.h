// An OpenGL context with no display and no GPU: OSMesa's llvmpipe, core
// profile 3.3 or higher. The renderer draws into its own framebuffer
// objects, so it needs only that some context is current: an EGL context
// could stand in without touching it.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenContext {
 public:
  // Creates the context and makes it current on this thread. Throws
  // RenderError when OSMesa cannot give a 3.3 core context.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // GL_VERSION and GL_RENDERER, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  std::string Version() const;
  std::string Renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evacsim::engine
