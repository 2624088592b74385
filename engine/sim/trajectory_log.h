// trajectory.csv (DESIGN.md "Formats"): one row per control period.
#pragma once

#include <string>
#include <vector>

#include "engine/sim/trial.h"

namespace evacsim::engine {

// The header row, without the newline.
extern const char* const kTrajectoryCsvHeader;
// The columns a tracked trial adds at the end (TrialConfig::tracking).
extern const char* const kTrackedCsvColumns;

// A header row, then one row per step: t, human_x, human_y, human_z,
// human_yaw, uav_x, uav_y, uav_z, uav_theta, uav_v, uav_omega, visible, goal_index, solve_status,
// solve_ms, iterations. The poses are those at the end of the step, so t is
// step.t + dt: the last row's t is the trial's tmt_s. The heights are the
// floor under the person and the UAV's flight height (0 in a 2D world). visible is 1 when the
// human saw the UAV in the step, goal_index is the route leg, solve_status is
// guidance::ToString of the step's solve. When the steps were tracked
// (TrialStep::tracked), each row ends with kTrackedCsvColumns: the person's
// and the UAV's positions as the pose source gave them at the row's t;
// untracked steps have no such columns.
std::string FormatTrajectoryCsv(const std::vector<TrialStep>& steps, double dt_s);

}  // namespace evacsim::engine
