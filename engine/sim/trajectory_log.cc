#include "engine/sim/trajectory_log.h"

#include <algorithm>
#include <cstdio>

namespace evacsim::engine {

const char* const kTrajectoryCsvHeader =
    "t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z,uav_theta,uav_v,uav_omega,visible,"
    "goal_index,"
    "solve_status,solve_ms,iterations";

std::string FormatTrajectoryCsv(const std::vector<TrialStep>& steps, double dt_s) {
  std::string out = kTrajectoryCsvHeader;
  out += '\n';
  out.reserve(out.size() + steps.size() * 128);
  char row[512];
  for (const TrialStep& s : steps) {
    const int n = std::snprintf(
        row, sizeof row,
        "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%s,%.3f,%d\n", s.t + dt_s,
        s.human.position.x(), s.human.position.y(), s.human_z, s.human.yaw, s.uav[0], s.uav[1],
        s.uav_z, s.uav[2], s.uav[3], s.uav[4], s.visible ? 1 : 0, s.leg,
        guidance::ToString(s.status), s.solve_ms, s.iterations);
    if (n > 0) out.append(row, std::min<size_t>(static_cast<size_t>(n), sizeof row - 1));
  }
  return out;
}

}  // namespace evacsim::engine
