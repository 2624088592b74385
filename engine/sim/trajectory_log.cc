#include "engine/sim/trajectory_log.h"

#include <algorithm>
#include <cstdio>

namespace evacsim::engine {

const char* const kTrajectoryCsvHeader =
    "t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z,uav_theta,uav_v,uav_omega,visible,"
    "goal_index,"
    "solve_status,solve_ms,iterations";

const char* const kTrackedCsvColumns =
    "tracked_human_x,tracked_human_y,tracked_uav_x,tracked_uav_y";

namespace {

// The tracked columns of one row, each after a comma; empty cells for a step
// without them.
std::string TrackedCells(const TrialStep& s) {
  if (!s.tracked) return ",,,,";
  char cells[128];
  const int n =
      std::snprintf(cells, sizeof cells, ",%.4f,%.4f,%.4f,%.4f", s.tracked->human.position.x(),
                    s.tracked->human.position.y(), s.tracked->uav.x(), s.tracked->uav.y());
  return std::string(cells,
                     std::min<size_t>(static_cast<size_t>(std::max(n, 0)), sizeof cells - 1));
}

}  // namespace

std::string FormatTrajectoryCsv(const std::vector<TrialStep>& steps, double dt_s) {
  // A trial tracks every step or none, so its first step says which.
  const bool tracked = !steps.empty() && steps.front().tracked.has_value();
  std::string out = kTrajectoryCsvHeader;
  if (tracked) out = out + ',' + kTrackedCsvColumns;
  out += '\n';
  out.reserve(out.size() + steps.size() * (tracked ? 160 : 128));
  char row[512];
  for (const TrialStep& s : steps) {
    const int n = std::snprintf(
        row, sizeof row, "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%s,%.3f,%d",
        s.t + dt_s, s.human.position.x(), s.human.position.y(), s.human_z, s.human.yaw, s.uav[0],
        s.uav[1], s.uav_z, s.uav[2], s.uav[3], s.uav[4], s.visible ? 1 : 0, s.leg,
        guidance::ToString(s.status), s.solve_ms, s.iterations);
    if (n > 0) out.append(row, std::min<size_t>(static_cast<size_t>(n), sizeof row - 1));
    if (tracked) out += TrackedCells(s);
    out += '\n';
  }
  return out;
}

}  // namespace evacsim::engine
