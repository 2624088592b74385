// Reading the two paths of a run: a run folder's trajectory.csv, an outside
// log with its own columns, and every bad input as a one-line error.
#include "engine/analysis/run_paths.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "engine/common/read_file.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using evacsim::testing::TempDir;
using evacsim::testing::WriteText;
using ::testing::HasSubstr;

std::string ErrorOf(const std::filesystem::path& path) {
  try {
    ReadRunPaths(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RunPaths, AnOutsideLogIsReadByItsColumnNamesInAnyOrder) {
  const TempDir dir;
  const auto file = dir.path() / "lps.csv";
  WriteText(file,
            "robot_y, t, human_x, robot_x, battery, human_y, human_yaw\n"
            "5, 0.0, 1, 4, 3.9, 2, 0.1\n"
            "5.5, 0.1, 1.1, 4.2, 3.9, 2.2, 0.1\n");
  const RunPaths run = ReadRunPaths(file);
  ASSERT_EQ(run.t.size(), 2u);
  EXPECT_EQ(run.t[1], 0.1);
  EXPECT_EQ(run.human[1], (PathPoint{1.1, 2.2}));
  EXPECT_EQ(run.robot[1], (PathPoint{4.2, 5.5}));
  EXPECT_EQ(run.source, file.string());
}

TEST(RunPaths, ARunFoldersRobotIsItsUav) {
  const TempDir dir;
  WriteText(dir.path() / "trajectory.csv",
            "t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z\n"
            "0.1,1,2,0,0,3,4,2\n"
            "0.2,1.5,2,0,0,3.5,4,2\n"
            "0.3,2,2,0,0,4,4,2\n");
  const RunPaths run = ReadRunPaths(dir.path());
  ASSERT_EQ(run.t.size(), 3u);
  EXPECT_EQ(run.robot[2], (PathPoint{4.0, 4.0}));
  EXPECT_EQ(run.human[0], (PathPoint{1.0, 2.0}));
}

// A run with a pose source (a scene with `tracking:`) is analysed on what the
// source gave, as the paper's LPS logs were; without those columns, on the
// true poses.
TEST(RunPaths, ATrackedRunFolderIsReadFromItsTrackedColumns) {
  const TempDir dir;
  WriteText(dir.path() / "trajectory.csv",
            "t,human_x,human_y,uav_x,uav_y,iterations,tracked_human_x,tracked_human_y,"
            "tracked_uav_x,tracked_uav_y\n"
            "0.1,1,2,3,4,8,1.05,1.95,3.1,4.0\n"
            "0.2,1.5,2,3.5,4,7,1.45,2.08,3.44,3.91\n");
  const RunPaths run = ReadRunPaths(dir.path());
  ASSERT_EQ(run.t.size(), 2u);
  EXPECT_EQ(run.t[1], 0.2);
  EXPECT_EQ(run.human[0], (PathPoint{1.05, 1.95}));
  EXPECT_EQ(run.human[1], (PathPoint{1.45, 2.08}));
  EXPECT_EQ(run.robot[0], (PathPoint{3.1, 4.0}));
  EXPECT_EQ(run.robot[1], (PathPoint{3.44, 3.91}));
  // A tracked log that lacks one of the four is an error, not the truth.
  WriteText(dir.path() / "trajectory.csv",
            "t,human_x,human_y,uav_x,uav_y,tracked_human_x,tracked_human_y,tracked_uav_x\n"
            "0.1,1,2,3,4,1,2,3\n0.2,1,2,3,4,1,2,3\n");
  EXPECT_THAT(ErrorOf(dir.path()), HasSubstr("no column tracked_uav_y"));
}

TEST(RunPaths, BadInputIsOneLineNamingTheFile) {
  const TempDir dir;
  const auto file = dir.path() / "log.csv";
  const auto expect = [&](const std::string& text, const std::string& problem) {
    WriteText(file, text);
    const std::string error = ErrorOf(file);
    EXPECT_THAT(error, HasSubstr(file.string() + ": ")) << text;
    EXPECT_THAT(error, HasSubstr(problem)) << text;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  };
  expect("t,human_x,human_y,robot_x\n0,1,2,3\n1,1,2,3\n", "no column robot_y");
  expect("t,human_x,human_y,robot_x,robot_y\n0,1,2,3,4\n", "fewer than 2 rows");
  expect("t,human_x,human_y,robot_x,robot_y\n", "fewer than 2 rows");
  expect("", "empty");
  expect("t,human_x,human_y,robot_x,robot_y\n0,1,2,3,4\n1,nan,2,3,4\n",
         "line 3: not a finite number ('nan')");
  expect("t,human_x,human_y,robot_x,robot_y\n0,1,2,3,4\n1,1,2,3x,4\n", "line 3");
  expect("t,human_x,human_y,robot_x,robot_y\n0,1,2,3,4\n1,1,2\n", "line 3: too few columns");
  expect("t,human_x,human_y,robot_x,robot_y\n0,1,2,3,4\n0,1,2,3,4\n", "t does not increase");
  EXPECT_THAT(ErrorOf(dir.path() / "missing.csv"), HasSubstr("missing.csv: cannot read"));
  const auto empty_run = dir.path() / "run";
  std::filesystem::create_directories(empty_run);
  EXPECT_THAT(ErrorOf(empty_run), HasSubstr("a run folder without trajectory.csv"));
}

}  // namespace
}  // namespace evacsim::engine
