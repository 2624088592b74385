// Scripted deadlocks in a 1.2 m door (DESIGN.md, "Breaking a deadlock"): the
// person faces the UAV from within their stop distance, the pair stands, and
// the guide gets them through, in a real map_server map with the structured
// solver, as a sweep runs them.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>

#include "engine/maps/map_server.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"
#include "guidance/mapping/occupancy_grid.h"
#include "tests/grid_boxes.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using guidance::OccupancyGrid;
using testing::TempDir;

// Two rooms, 6 x 5 m and 5 x 5 m, joined by a door 1.2 m wide in a 0.3 m
// wall at x = 6.0-6.3 (y 1.9-3.1). The exit is in the east room.
void WriteDoorMap(const std::string& yaml) {
  OccupancyGrid g(126, 56, 0.1, Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied);
  const auto fill = [&](double x0, double y0, double x1, double y1, std::uint8_t v) {
    evacsim::testing::FillBox(g, x0, y0, x1, y1, v);
  };
  fill(0.3, 0.3, 12.3, 5.3, OccupancyGrid::kFree);
  fill(6.0, 0.3, 6.3, 1.9, OccupancyGrid::kOccupied);
  fill(6.0, 3.1, 6.3, 5.3, OccupancyGrid::kOccupied);
  WritePgmMap(g, yaml);
}

// person and uav: "x, y, yaw".
TrialResult RunDoor(const std::string& person, const std::string& uav, bool break_deadlocks) {
  TempDir dir;
  WriteDoorMap((dir / "door.yaml").string());
  const std::string scene = "world: {map: door.yaml}\ngoal: [11.0, 2.5]\nstart:\n  human: [" +
                            person + "]\n  uav: [" + uav +
                            "]\nguidance: {solver: structured}\n"
                            "sim: {max_time: 180.0, stall_time: 60.0}\n";
  TrialSetup setup = MakeTrialSetup(LoadScene(dir.Write("door_scene.yaml", scene)));
  setup.config.break_deadlocks = break_deadlocks;
  return RunSetupTrial(setup, nullptr);
}

void ExpectThrough(const TrialResult& r, const std::string& what) {
  EXPECT_TRUE(r.reached) << what << ": tmt " << r.tmt_s << ", stalled " << r.stalled;
  EXPECT_FALSE(r.stalled) << what;
  EXPECT_EQ(r.collisions, 0) << what;
  EXPECT_GE(r.deadlock_breaks, 1) << what << ": no deadlock was broken";
  ASSERT_FALSE(r.steps.empty());
  // Through the door: the person ends at the exit, east of the wall.
  EXPECT_GT(r.steps.back().human.position.x(), 6.3) << what;
}

// Two starts of the pair 1 m apart, the person facing the UAV, in which the
// paper's guide and the person stand for good (the last test): the UAV in
// the door with the person in the east room beyond it, facing back (the UAV
// must pass the person to lead on), and the UAV at the door's south post with
// the person in the west room before it.
const std::pair<std::string, std::string> kInTheDoor = {"7.15, 2.5, 3.141593",
                                                        "6.15, 2.5, 3.141593"};
const std::pair<std::string, std::string> kAtThePost = {"4.6, 2.099993, 7e-6", "5.6, 2.1, 7e-6"};

TEST(DoorDeadlock, TheUavInTheDoorBehindThePersonPassesThemAndLeadsThemToTheExit) {
  ExpectThrough(RunDoor(kInTheDoor.first, kInTheDoor.second, true), "in the door");
}

TEST(DoorDeadlock, TheUavAtTheDoorPostAheadOfThePersonLeadsThemThrough) {
  ExpectThrough(RunDoor(kAtThePost.first, kAtThePost.second, true), "at the post");
}

TEST(DoorDeadlock, WithoutBreakingThemThePaperGuideAndThePersonStandInTheDoor) {
  for (const auto& [person, uav] : {kInTheDoor, kAtThePost}) {
    const TrialResult r = RunDoor(person, uav, false);
    EXPECT_TRUE(r.stalled) << person << " / " << uav << ": reached " << r.reached;
  }
}

}  // namespace
}  // namespace evacsim::engine
