// The off-screen renderer on real images: its context, a pixel of known
// colour, golden images of the campus views, and what they mean (where the
// UAV is, and when a wall hides it).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/core.hpp>

#include "engine/recording/trial_renderer.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/view_cameras.h"
#include "engine/scene/scene.h"
#include "tests/engine/render/golden.h"
#include "tests/engine/world/mesh_files.h"

namespace evacsim::engine {
namespace {

// A wall of one colour across x = 5, facing the camera at the origin.
TriangleMesh Wall(const TriangleMesh::Color& color) {
  TriangleMesh m;
  testing::AddBox({5.0f, -20.0f, -20.0f}, {5.2f, 20.0f, 20.0f}, &m);
  m.colors.assign(m.vertices.size(), color);
  return m;
}

TEST(RenderContext, IsMesaCoreProfileAndDrawsAPixelInItsColour) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr) << "the image tests run with DISPLAY unset";
  const OffscreenContext context;
  EXPECT_NE(context.Version().find("Mesa"), std::string::npos) << context.Version();
  EXPECT_NE(context.Version().find("Core Profile"), std::string::npos) << context.Version();
  SceneRenderer renderer(Wall({200, 40, 40}), {});
  Camera camera;  // at the origin, looking along +x at the wall
  Actors nobody;
  nobody.draw_uav = nobody.draw_human = false;
  const cv::Mat image = renderer.Render(camera, nobody, 64, 48, true);
  ASSERT_EQ(image.size(), cv::Size(64, 48));
  // The wall faces -x: the shader's light (0.35, 0.25, 0.9)/|.| gives it
  // 0.45 + 0.55 * 0.35 / 1.0 of its colour.
  const double shade = 0.45 + 0.55 * 0.35 / std::sqrt(0.35 * 0.35 + 0.25 * 0.25 + 0.9 * 0.9);
  const cv::Vec3b pixel = image.at<cv::Vec3b>(24, 32);  // BGR
  EXPECT_NEAR(pixel[2], 200 * shade, 2.0);
  EXPECT_NEAR(pixel[1], 40 * shade, 2.0);
  EXPECT_NEAR(pixel[0], 40 * shade, 2.0);
  // Looking away, the sky's colour.
  camera.target = -camera.target;
  const cv::Vec3b sky = renderer.Render(camera, nobody, 64, 48, true).at<cv::Vec3b>(24, 32);
  EXPECT_EQ(sky, cv::Vec3b(224, 204, 184));
}

TEST(RenderContext, ImagesComeOutTheRightWayUp) {
  const OffscreenContext context;
  // Floor below the camera's eye, nothing above: the sky is at the top.
  TriangleMesh floor;
  testing::AddBox({-50, -50, -0.1f}, {50, 50, 0}, &floor);
  floor.colors.assign(floor.vertices.size(), {30, 160, 30});
  SceneRenderer renderer(floor, {});
  Camera camera;
  camera.eye = {0, 0, 1.6};
  camera.target = {10, 0, 1.6};
  Actors nobody;
  nobody.draw_uav = nobody.draw_human = false;
  const cv::Mat image = renderer.Render(camera, nobody, 64, 48, true);
  EXPECT_EQ(image.at<cv::Vec3b>(2, 32), cv::Vec3b(224, 204, 184));                // sky at the top
  EXPECT_GT(image.at<cv::Vec3b>(45, 32)[1], 2 * image.at<cv::Vec3b>(45, 32)[2]);  // green below
}

// The campus at a fixed moment: the person in corridor S facing east, the
// UAV 4 m ahead at its height. Built once (about 3 s).
class RenderCampus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new WorldModel;
    scene_ = new Scene(LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/campus.yaml", model_));
    RenderSettings small = scene_->render;  // the composite's golden at 320 x 240
    small.width = 320;
    small.height = 240;
    renderer_ = new TrialRenderer(*model_, small);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete scene_;
    delete model_;
  }
  static Actors At(const Eigen::Vector2d& person, double yaw, const Eigen::Vector2d& uav) {
    Actors a;
    a.human_feet << person, model_->world->FloorHeight(person);
    a.human_yaw = yaw;
    a.uav << uav, model_->world->UavHeight();
    a.uav_yaw = yaw;
    return a;
  }
  static WorldModel* model_;
  static Scene* scene_;
  static TrialRenderer* renderer_;
};
WorldModel* RenderCampus::model_ = nullptr;
Scene* RenderCampus::scene_ = nullptr;
TrialRenderer* RenderCampus::renderer_ = nullptr;

