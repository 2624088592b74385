#include "guidance/offline_map.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "guidance/distance_transform.h"
#include "guidance/ellipse_overlap.h"

namespace evacsim::guidance {

const char* ToString(RouteStatus status) {
  switch (status) {
    case RouteStatus::kOk: return "ok";
    case RouteStatus::kStartOutsideMap: return "start_outside_map";
    case RouteStatus::kStartBlocked: return "start_blocked";
    case RouteStatus::kGoalOutsideMap: return "goal_outside_map";
    case RouteStatus::kGoalBlocked: return "goal_blocked";
    case RouteStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

void OfflineMapParams::Validate() const {
  auto check = [](const char* name, double v, bool ok) {
    if (!std::isfinite(v) || !ok) {
      std::ostringstream msg;
      msg << "offline map parameter " << name << " is invalid (got " << v << ")";
      throw std::invalid_argument(msg.str());
    }
  };
  check("uav_radius", uav_radius_m, uav_radius_m >= 0.0);
  check("cover.max_semi_axis", cover.max_semi_axis_m, cover.max_semi_axis_m > 0.0);
  check("cover.coverage_goal", cover.coverage_goal,
        cover.coverage_goal > 0.0 && cover.coverage_goal <= 1.0);
  check("cover.min_seed_clearance", cover.min_seed_clearance_cells,
        cover.min_seed_clearance_cells >= 1.0);
  check("extra_node_depth", extra_node_depth, extra_node_depth >= 0.0);
  check("turns.min_spur", turns.min_spur_m, turns.min_spur_m >= 0.0);
  check("turns.min_bend_deg", turns.min_bend_deg, turns.min_bend_deg > 0.0);
  check("turns.simplify", turns.simplify_m, turns.simplify_m > 0.0);
}

namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

OfflineMap::OfflineMap(const OccupancyGrid& grid, const OfflineMapParams& params)
    : grid_(grid), params_(params) {
  params_.Validate();
  if (!(grid_.resolution > 0.0) || grid_.width <= 0 || grid_.height <= 0 ||
      grid_.cells.size() != size_t(grid_.width) * grid_.height) {
    throw std::invalid_argument("offline map: the grid is empty or malformed");
  }
  const int w = grid_.width, h = grid_.height;
  const size_t n = size_t(w) * h;

  // 1. Inflate: a cell is blocked when its centre is within the UAV radius of
  // an occupied or unknown cell centre.
  std::vector<bool> obstacle(n);
  for (size_t i = 0; i < n; ++i) obstacle[i] = grid_.cells[i] != OccupancyGrid::kFree;
  const std::vector<double> to_obstacle = DistanceToSites(obstacle, w, h);
  blocked_.resize(n);
  const double radius_cells = params_.uav_radius_m / grid_.resolution;
  for (size_t i = 0; i < n; ++i) blocked_[i] = obstacle[i] || to_obstacle[i] <= radius_cells;
  if (std::find(blocked_.begin(), blocked_.end(), false) == blocked_.end()) {
    throw std::invalid_argument(
        "offline map: no free cell is left after inflating by the UAV radius");
  }
  // The outside of the map counts as blocked too: the clearance is capped by
  // the distance to the border.
  clearance_ = DistanceToSites(blocked_, w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double border = std::min({x + 1.0, y + 1.0, double(w - x), double(h - y)});
      double& c = clearance_[size_t(y) * w + x];
      c = std::min(c, border);
    }
  }

  // 2. Free space as ellipses.
  Cover cover = CoverFreeSpace(grid_, blocked_, clearance_, params_.cover);
  ellipses_ = std::move(cover.ellipses);
  owner_ = std::move(cover.owner);
  coverage_ = cover.coverage;
  for (const Ellipse& e : ellipses_) {
    reach_.push_back(
        1.0 /
        std::sqrt(
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(e.shape).eigenvalues().minCoeff()));
  }

  // 3. Overlaps (Gilitschenski-Hanebeck). Components by union-find over all
  // overlapping pairs. A pair gets its own node (its deepest common point)
  // unless a node kept already lies in both ellipses: that node serves the
  // pair. Deepest pairs first. Every overlapping pair so has a node inside
  // both of its ellipses, which keeps the graph exactly as connected as the
  // overlaps, while rooms covered by many mutually overlapping ellipses get
  // a few nodes instead of one per pair (thousands on depot).
  const int m = int(ellipses_.size());
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<RouteNode> pairs;
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      if ((ellipses_[i].center - ellipses_[j].center).norm() > reach_[i] + reach_[j]) continue;
      const Overlap o = TestOverlap(ellipses_[i], ellipses_[j]);
      if (!o.overlaps) continue;
      parent[Find(parent, j)] = Find(parent, i);
      pairs.push_back({o.point, i, j, o.depth});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const RouteNode& a, const RouteNode& b) { return a.depth > b.depth; });
  std::vector<std::vector<int>> members(m);  // kept nodes inside each ellipse
  std::vector<int> joined(m);                // union-find over the kept nodes
  std::iota(joined.begin(), joined.end(), 0);
  auto keep = [&](const RouteNode& pair) {
    const int k = int(nodes_.size());
    nodes_.push_back(pair);
    node_ellipses_.push_back(EllipsesHolding(pair.position));
    for (int e : node_ellipses_.back()) {
      members[e].push_back(k);
      joined[Find(joined, e)] = Find(joined, pair.ellipse_a);
    }
  };
  auto served = [&](const RouteNode& pair) {
    const auto& in_a = members[pair.ellipse_a];
    return std::any_of(in_a.begin(), in_a.end(), [&](int k) {
      return ellipses_[pair.ellipse_b].Contains(nodes_[k].position);
    });
  };
  // First a spanning forest, deepest pairs first; then the deep pairs that are
  // not served yet. On depot (402 ellipses, 5 434 overlapping pairs) that is
  // 1 029 nodes, and routes 1.8 % longer than with a node for every pair,
  // against 268 nodes and 22 % longer for the forest alone (README).
  for (const RouteNode& pair : pairs) {
    if (Find(joined, pair.ellipse_a) != Find(joined, pair.ellipse_b)) keep(pair);
  }
  for (const RouteNode& pair : pairs) {
    if (!served(pair) && pair.depth >= params_.extra_node_depth) keep(pair);
  }
  component_.resize(m);
  std::vector<int> label(m, -1);
  for (int i = 0; i < m; ++i) {
    int& l = label[Find(parent, i)];
    if (l < 0) l = components_++;
    component_[i] = l;
  }

