// The vision person in the campus, seeing through rendered images only.
#include "engine/recording/rendered_sight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/humans/vision_human.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"

namespace evacsim::engine {
namespace {

// The campus at zero messiness (scenes/campus.yaml), its renderer and the
// person's sight. Built once (about 3 s).
class RenderSight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new WorldModel;
    scene_ = new Scene(LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/campus.yaml", model_));
    renderer_ = new TrialRenderer(*model_, scene_->render);
    sight_ = new RenderedSight(*renderer_, *model_->world);
  }
  static void TearDownTestSuite() {
    delete sight_;
    delete renderer_;
    delete scene_;
    delete model_;
  }
  static const World& world() { return *model_->world; }
  static WorldModel* model_;
  static Scene* scene_;
  static TrialRenderer* renderer_;
  static RenderedSight* sight_;
};
WorldModel* RenderSight::model_ = nullptr;
Scene* RenderSight::scene_ = nullptr;
TrialRenderer* RenderSight::renderer_ = nullptr;
RenderedSight* RenderSight::sight_ = nullptr;

TEST_F(RenderSight, ALookFindsTheUavAtItsBearingAndRange) {
  const Pose2 person{{20.0, 2.15}, 0.2};
  const Pose2 uav{{24.0, 2.15}, 0.0};  // 4 m east: 0.2 rad to the right of the gaze
  const UavPercept p = sight_->Look(person, uav);
  ASSERT_TRUE(p.seen);
  EXPECT_NEAR(p.bearing_rad, -0.2, DegToRad(2.0));
  EXPECT_NEAR(p.range_m, 4.0, 1.0);
  EXPECT_EQ(sight_->last_image().cols, scene_->render.perception_width);
  EXPECT_FALSE(sight_->Look(Pose2{{20.0, 2.15}, M_PI}, uav).seen);  // facing away
}

TEST_F(RenderSight, TheVisionPersonWithTheUavInViewWalksTowardIt) {
  const Pose2 uav{{24.0, 2.15}, 0.0};
  VisionHuman person(VisionHumanParams{}, Pose2{{20.0, 2.15}, 0.3}, world(), *sight_);
  for (int i = 0; i < 10; ++i) person.Step(uav, 0.1);
  EXPECT_TRUE(person.saw_agent());
  EXPECT_GT(person.pose().position.x(), 20.8);  // about 1 m in 1 s
  const Eigen::Vector2d to_uav = uav.position - person.pose().position;
  EXPECT_NEAR(WrapAngle(Heading(to_uav) - person.pose().yaw), 0.0, DegToRad(3.0));
}

TEST_F(RenderSight, WithTheUavBehindAWallThePersonStandsAndScans) {
  const Pose2 start{{20.0, 2.15}, M_PI / 2};  // facing north, into the rooms' wall
  const Pose2 uav{{20.0, 6.0}, 0.0};          // in the room beyond it, 3.85 m away
  ASSERT_FALSE(world().LineOfSight(start.position, uav.position));
  VisionHuman person(VisionHumanParams{}, start, world(), *sight_);
  for (int i = 0; i < 10; ++i) {
    person.Step(uav, 0.1);
    EXPECT_FALSE(person.saw_agent()) << "step " << i;
  }
  EXPECT_EQ(person.pose().position, start.position);
  EXPECT_NEAR(std::abs(WrapAngle(person.pose().yaw - start.yaw)),
              10 * 0.1 * VisionHumanParams{}.scan_rate_rps, 1e-9);
}

TEST_F(RenderSight, AClosedLoopCampusRunWithTheVisionPersonReachesTheExit) {
  ASSERT_EQ(scene_->human.model, HumanModel::kVision);
  ASSERT_EQ(scene_->messiness, Messiness::kZero);
  const TrialSetup setup = MakeTrialSetup(*scene_, *model_);
  const TrialResult result = RunSetupTrial(setup, sight_);
  EXPECT_TRUE(result.reached) << "ended at (" << result.steps.back().human.position.transpose()
                              << ") after " << result.tmt_s << " s";
  EXPECT_EQ(result.collisions, 0);
  EXPECT_GT(result.attention_rate, 0.8);  // the share of looks that found the UAV
}

}  // namespace
}  // namespace evacsim::engine
