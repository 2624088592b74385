// The planner's offline knowledge of a building (paper Sec. III-A/B, "Global
// Path Planning"): a grid inflated by the UAV radius, covered by free-space
// ellipses, the route graph over their pairwise intersections with all-pairs
// shortest paths (Floyd-Warshall, once per map), and the turning points.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/free_space_cover.h"
#include "guidance/mapping/occupancy_grid.h"
#include "guidance/mapping/route.h"
#include "guidance/mapping/route_graph.h"
#include "guidance/mapping/turning_points.h"

namespace evacsim::guidance {

struct OfflineMapParams {
  double uav_radius_m = 0.25;  // obstacles are inflated by this first
  CoverParams cover;
  // Overlaps at least this deep (Gilitschenski-Hanebeck K, 0..1) get a node
  // of their own beyond the spanning forest, for shorter routes. Lower is
  // shorter routes and a slower build (Floyd-Warshall is cubic in the nodes):
  // on depot 0.3 gives 2 370 nodes and 2.1 s, 0.5 gives 1 791 and 1.3 s.
  double extra_node_depth = 0.5;
  // An edge costs its length times 1 + narrow_penalty (1 - min(b, wide_m) / wide_m),
  // b the minor semi-axis of the widest ellipse holding it. The NMPC flies
  // inside the leg's ellipse; pure lengths route along walls through slivers
  // (0.1 m wide in a 3 m corridor) where the agent cannot step aside to the
  // person's viewpoint. 0: the paper's plain shortest path.
  double narrow_penalty = 4.0;
  double wide_m = 1.0;
  TurnParams turns;

  void Validate() const;  // throws std::invalid_argument naming the field
};

enum class RouteStatus {
  kOk,
  kStartOutsideMap,
  kStartBlocked,  // in an (inflated) obstacle or unknown space
  kGoalOutsideMap,
  kGoalBlocked,
  kUnreachable,
};
const char* ToString(RouteStatus status);

struct RouteQuery {
  RouteStatus status = RouteStatus::kUnreachable;
  std::string message;  // one line, empty when kOk
  Route route;          // legs: ellipse i and waypoint i (the sequential goals)
  double length_m = 0.0;
};

class OfflineMap {
 public:
  // Throws std::invalid_argument for bad parameters or a map with no free
  // cell left after inflation.
  OfflineMap(const OccupancyGrid& grid, const OfflineMapParams& params);

  const OccupancyGrid& grid() const { return grid_; }
  // The cells the UAV centre may not enter: inflated obstacles and unknown.
  bool Blocked(int x, int y) const { return blocked_[size_t(y) * grid_.width + x]; }
  bool BlockedAt(const Eigen::Vector2d& p) const;
  const std::vector<bool>& blocked() const { return blocked_; }
  // Distance (m) from each cell centre to the nearest blocked cell centre.
  double Clearance(int x, int y) const {
    return clearance_[size_t(y) * grid_.width + x] * grid_.resolution;
  }

  const std::vector<Ellipse>& ellipses() const { return ellipses_; }
  const std::vector<RouteNode>& nodes() const { return graph_.nodes(); }
  const std::vector<RouteEdge>& edges() const { return graph_.edges(); }
  const std::vector<TurningPoint>& turns() const { return turns_; }
  // Fraction of free cells with clearance >= the UAV radius (that is, free
  // after inflation) whose centre is inside some ellipse.
  double coverage() const { return coverage_; }
  // Connected components of the ellipse overlap graph.
  int components() const { return components_; }
  int ComponentOf(int ellipse) const { return component_[ellipse]; }
  // The first ellipse holding the cell's centre, or -1.
  int OwnerOf(int x, int y) const { return owner_[size_t(y) * grid_.width + x]; }

  // The shortest route over the graph, joined to start and goal through the
  // ellipses that hold them. Never throws; a bad query is in the status.
  RouteQuery Query(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const;

  // Sum of P_context over the turning points within radius of p.
  double ContextSum(const Eigen::Vector2d& p, double radius, const double (&weights)[4]) const;

 private:
  // The steps of the constructor, in order.
  void Inflate();
  void MeasureClearance();
  void LabelFreeRegions();
  void CoverWithEllipses();
  // parent: union-find over the ellipses; pairs: each overlapping pair.
  void FindOverlaps(std::vector<int>* parent, std::vector<RouteNode>* pairs) const;
  void AddOverlaps(int ellipse, std::vector<int>* parent, std::vector<RouteNode>* pairs) const;
  void RepairGaps(std::vector<int>* parent, std::vector<RouteNode>* pairs);
  void LabelComponents(std::vector<int>* parent);

  // The steps of Query.
  int FreeRegionOf(const Eigen::Vector2d& p) const;
  std::vector<int> EndHolders(const Eigen::Vector2d& p) const;  // the ellipses an end joins by
  bool PlanLegs(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                const std::vector<int>& s_holders, const std::vector<int>& g_holders,
                std::vector<int>* leg_ellipse, std::vector<Eigen::Vector2d>* waypoint) const;
  bool JoinThroughOverlap(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                          const std::vector<int>& s_holders, const std::vector<int>& g_holders,
                          double best, std::vector<int>* leg_ellipse,
                          std::vector<Eigen::Vector2d>* waypoint) const;
  std::vector<int> EllipsesHolding(const Eigen::Vector2d& p) const;
  void WidenLegs(const Eigen::Vector2d& start, std::vector<int>* leg_ellipse,
                 std::vector<Eigen::Vector2d>* waypoint) const;
  RouteStatus CheckEnd(const Eigen::Vector2d& p, bool is_start, std::string* message) const;

  OccupancyGrid grid_;
  OfflineMapParams params_;
  std::vector<bool> blocked_;
  std::vector<double> clearance_;  // cells
  std::vector<Ellipse> ellipses_;
  std::vector<double> reach_;  // semi-major axis of each ellipse, for pruning
  std::vector<double> width_;  // semi-minor axis of each ellipse
  std::vector<int> owner_;
  std::vector<int> free_component_;     // per cell: 4-connected free region, -1 if blocked
  std::vector<int> ellipse_component_;  // the free region of each ellipse's centre
  double coverage_ = 0.0;
  RouteGraph graph_;
  std::vector<int> component_;
  int components_ = 0;
  std::vector<TurningPoint> turns_;
};

}  // namespace evacsim::guidance