  // 4. Edges join nodes that lie in a common ellipse (the segment between
  // them is inside it, so free). Floyd-Warshall on the lengths alone, which
  // vectorises; paths are read back through the adjacency at query time.
  const int v = int(nodes_.size());
  dist_.assign(size_t(v) * v, std::numeric_limits<float>::infinity());
  for (int k = 0; k < v; ++k) dist_[size_t(k) * v + k] = 0.0f;
  adjacency_.assign(v, {});
  for (int e = 0; e < m; ++e) {
    const std::vector<int>& mem = members[e];
    for (size_t a = 0; a < mem.size(); ++a) {
      for (size_t b = a + 1; b < mem.size(); ++b) {
        const int p = mem[a], q = mem[b];
        float& d = dist_[size_t(p) * v + q];
        if (!std::isinf(d)) continue;  // joined through an earlier ellipse
        d = dist_[size_t(q) * v + p] = float((nodes_[p].position - nodes_[q].position).norm());
        edges_.push_back({p, q, e, d});
        adjacency_[p].push_back(int(edges_.size()) - 1);
        adjacency_[q].push_back(int(edges_.size()) - 1);
      }
    }
  }
  for (int k = 0; k < v; ++k) {
    const float* dk = &dist_[size_t(k) * v];
    for (int i = 0; i < v; ++i) {
      const float dik = dist_[size_t(i) * v + k];
      if (std::isinf(dik)) continue;
      float* di = &dist_[size_t(i) * v];
      for (int j = 0; j < v; ++j) di[j] = std::min(di[j], dik + dk[j]);
    }
  }

  // 5. Turning points.
  turns_ = FindTurningPoints(grid_, blocked_, clearance_, params_.turns);
}

bool OfflineMap::BlockedAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.CellOf(p);
  return !grid_.InBounds(c.x(), c.y()) || Blocked(c.x(), c.y());
}

std::vector<int> OfflineMap::EllipsesHolding(const Eigen::Vector2d& p) const {
  std::vector<int> out;
  for (int e = 0; e < int(ellipses_.size()); ++e) {
    if ((p - ellipses_[e].center).norm() <= reach_[e] && ellipses_[e].Contains(p)) out.push_back(e);
  }
  return out;
}

RouteStatus OfflineMap::CheckEnd(const Eigen::Vector2d& p, bool is_start,
                                 std::string* message) const {
  const char* what = is_start ? "start" : "goal";
  std::ostringstream msg;
  msg << what << " (" << p.x() << ", " << p.y() << ")";
  const Eigen::Vector2i c = grid_.CellOf(p);
  if (!p.allFinite() || !grid_.InBounds(c.x(), c.y())) {
    *message = msg.str() + " is outside the map";
    return is_start ? RouteStatus::kStartOutsideMap : RouteStatus::kGoalOutsideMap;
  }
  if (Blocked(c.x(), c.y())) {
    *message = msg.str() + (grid_.at(c.x(), c.y()) == OccupancyGrid::kFree
                                ? " is within the UAV radius of an obstacle"
                                : " is inside an obstacle");
    return is_start ? RouteStatus::kStartBlocked : RouteStatus::kGoalBlocked;
  }
  return RouteStatus::kOk;
}

