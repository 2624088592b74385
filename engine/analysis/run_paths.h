// The human's and the robot's paths of one run, read for `evacsim analyze`:
// a run folder's trajectory.csv (its tracked positions when it has them), or
// a trajectory log from outside (for example a Crazyflie LPS log) with the
// header columns t, human_x, human_y, robot_x, robot_y (and optional
// human_yaw, robot_yaw, which are not used), in seconds and metres, in any
// order and with any other columns beside.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace evacsim::engine {

using PathPoint = std::array<double, 2>;

struct RunPaths {
  std::string source;     // the file read
  std::vector<double> t;  // s, strictly increasing
  std::vector<PathPoint> human, robot;
};

// A folder is read as FOLDER/trajectory.csv, whose robot is the uav_x and
// uav_y columns. When it has tracked_human_x (a run with a pose source,
// engine/sim/trajectory_log.h), both paths are the tracked columns instead,
// tracked_human_x, tracked_human_y, tracked_uav_x and tracked_uav_y: what
// the planner saw, as a Crazyflie LPS log records it. Throws FileError,
// "FILE: problem" in one line: no such file, a folder without a trajectory,
// a missing column, a malformed or non-finite number, fewer than 2 rows, or
// times that do not increase.
RunPaths ReadRunPaths(const std::filesystem::path& path);

}  // namespace evacsim::engine
