#include "engine/render/shader_program.h"

#include <string>

#include "engine/render/gl.h"
#include "engine/render/offscreen_context.h"

namespace evacsim::engine {
namespace {

const char* const kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 color;
uniform mat4 view_projection;
uniform mat4 model;
out vec3 world;
out vec3 tint;
void main() {
  vec4 p = model * vec4(position, 1.0);
  world = p.xyz;
  tint = color.rgb;
  gl_Position = view_projection * p;
}
)";

const char* const kFragment = R"(#version 330 core
in vec3 world;
in vec3 tint;
uniform float cut_z;
out vec4 frag;
void main() {
  // The views from above look in through the ceiling: above the cut, what is
  // seen from its back (a ceiling from above) is not drawn, what is seen
  // from its front (the tops and faces of walls) is.
  if (world.z > cut_z && !gl_FrontFacing) discard;
  vec3 n = normalize(cross(dFdx(world), dFdy(world)));
  vec3 light = normalize(vec3(0.35, 0.25, 0.9));
  // Two-sided: a scan's faces point either way.
  float diffuse = abs(dot(n, light));
  frag = vec4(tint * (0.45 + 0.55 * diffuse), 1.0);
}
)";

unsigned Compile(unsigned type, const char* source) {
  const unsigned shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  int ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("shader does not compile: ") + log);
  }
  return shader;
}

}  // namespace

ShaderProgram::ShaderProgram() {
  const unsigned vertex = Compile(GL_VERTEX_SHADER, kVertex);
  unsigned fragment = 0;
  try {
    fragment = Compile(GL_FRAGMENT_SHADER, kFragment);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  program_ = glCreateProgram();
  glAttachShader(program_, vertex);
  glAttachShader(program_, fragment);
  glLinkProgram(program_);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  int ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    glDeleteProgram(program_);
    throw RenderError("shader program does not link");
  }
  view_projection_ = glGetUniformLocation(program_, "view_projection");
  model_ = glGetUniformLocation(program_, "model");
  cut_z_ = glGetUniformLocation(program_, "cut_z");
}

ShaderProgram::~ShaderProgram() {
  glDeleteProgram(program_);
}

void ShaderProgram::Use() const {
  glUseProgram(program_);
}

void ShaderProgram::SetCut(float z) const {
  glUniform1f(cut_z_, z);
}

void ShaderProgram::SetTransform(const Eigen::Matrix4f& view_projection,
                                 const Eigen::Matrix4f& model) const {
  glUniformMatrix4fv(view_projection_, 1, GL_FALSE, view_projection.data());  // column-major
  glUniformMatrix4fv(model_, 1, GL_FALSE, model.data());
}

}  // namespace evacsim::engine
