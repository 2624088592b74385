// The off-screen renderer on real images: its context, a pixel of known
// colour, golden images of the campus views, and what they mean (where the
// UAV is, and when a wall hides it).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/recording/trial_renderer.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/view_cameras.h"
#include "engine/scene/scene.h"
#include "tests/engine/render/golden.h"
#include "tests/engine/world/mesh_files.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

TEST(RenderSettings, TheSceneSetsEveryCameraFieldAndRefusesACameraWithoutAView) {
  const std::string rooms = std::string(EVACSIM_SOURCE_DIR) + "/scenes/corridor_l.yaml";
  const std::string text = testing::ReadText(rooms);
  const auto with = [&](const std::string& render) {
    return ParseScene(text + "render: " + render + "\n", rooms).render;
  };
  const RenderSettings r = with(
      "{width: 320, height: 200, top: {fov_deg: 40, distance: 1, height: 12, near: 0.2, "
      "far: 90, cut: 3.5}}");
  EXPECT_EQ(r.width, 320);
  EXPECT_EQ(r.height, 200);
  EXPECT_EQ(r.top.fov_deg, 40.0);
  EXPECT_EQ(r.top.distance_m, 1.0);
  EXPECT_EQ(r.top.height_m, 12.0);
  EXPECT_EQ(r.top.near_m, 0.2);
  EXPECT_EQ(r.top.far_m, 90.0);
  EXPECT_EQ(r.top.cut_m, 3.5);
  EXPECT_THROW(with("{chase: {distance: 0}}"), SceneError);  // on the UAV, looking down
  EXPECT_THROW(with("{top: {height: 0}}"), SceneError);
  EXPECT_THROW(with("{width: 641}"), SceneError);
  EXPECT_THROW(with("{fpv: {zoom: 2}}"), SceneError);
}

// A wall of one colour across x = 5, facing the camera at the origin.
TriangleMesh Wall(const TriangleMesh::Color& color) {
  TriangleMesh m;
  testing::AddBox({5.0f, -20.0f, -20.0f}, {5.2f, 20.0f, 20.0f}, &m);
  m.colors.assign(m.vertices.size(), color);
  return m;
}

TEST(RenderContext, IsMesaCoreProfileAndDrawsAPixelInItsColour) {
  ::unsetenv("DISPLAY");  // no display at all: OSMesa never touches X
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

// The top view looks down through the cut ceiling: where the flattened map
// has something, the image shows a wall's light grey top or a desk; where it
// is free,
// the pale beige floor. The camera is the top view's, raised to 250 m and
// narrowed to 4 degrees, so that a wall's top (3 m up) falls on the floor it
// stands on to within 5 cm; each pixel is traced back to that floor.
TEST_F(RenderCampus, TheTopViewShowsTheWallsWhereTheFlattenedMapHasThem) {
  const Actors a = At({30.0, 6.2}, 0.0, {32.5, 6.2});  // off the block's centre line
  const int w = 320, h = 240;
  RenderSettings far = scene_->render;
  far.top.height_m = 250.0;
  far.top.fov_deg = 4.0;
  far.top.far_m = 400.0;
  const Camera camera = ViewCameraFor(View::kTop, far, a);
  const cv::Mat image = renderer_->RenderCamera(camera, a, w, h);
  const Eigen::Matrix4d inverse =
      (camera.Projection(double(w) / h) * camera.View()).cast<double>().inverse();
  const guidance::OccupancyGrid& grid = *model_->grid;
  // Something in the map within 0.15 m of a cell.
  const auto near_obstacle = [&](const Eigen::Vector2i& c) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        if (grid.InBounds(c.x() + dx, c.y() + dy) &&
            grid.at(c.x() + dx, c.y() + dy) == guidance::OccupancyGrid::kOccupied) {
          return true;
        }
      }
    }
    return false;
  };
  // The floor's beige (green about 120, blotches to 150): the walls' tops are lighter (green
  // about 165), the glass blue, the desks brown.
  const auto floor_pixel = [&](int x, int y) {
    const cv::Vec3b bgr = image.at<cv::Vec3b>(y, x);
    const int warmth = bgr[2] - bgr[0];
    return warmth >= 8 && warmth <= 45 && bgr[1] < 155;
  };
  cv::Mat shown(h, w, CV_8U);  // 1 where the pixel shows something other than floor
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) shown.at<uchar>(y, x) = floor_pixel(x, y) ? 0 : 1;
  }
  int things = 0, things_in_map = 0, walls = 0, walls_shown = 0;
  for (int y = 3; y < h - 3; ++y) {
    for (int x = 3; x < w - 3; ++x) {
      // The pixel's ray, from the near plane to the far one, met with the floor.
      const double nx = (x + 0.5) / w * 2 - 1, ny = 1 - (y + 0.5) / h * 2;
      const Eigen::Vector4d near = inverse * Eigen::Vector4d(nx, ny, -1, 1);
      const Eigen::Vector4d far_point = inverse * Eigen::Vector4d(nx, ny, 1, 1);
      const Eigen::Vector3d p0 = near.head<3>() / near.w(),
                            p1 = far_point.head<3>() / far_point.w();
      const double t = (a.human_feet.z() - p0.z()) / (p1.z() - p0.z());
      const Eigen::Vector2d ground = (p0 + t * (p1 - p0)).head<2>();
      if ((ground - a.human_feet.head<2>()).norm() < 0.6 ||
          (ground - a.uav.head<2>()).norm() < 0.6) {
        continue;  // the actors are not in the map
      }
      const Eigen::Vector2i cell = grid.CellOf(ground);
      if (!grid.InBounds(cell.x(), cell.y())) continue;
      if (shown.at<uchar>(y, x)) ++things, things_in_map += near_obstacle(cell) ? 1 : 0;
      if (grid.at(cell.x(), cell.y()) == guidance::OccupancyGrid::kOccupied) {
        ++walls;
        walls_shown += cv::countNonZero(shown(cv::Rect(x - 3, y - 3, 7, 7))) > 0 ? 1 : 0;
      }
    }
  }
  ASSERT_GT(things, 500);
  ASSERT_GT(walls, 500);
  EXPECT_GT(double(things_in_map) / things, 0.9) << things_in_map << " of " << things;
  // And every obstacle of the map shows a wall, glass or desk within 3 px
  // (16 cm: the map's obstacles are grown by its conservative fill).
  EXPECT_GT(double(walls_shown) / walls, 0.9) << walls_shown << " of " << walls;
}

}  // namespace
}  // namespace evacsim::engine
