// The route graph over a union of ellipses (paper Sec. III-B; DESIGN.md,
// "The offline map"): nodes at points inside pairwise intersections of the
// ellipses, edges between nodes that share an ellipse, and the all-pairs
// shortest path costs (Floyd-Warshall, once per map). A query joins its start
// and goal to the graph through the ellipses that hold them.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

#include "guidance/mapping/ellipse.h"

namespace evacsim::guidance {

// A route-graph node: a point inside both ellipses of an overlapping pair.
struct RouteNode {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  int ellipse_a = -1, ellipse_b = -1;  // the pair behind it
  double depth = 0.0;                  // 1 - its level in both (Gilitschenski-Hanebeck)
};

struct RouteEdge {
  int from = -1, to = -1;
  int ellipse = -1;  // the widest ellipse holding both ends: the segment is free
  double length = 0.0;
  double cost = 0.0;  // what the shortest paths add up (OfflineMapParams::narrow_penalty)
};

// The graph's share of OfflineMapParams, which says what each one does.
struct RouteGraphParams {
  double extra_node_depth = 0.5;
  double narrow_penalty = 4.0;
  double wide_m = 1.0;
};

// The ellipses holding p, in index order. reach[e] is the semi-major axis of
// ellipse e: those farther away are not tested.
std::vector<int> EllipsesHolding(const std::vector<Ellipse>& ellipses,
                                 const std::vector<double>& reach, const Eigen::Vector2d& p);

class RouteGraph {
 public:
  // How an end of a query enters the graph: at `node`, inside `ellipse` (one
  // that holds the end), or through the deepest point of `ellipse` and its
  // neighbour `via`.
  struct Entry {
    int node = -1;
    double cost = std::numeric_limits<double>::infinity();  // from the end to the node
    int ellipse = -1;                                       // the leg's ellipse at the end
    int via = -1;                                           // the neighbour, if through one
    Eigen::Vector2d via_point = Eigen::Vector2d::Zero();
  };
  // The cheapest way from a start to a goal through the graph.
  struct Join {
    double cost = std::numeric_limits<double>::infinity();  // infinite: none
    Entry start, goal;
  };

  RouteGraph() = default;
  // `pairs` holds every overlapping pair of the ellipses with its deepest
  // common point; reach and width are the semi-major and semi-minor axes of
  // each ellipse.
  RouteGraph(const std::vector<Ellipse>& ellipses, const std::vector<double>& reach,
             const std::vector<double>& width, const std::vector<RouteNode>& pairs,
             const RouteGraphParams& params);

  const std::vector<RouteNode>& nodes() const { return nodes_; }
  const std::vector<RouteEdge>& edges() const { return edges_; }

  // The cheapest join of start and goal, each entering through the ellipses
  // that hold it (start_holders, goal_holders).
  Join Cheapest(const Eigen::Vector2d& start, const std::vector<int>& start_holders,
                const Eigen::Vector2d& goal, const std::vector<int>& goal_holders) const;
  // The legs of a join that was found, start to goal: leg i is flown inside
  // (*leg_ellipse)[i], which holds both of its ends, to (*waypoint)[i]; the
  // last waypoint is the goal.
  void Legs(const Join& join, const Eigen::Vector2d& goal, std::vector<int>* leg_ellipse,
            std::vector<Eigen::Vector2d>* waypoint) const;

 private:
  void ListNeighbours(int ellipses, const std::vector<RouteNode>& pairs);
  void SelectNodes(const std::vector<Ellipse>& ellipses, const std::vector<double>& reach,
                   const std::vector<RouteNode>& pairs, double extra_node_depth);
  void BuildEdges(const std::vector<double>& width, const RouteGraphParams& params);
  void FindShortestPaths();
  // The cheapest entry to each node from p through the ellipses hs.
  std::vector<Entry> Entries(const Eigen::Vector2d& p, const std::vector<int>& hs) const;
  // Appends the hops of a shortest path from node `from` to node `to`.
  void AppendPath(int from, int to, std::vector<int>* leg_ellipse,
                  std::vector<Eigen::Vector2d>* waypoint) const;

  std::vector<RouteNode> nodes_;
  std::vector<RouteEdge> edges_;
  std::vector<float> dist_;                  // V x V shortest path costs
  std::vector<std::vector<int>> adjacency_;  // edge indices at each node
  std::vector<std::vector<int>> members_;    // the nodes inside each ellipse
  // Every overlapping ellipse of each ellipse, with the pair's deepest point.
  std::vector<std::vector<std::pair<int, Eigen::Vector2d>>> neighbours_;
};

}  // namespace evacsim::guidance
