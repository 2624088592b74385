// The one GLSL 3.30 program the renderer draws with: vertex colours, flat
// shading from the screen-space derivatives of the position (scan normals
// are unreliable, and no normal attribute is needed), one directional light.
#pragma once

#include <Eigen/Core>

namespace evacsim::engine {

class ShaderProgram {
 public:
  ShaderProgram();  // throws RenderError with the compiler's log
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void Use() const;
  void SetTransform(const Eigen::Matrix4f& view_projection, const Eigen::Matrix4f& model) const;
  // Above this height, faces seen from behind are not drawn.
  void SetCut(float z) const;

 private:
  unsigned program_ = 0;
  int view_projection_ = -1, model_ = -1, cut_z_ = -1;
};

}  // namespace evacsim::engine
