#include "engine/render/scene_renderer.h"

#include <opencv2/imgproc.hpp>

#include "engine/render/avatar_model.h"
#include "engine/render/chunked_mesh.h"
#include "engine/render/gl.h"
#include "engine/render/mesh_buffer.h"
#include "engine/render/mesh_building.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/shader_program.h"
#include "engine/render/uav_model.h"

namespace evacsim::engine {
namespace {

// Furniture as the scan would show it: wood under 1 m, grey shelving above.
TriangleMesh FurnitureMesh(const std::vector<FurnitureBox>& furniture) {
  TriangleMesh out;
  for (const FurnitureBox& box : furniture) {
    const TriangleMesh::Color color = box.half_extents.z() > 0.5
                                          ? TriangleMesh::Color{150, 150, 160}
                                          : TriangleMesh::Color{150, 105, 60};
    const Eigen::Isometry3f pose = Eigen::Translation3f(box.center.cast<float>()) *
                                   Eigen::AngleAxisf(float(box.yaw), Eigen::Vector3f::UnitZ());
    AppendTransformed(Box(box.half_extents.cast<float>(), color), pose, &out);
  }
  return out;
}

Eigen::Matrix4f Placement(const Eigen::Vector3d& at, double yaw) {
  const Eigen::Isometry3f pose = Eigen::Translation3f(at.cast<float>()) *
                                 Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ());
  return pose.matrix();
}

// A framebuffer of colour and depth renderbuffers, remade when the size changes.
class Framebuffer {
 public:
  ~Framebuffer() { Release(); }
  void Bind(int width, int height) {
    if (width != width_ || height != height_) Make(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, width, height);
  }

 private:
  void Make(int width, int height) {
    Release();
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(2, rbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, rbo_[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, rbo_[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rbo_[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("the off-screen framebuffer is incomplete");
    }
    width_ = width;
    height_ = height;
  }
  void Release() {
    if (fbo_ == 0) return;
    glDeleteRenderbuffers(2, rbo_);
    glDeleteFramebuffers(1, &fbo_);
    fbo_ = 0;
  }
  unsigned fbo_ = 0, rbo_[2] = {0, 0};
  int width_ = 0, height_ = 0;
};

}  // namespace

struct SceneRenderer::Impl {
  Impl(const TriangleMesh& building, const std::vector<FurnitureBox>& boxes, double chunk_m)
      : world(building, chunk_m) {
    furniture.Upload(FurnitureMesh(boxes));
    uav.Upload(UavModel());
  }
  ShaderProgram program;
  ChunkedMesh world;
  MeshBuffer furniture, uav, avatar;
  Framebuffer framebuffer;
};

SceneRenderer::SceneRenderer(const TriangleMesh& world, const std::vector<FurnitureBox>& furniture,
                             double chunk_m)
    : impl_(std::make_unique<Impl>(world, furniture, chunk_m)) {}

SceneRenderer::~SceneRenderer() = default;

cv::Mat SceneRenderer::Render(const Camera& camera, const Actors& actors, int width, int height,
                              bool cull, RenderStats* stats) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
    throw RenderError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                      " is out of range (1 to 8192)");
  }
  Impl& r = *impl_;
  r.framebuffer.Bind(width, height);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glClearColor(0.72f, 0.80f, 0.88f, 1.0f);  // a pale sky beyond the building
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Eigen::Matrix4f view_projection = camera.Projection(double(width) / height) * camera.View();
  const Frustum frustum(view_projection);
  r.program.Use();
  r.program.SetCut(float(camera.cut_z));
  r.program.SetTransform(view_projection, Eigen::Matrix4f::Identity());
  const std::size_t drawn = r.world.Draw(cull ? &frustum : nullptr);
  r.furniture.Draw();
  if (actors.draw_uav) {
    r.program.SetTransform(view_projection, Placement(actors.uav, actors.uav_yaw));
    r.uav.Draw();
  }
  if (actors.draw_human) {
    AvatarPose pose;
    pose.walk_phase = actors.walk_phase;
    pose.walking = actors.walking;
    r.avatar.Upload(AvatarModel(pose));
    r.program.SetTransform(view_projection, Placement(actors.human_feet, actors.human_yaw));
    r.avatar.Draw();
  }
  cv::Mat rgba(height, width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL's rows run bottom-up
  if (stats) {
    stats->world_triangles = r.world.triangles();
    stats->drawn_triangles = drawn;
  }
  return bgr;
}

}  // namespace evacsim::engine
