#include "engine/sim/trajectory_log.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace evacsim::engine {
namespace {

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

TEST(TrajectoryCsv, HeaderThenOneRowPerStepAtTheEndOfTheStep) {
  std::vector<TrialStep> steps(2);
  steps[1].t = 0.1;
  steps[1].human.position = {1.25, -2.5};
  steps[1].human.yaw = 0.5;
  steps[1].uav << 3.0, 4.0, -1.0, 1.5, 0.25;
  steps[1].human_z = 0.03;
  steps[1].uav_z = 1.8;
  steps[1].visible = true;
  steps[1].leg = 2;
  steps[1].status = guidance::SolveStatus::kMaxIterations;
  steps[1].solve_ms = 12.5;
  steps[1].iterations = 150;
  const std::vector<std::string> lines = Split(FormatTrajectoryCsv(steps, 0.1), '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z,uav_theta,uav_v,uav_omega,"
            "visible,goal_index,solve_status,solve_ms,iterations");
  const std::vector<std::string> row = Split(lines[2], ',');
  ASSERT_EQ(row.size(), 16u);
  EXPECT_EQ(row[0], "0.200");  // the poses are those after the step
  EXPECT_EQ(std::stod(row[1]), 1.25);
  EXPECT_EQ(std::stod(row[2]), -2.5);
  EXPECT_EQ(std::stod(row[3]), 0.03);
  EXPECT_EQ(std::stod(row[4]), 0.5);
  EXPECT_EQ(std::stod(row[5]), 3.0);
  EXPECT_EQ(std::stod(row[6]), 4.0);
  EXPECT_EQ(std::stod(row[7]), 1.8);
  EXPECT_EQ(std::stod(row[8]), -1.0);
  EXPECT_EQ(std::stod(row[9]), 1.5);
  EXPECT_EQ(std::stod(row[10]), 0.25);
  EXPECT_EQ(row[11], "1");
  EXPECT_EQ(row[12], "2");
  EXPECT_EQ(row[13], "max_iterations");
  EXPECT_EQ(std::stod(row[14]), 12.5);
  EXPECT_EQ(row[15], "150");
  EXPECT_EQ(Split(lines[1], ',')[11], "0");
}

// A tracked trial's rows end with the pose source's positions; the columns
// before them are the untracked file's.
TEST(TrajectoryCsv, TrackedStepsAddTheTrackedPositionsAtTheEnd) {
  std::vector<TrialStep> steps(2);
  steps[1].t = 0.1;
  steps[1].human.position = {1.25, -2.5};
  steps[1].uav << 3.0, 4.0, -1.0, 1.5, 0.25;
  const std::string untracked = FormatTrajectoryCsv(steps, 0.1);
  for (TrialStep& s : steps) s.tracked = TrackedPoses{};
  steps[1].tracked->human.position = {1.3125, -2.4375};
  steps[1].tracked->uav = {2.9375, 4.0625};
  const std::vector<std::string> lines = Split(FormatTrajectoryCsv(steps, 0.1), '\n');
  const std::vector<std::string> before = Split(untracked, '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], before[0] + ",tracked_human_x,tracked_human_y,tracked_uav_x,tracked_uav_y");
  EXPECT_EQ(lines[0], std::string(kTrajectoryCsvHeader) + "," + kTrackedCsvColumns);
  EXPECT_EQ(lines[2], before[2] + ",1.3125,-2.4375,2.9375,4.0625");
  EXPECT_EQ(lines[1], before[1] + ",0.0000,0.0000,0.0000,0.0000");
  EXPECT_EQ(before[0], kTrajectoryCsvHeader);  // untracked: no such columns
}

}  // namespace
}  // namespace evacsim::engine