TEST_F(RenderCampus, EveryViewMatchesItsGoldenImage) {
  const Actors a = At({20.0, 2.15}, 0.0, {24.0, 2.15});
  for (View v : {View::kFpv, View::kChase, View::kSide, View::kTop}) {
    EXPECT_TRUE(testing::MatchesGolden(renderer_->RenderView(v, a, 160, 120), ToString(v)));
  }
  FrameView composite;
  composite.composite = true;
  EXPECT_TRUE(testing::MatchesGolden(renderer_->Render(composite, a, 12.5), "composite"));
}

// The UAV's pixels, by the hues of its marker (orange body, cyan and
// magenta rotors), which nothing in the campus has: its desks are brown
// (red over green 1.4), its bins dark green.
bool UavHue(const cv::Vec3b& bgr) {
  const double b = bgr[0] + 1.0, g = bgr[1] + 1.0, r = bgr[2] + 1.0;
  const bool orange = r > 60 && r > 2.0 * g && r > 4.0 * b;
  const bool magenta = r > 60 && b > 40 && r > 2.5 * g && b > 1.6 * g;
  const bool cyan = b > 60 && g > 60 && g > 2.5 * r && b > 2.5 * r;
  return orange || magenta || cyan;
}

int MarkerPixels(const cv::Mat& image, Eigen::Vector2d* centre) {
  int n = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (UavHue(image.at<cv::Vec3b>(y, x))) {
        ++n;
        sum += Eigen::Vector2d(x + 0.5, y + 0.5);
      }
    }
  }
  if (centre && n > 0) *centre = sum / n;
  return n;
}

TEST_F(RenderCampus, NothingButTheUavHasItsHues) {
  Actors away = At({20.0, 2.15}, 0.0, {24.0, 2.15});
  away.draw_uav = false;
  for (View v : {View::kFpv, View::kChase, View::kSide, View::kTop}) {
    EXPECT_EQ(MarkerPixels(renderer_->RenderView(v, away, 320, 240), nullptr), 0) << ToString(v);
  }
}

TEST_F(RenderCampus, TheUavAppearsAtThePixelItsPoseProjectsTo) {
  for (const Eigen::Vector2d& offset :
       {Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(4.5, 0.7), Eigen::Vector2d(6.0, -0.5)}) {
    SCOPED_TRACE(offset.transpose());
    const Actors a = At({20.0, 2.15}, 0.0, Eigen::Vector2d(20.0, 2.15) + offset);
    ASSERT_TRUE(model_->world->LineOfSight(a.human_feet.head<2>(), a.uav.head<2>()));
    const cv::Mat image = renderer_->RenderView(View::kFpv, a, 320, 240);
    Eigen::Vector2d seen;
    ASSERT_GE(MarkerPixels(image, &seen), 3);
    const Camera camera = ViewCameraFor(View::kFpv, scene_->render, a);
    const Eigen::Vector3d centre = *camera.Project(a.uav, 320, 240);
    // Within a sixth of the UAV's apparent span (its rotors sit above its
    // centre, so the coloured pixels do too), and at least 3 px.
    const Eigen::Vector3d tip = *camera.Project(a.uav + Eigen::Vector3d(0, 0.25, 0), 320, 240);
    const double tolerance = std::max(3.0, std::abs(tip.x() - centre.x()) / 3.0);
    EXPECT_NEAR(seen.x(), centre.x(), tolerance);
    EXPECT_NEAR(seen.y(), centre.y(), tolerance);
  }
}

TEST_F(RenderCampus, AWallHidesTheUavWhenBulletsRaySaysItIsHidden) {
  // The person in corridor S looks north at the room block; the UAV is in
  // the corridor beyond it (M1), behind the rooms.
  const Actors hidden = At({30.0, 2.15}, M_PI / 2, {30.0, 13.5});
  ASSERT_FALSE(model_->world->LineOfSight({30.0, 2.15}, {30.0, 13.5}));
  EXPECT_EQ(MarkerPixels(renderer_->RenderView(View::kFpv, hidden, 320, 240), nullptr), 0);
  // Brought into the corridor, it is seen.
  const Actors seen = At({30.0, 2.15}, 0.0, {34.0, 2.15});
  ASSERT_TRUE(model_->world->LineOfSight({30.0, 2.15}, {34.0, 2.15}));
  EXPECT_GT(MarkerPixels(renderer_->RenderView(View::kFpv, seen, 320, 240), nullptr), 4);
}

}  // namespace
}  // namespace evacsim::engine