RouteQuery OfflineMap::Query(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
  RouteQuery q;
  if ((q.status = CheckEnd(start, true, &q.message)) != RouteStatus::kOk) return q;
  if ((q.status = CheckEnd(goal, false, &q.message)) != RouteStatus::kOk) return q;
  // A free cell in a thin sliver along a wall may lie in no ellipse: it is
  // then joined through the ellipse it is nearest to inside (lowest level).
  auto holders = [&](const Eigen::Vector2d& p) {
    std::vector<int> h = EllipsesHolding(p);
    if (h.empty() && !ellipses_.empty()) {
      int best = 0;
      for (int e = 1; e < int(ellipses_.size()); ++e) {
        if (ellipses_[e].Level(p) < ellipses_[best].Level(p)) best = e;
      }
      h.push_back(best);
    }
    return h;
  };
  const std::vector<int> s_holders = holders(start), g_holders = holders(goal);
  q.status = RouteStatus::kUnreachable;
  std::ostringstream unreachable;
  unreachable << "goal (" << goal.x() << ", " << goal.y() << ") cannot be reached from start ("
              << start.x() << ", " << start.y() << ")";
  q.message = unreachable.str();
  for (int e : s_holders) {
    if (std::find(g_holders.begin(), g_holders.end(), e) != g_holders.end()) {
      q.status = RouteStatus::kOk;
      q.message.clear();
      q.route.ellipses = {ellipses_[e]};
      q.route.waypoints = {goal};
      q.length_m = (goal - start).norm();
      return q;
    }
  }
  const int v = int(nodes_.size());
  // The nodes each end can reach directly, with the ellipse that holds both.
  auto direct = [&](const std::vector<int>& hs) {
    std::vector<std::pair<int, int>> out;  // (node, ellipse)
    for (int e : hs) {
      for (int k = 0; k < v; ++k) {
        if (ellipses_[e].Contains(nodes_[k].position)) out.push_back({k, e});
      }
    }
    return out;
  };
  const auto from_start = direct(s_holders), to_goal = direct(g_holders);
  double best = std::numeric_limits<double>::infinity();
  int bu = -1, bw = -1, eu = -1, ew = -1;
  for (const auto& [u, e1] : from_start) {
    const double su = (nodes_[u].position - start).norm();
    for (const auto& [w, e2] : to_goal) {
      const float d = dist_[size_t(u) * v + w];
      if (std::isinf(d)) continue;
      const double total = su + d + (goal - nodes_[w].position).norm();
      if (total < best) best = total, bu = u, bw = w, eu = e1, ew = e2;
    }
  }
  if (bu < 0) return q;

  // Legs: start -> u -> ... -> w -> goal, each inside one ellipse that holds
  // both of its ends; waypoint i ends leg i. The next hop toward w is the
  // neighbour on a shortest path, found by the edge that is tight.
  std::vector<int> leg_ellipse = {eu};
  std::vector<Eigen::Vector2d> waypoint = {nodes_[bu].position};
  for (int at = bu; at != bw;) {
    const float remaining = dist_[size_t(at) * v + bw];
    int hop = -1, hop_edge = -1;
    float slack = std::numeric_limits<float>::infinity();
    for (int ei : adjacency_[at]) {
      const RouteEdge& edge = edges_[ei];
      const int other = edge.from == at ? edge.to : edge.from;
      const float s = edge.length + dist_[size_t(other) * v + bw] - remaining;
      if (s < slack) slack = s, hop = other, hop_edge = ei;
    }
    leg_ellipse.push_back(edges_[hop_edge].ellipse);
    waypoint.push_back(nodes_[hop].position);
    at = hop;
  }
  leg_ellipse.push_back(ew);
  waypoint.push_back(goal);
  for (size_t k = 0; k < leg_ellipse.size(); ++k) {
    // Consecutive legs in the same ellipse are one leg.
    if (!q.route.ellipses.empty() && leg_ellipse[k] == leg_ellipse[k - 1]) {
      q.route.waypoints.back() = waypoint[k];
      continue;
    }
    q.route.ellipses.push_back(ellipses_[leg_ellipse[k]]);
    q.route.waypoints.push_back(waypoint[k]);
  }
  q.status = RouteStatus::kOk;
  q.message.clear();
  q.length_m = best;
  return q;
}

double OfflineMap::ContextSum(const Eigen::Vector2d& p, double radius,
                              const double (&weights)[4]) const {
  double sum = 0.0;
  for (const TurningPoint& t : turns_) {
    if ((t.position - p).norm() <= radius) sum += ContextWeight(t.type, weights);
  }
  return sum;
}

}  // namespace evacsim::guidance
