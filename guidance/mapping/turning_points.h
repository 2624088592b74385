// Turning points of the free space (paper Eq. 5): where the way bends or
// branches, classified by the ways on from there: quarter (one), T (two),
// cross (three) or other (more).
//
// They are read off the skeleton (medial axis) of the free space, thinned
// from the grid: a skeleton junction with d branches offers d - 1 ways on,
// and a sharp bend of a branch is a quarter turn. Spurs shorter than the
// local corridor width (thinning noise at corners and wall bumps) are pruned
// first, and junctions closer than the corridor width are merged, so that a
// wide crossing is one cross and not two T-turns.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::guidance {

enum class TurnType { kQuarter, kT, kCross, kOther };
const char* ToString(TurnType type);  // "quarter", "T", "cross", "other"

struct TurningPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  TurnType type = TurnType::kQuarter;
  int ways_on = 1;
};

struct TurnParams {
  double min_spur_m = 1.0;     // shorter dead-end branches are pruned
  double min_bend_deg = 50.0;  // a branch bending more is a quarter turn
  double simplify_m = 0.4;     // Douglas-Peucker tolerance for bends
};

// `blocked` marks the cells the UAV centre may not enter; `clearance_cells`
// is the distance (cells) from each cell centre to the nearest blocked one.
std::vector<TurningPoint> FindTurningPoints(const OccupancyGrid& grid,
                                            const std::vector<bool>& blocked,
                                            const std::vector<double>& clearance_cells,
                                            const TurnParams& params);

// The paper's P_context weight of a turn type, from p = [quarter, T, cross, other].
double ContextWeight(TurnType type, const double (&p)[4]);

// The paper's weights (Sec. IV-B), and the radius R within which the guide
// sums them, which the paper does not give: about a corridor width plus the
// viewpoint distance, near enough for the turn to hide the UAV (README).
inline constexpr double kContextWeights[4] = {0.05, 0.10, 0.15, 0.20};
inline constexpr double kContextRadiusM = 3.0;

}  // namespace evacsim::guidance
