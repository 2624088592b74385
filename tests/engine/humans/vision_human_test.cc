#include "engine/humans/vision_human.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/world/ellipse_world.h"

namespace evacsim::engine {
namespace {

const EllipseWorld kOpen({guidance::EllipseFromAxes({0, 0}, 100.0, 100.0, 0.0)});

// A sight that reports what the test scripts, and counts the looks: the
// policy's own logic is checked here, the rendered sight in
// tests/engine/recording.
class ScriptedSight : public UavSight {
 public:
  UavPercept Look(const Pose2& /*self*/, const Pose2& /*uav*/) override {
    ++looks;
    return next;
  }
  UavPercept next;
  int looks = 0;
};

UavPercept SeenAt(double bearing_deg, double range_m) {
  return UavPercept{true, DegToRad(bearing_deg), range_m};
}

TEST(VisionHuman, TurnsTowardTheSeenUavAndWalksUntilTheStopDistance) {
  ScriptedSight sight;
  VisionHuman human(VisionHumanParams{}, Pose2{}, kOpen, sight);
  sight.next = SeenAt(90.0, 3.0);  // to the left, 3 m away
  human.Step(Pose2{}, 0.1);
  EXPECT_TRUE(human.saw_agent());
  EXPECT_NEAR(human.pose().yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(human.pose().position.y(), 0.1, 1e-12);  // 1 m/s for 0.1 s, along the new heading
  EXPECT_NEAR(human.pose().position.x(), 0.0, 1e-12);
  // Straight ahead now, and nearer by what was walked: it stops 1 m short.
  for (int i = 0; i < 40; ++i) {
    sight.next = SeenAt(0.0, 3.0 - human.pose().position.y());
    human.Step(Pose2{}, 0.1);
  }
  EXPECT_NEAR(human.pose().position.y(), 2.0, 1e-9);
}

TEST(VisionHuman, HavingLostTheUavItStandsAndScansTowardWhereItLastSawIt) {
  ScriptedSight sight;
  VisionHuman human(VisionHumanParams{}, Pose2{}, kOpen, sight);
  sight.next = SeenAt(-20.0, 5.0);  // to the right
  human.Step(Pose2{}, 0.1);
  const Pose2 after_seeing = human.pose();
  sight.next = UavPercept{};  // gone
  human.Step(Pose2{}, 0.1);
  EXPECT_FALSE(human.saw_agent());
  EXPECT_EQ(human.pose().position, after_seeing.position);  // stands
  EXPECT_NEAR(human.pose().yaw, after_seeing.yaw - VisionHumanParams{}.scan_rate_rps * 0.1, 1e-12);
}

TEST(VisionHuman, LooksTenTimesASecondWhateverTheStep) {
  ScriptedSight sight;
  VisionHuman human(VisionHumanParams{}, Pose2{}, kOpen, sight);
  sight.next = SeenAt(0.0, 10.0);
  for (int i = 0; i < 20; ++i) human.Step(Pose2{}, 0.05);  // 1 s
  EXPECT_EQ(sight.looks, 10);
  // Between looks it walks on the last one.
  EXPECT_NEAR(human.pose().position.x(), 1.0, 1e-9);
}

TEST(VisionHuman, ABadParameterIsRefusedByName) {
  ScriptedSight sight;
  VisionHumanParams params;
  params.perception_hz = 0.0;
  EXPECT_THROW(
      {
        try {
          VisionHuman(params, Pose2{}, kOpen, sight);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("human.perception_rate"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
