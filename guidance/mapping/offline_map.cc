#include "guidance/mapping/offline_map.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "guidance/mapping/distance_transform.h"
#include "guidance/mapping/ellipse_overlap.h"
#include "guidance/mapping/union_find.h"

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
  check("narrow_penalty", narrow_penalty, narrow_penalty >= 0.0);
  check("wide", wide_m, wide_m > 0.0);
  check("turns.min_spur", turns.min_spur_m, turns.min_spur_m >= 0.0);
  check("turns.min_bend_deg", turns.min_bend_deg, turns.min_bend_deg > 0.0);
  check("turns.simplify", turns.simplify_m, turns.simplify_m > 0.0);
}

OfflineMap::OfflineMap(const OccupancyGrid& grid, const OfflineMapParams& params)
    : grid_(grid), params_(params) {
  params_.Validate();
  if (!(grid_.resolution > 0.0) || grid_.width <= 0 || grid_.height <= 0 ||
      grid_.cells.size() != size_t(grid_.width) * grid_.height) {
    throw std::invalid_argument("offline map: the grid is empty or malformed");
  }
  Inflate();
  MeasureClearance();
  LabelFreeRegions();
  CoverWithEllipses();
  std::vector<int> parent;       // union-find over the ellipses that overlap
  std::vector<RouteNode> pairs;  // every overlapping pair, with its deepest common point
  FindOverlaps(&parent, &pairs);
  RepairGaps(&parent, &pairs);
  LabelComponents(&parent);
  graph_ = RouteGraph(ellipses_, reach_, width_, pairs,
                      {params_.extra_node_depth, params_.narrow_penalty, params_.wide_m});
  turns_ = FindTurningPoints(grid_, blocked_, clearance_, params_.turns);
}

// A cell is blocked when its centre is within the UAV radius of an occupied
// or unknown cell centre.
void OfflineMap::Inflate() {
  const int w = grid_.width, h = grid_.height;
  const size_t n = size_t(w) * h;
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
}

// The outside of the map counts as blocked too: the clearance is capped by
// the distance to the border.
void OfflineMap::MeasureClearance() {
  const int w = grid_.width, h = grid_.height;
  clearance_ = DistanceToSites(blocked_, w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double border = std::min({x + 1.0, y + 1.0, double(w - x), double(h - y)});
      double& c = clearance_[size_t(y) * w + x];
      c = std::min(c, border);
    }
  }
}

// The 4-connected free regions, so that a query never joins an end to an
// ellipse it cannot reach (a sealed pocket too small for an ellipse).
void OfflineMap::LabelFreeRegions() {
  const int w = grid_.width;
  const size_t n = size_t(w) * grid_.height;
  free_component_.assign(n, -1);
  std::vector<size_t> stack;
  for (size_t seed = 0, label = 0; seed < n; ++seed) {
    if (blocked_[seed] || free_component_[seed] >= 0) continue;
    free_component_[seed] = int(label);
    stack.assign(1, seed);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      const int x = int(i % w), y = int(i / w);
      const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        if (!grid_.InBounds(nx[k], ny[k])) continue;
        const size_t j = size_t(ny[k]) * w + nx[k];
        if (!blocked_[j] && free_component_[j] < 0)
          free_component_[j] = int(label), stack.push_back(j);
      }
    }
    ++label;
  }
}

// The free space as ellipses, each with its free region and semi-axes.
void OfflineMap::CoverWithEllipses() {
  Cover cover = CoverFreeSpace(grid_, blocked_, clearance_, params_.cover);
  ellipses_ = std::move(cover.ellipses);
  owner_ = std::move(cover.owner);
  coverage_ = cover.coverage;
  for (const Ellipse& e : ellipses_) {
    const Eigen::Vector2i c = grid_.CellOf(e.center);
    ellipse_component_.push_back(free_component_[size_t(c.y()) * grid_.width + c.x()]);
    const Eigen::Vector2d eig =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(e.shape).eigenvalues();
    reach_.push_back(1.0 / std::sqrt(eig.minCoeff()));
    width_.push_back(1.0 / std::sqrt(eig.maxCoeff()));
  }
}

// Overlaps by the Gilitschenski-Hanebeck test, of every ellipse with every
// earlier one.
void OfflineMap::FindOverlaps(std::vector<int>* parent, std::vector<RouteNode>* pairs) const {
  const int m = int(ellipses_.size());
  parent->resize(m);
  std::iota(parent->begin(), parent->end(), 0);
  for (int i = 0; i < m; ++i) AddOverlaps(i, parent, pairs);
}

void OfflineMap::AddOverlaps(int i, std::vector<int>* parent, std::vector<RouteNode>* pairs) const {
  for (int j = 0; j < i; ++j) {
    if ((ellipses_[i].center - ellipses_[j].center).norm() > reach_[i] + reach_[j]) continue;
    const Overlap o = TestOverlap(ellipses_[j], ellipses_[i]);
    if (!o.overlaps) continue;
    (*parent)[UnionFindRoot(*parent, i)] = UnionFindRoot(*parent, j);
    pairs->push_back({o.point, j, i, o.depth});
  }
}

// Two 4-adjacent covered cells whose ellipses are apart in the overlap graph
// get a small ellipse spanning both cells. It lies inside their two free
// squares and holds both centres, so it joins the two.
void OfflineMap::RepairGaps(std::vector<int>* parent, std::vector<RouteNode>* pairs) {
  const int w = grid_.width, h = grid_.height;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int p = owner_[size_t(y) * w + x];
      if (p < 0) continue;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (!grid_.InBounds(x + dx, y + dy)) continue;
        const int q = owner_[size_t(y + dy) * w + x + dx];
        if (q < 0 || UnionFindRoot(*parent, p) == UnionFindRoot(*parent, q)) continue;
        const Eigen::Vector2d a = grid_.CellCenter(x, y), b = grid_.CellCenter(x + dx, y + dy);
        ellipses_.push_back(EllipseFromAxes(0.5 * (a + b), 0.6 * grid_.resolution,
                                            0.3 * grid_.resolution, dy ? M_PI / 2 : 0.0));
        reach_.push_back(0.6 * grid_.resolution);
        width_.push_back(0.3 * grid_.resolution);
        ellipse_component_.push_back(free_component_[size_t(y) * w + x]);
        parent->push_back(int(parent->size()));
        AddOverlaps(int(ellipses_.size()) - 1, parent, pairs);
      }
    }
  }
}

// Components of the overlap graph, numbered in the order of their first
// ellipse.
void OfflineMap::LabelComponents(std::vector<int>* parent) {
  const int m = int(ellipses_.size());
  component_.resize(m);
  std::vector<int> label(m, -1);
  for (int i = 0; i < m; ++i) {
    int& l = label[UnionFindRoot(*parent, i)];
    if (l < 0) l = components_++;
    component_[i] = l;
  }
}

bool OfflineMap::BlockedAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.CellOf(p);
  return !grid_.InBounds(c.x(), c.y()) || Blocked(c.x(), c.y());
}

std::vector<int> OfflineMap::EllipsesHolding(const Eigen::Vector2d& p) const {
  return guidance::EllipsesHolding(ellipses_, reach_, p);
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
  q.status = RouteStatus::kUnreachable;
  std::ostringstream unreachable;
  unreachable << "goal (" << goal.x() << ", " << goal.y() << ") cannot be reached from start ("
              << start.x() << ", " << start.y() << ")";
  q.message = unreachable.str();
  if (FreeRegionOf(start) != FreeRegionOf(goal)) return q;
  const std::vector<int> s_holders = EndHolders(start), g_holders = EndHolders(goal);
  if (s_holders.empty() || g_holders.empty()) return q;
  // Legs: ellipse i and its end, waypoint i.
  std::vector<int> leg_ellipse;
  std::vector<Eigen::Vector2d> waypoint;
  if (!PlanLegs(start, goal, s_holders, g_holders, &leg_ellipse, &waypoint)) return q;
  WidenLegs(start, &leg_ellipse, &waypoint);
  for (size_t k = 0; k < leg_ellipse.size(); ++k) {
    q.route.ellipses.push_back(ellipses_[leg_ellipse[k]]);
    q.route.waypoints.push_back(waypoint[k]);
  }
  q.status = RouteStatus::kOk;
  q.message.clear();
  q.length_m = 0.0;
  Eigen::Vector2d from = start;
  for (const Eigen::Vector2d& w : waypoint) q.length_m += (w - from).norm(), from = w;
  return q;
}

int OfflineMap::FreeRegionOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.CellOf(p);
  return free_component_[size_t(c.y()) * grid_.width + c.x()];
}

// A free cell in a thin sliver along a wall may lie in no ellipse: it is then
// joined through the ellipse of its own free region it is nearest to inside
// (lowest level).
std::vector<int> OfflineMap::EndHolders(const Eigen::Vector2d& p) const {
  std::vector<int> h = EllipsesHolding(p);
  if (!h.empty()) return h;
  const int region = FreeRegionOf(p);
  int best = -1;
  for (int e = 0; e < int(ellipses_.size()); ++e) {
    if (ellipse_component_[e] != region) continue;
    if (best < 0 || ellipses_[e].Level(p) < ellipses_[best].Level(p)) best = e;
  }
  if (best >= 0) h.push_back(best);
  return h;
}

// The cheapest of: one leg when an ellipse holds both ends, two legs through
// the overlap of an ellipse of each end, or the legs through the graph.
bool OfflineMap::PlanLegs(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                          const std::vector<int>& s_holders, const std::vector<int>& g_holders,
                          std::vector<int>* leg_ellipse,
                          std::vector<Eigen::Vector2d>* waypoint) const {
  for (int e : s_holders) {
    if (std::find(g_holders.begin(), g_holders.end(), e) != g_holders.end()) {
      *leg_ellipse = {e};
      *waypoint = {goal};
      return true;
    }
  }
  const RouteGraph::Join join = graph_.Cheapest(start, s_holders, goal, g_holders);
  if (JoinThroughOverlap(start, goal, s_holders, g_holders, join.cost, leg_ellipse, waypoint)) {
    return true;
  }
  if (join.start.node < 0) return false;
  graph_.Legs(join, goal, leg_ellipse, waypoint);
  return true;
}

// Two legs through the deepest common point of an ellipse holding the start
// and one holding the goal, if they overlap and that is shorter than `best`:
// the graph keeps no node for most shallow pairs, and without this a query
// between neighbouring ellipses could detour to a distant node.
bool OfflineMap::JoinThroughOverlap(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                    const std::vector<int>& s_holders,
                                    const std::vector<int>& g_holders, double best,
                                    std::vector<int>* leg_ellipse,
                                    std::vector<Eigen::Vector2d>* waypoint) const {
  int direct_a = -1, direct_b = -1;
  Eigen::Vector2d direct_point;
  for (int e1 : s_holders) {
    for (int e2 : g_holders) {
      const Overlap o = TestOverlap(ellipses_[e1], ellipses_[e2]);
      if (!o.overlaps) continue;
      const double total = (o.point - start).norm() + (goal - o.point).norm();
      if (total < best) best = total, direct_a = e1, direct_b = e2, direct_point = o.point;
    }
  }
  if (direct_a < 0) return false;
  *leg_ellipse = {direct_a, direct_b};
  *waypoint = {direct_point, goal};
  return true;
}

void OfflineMap::WidenLegs(const Eigen::Vector2d& start, std::vector<int>* leg_ellipse,
                           std::vector<Eigen::Vector2d>* waypoint) const {
  // The graph's edge ellipse is merely the first that holds both nodes, often
  // a sliver along a wall (0.1 m wide in a 3 m corridor), and the NMPC may
  // only fly inside the leg's ellipse: in a sliver it cannot move aside to the
  // person's viewpoint. Each leg instead takes the widest ellipse (largest
  // minor semi-axis) holding both of its ends, which holds the whole segment
  // as the ellipse is convex; the shared waypoints keep consecutive legs
  // overlapping. A leg whose ellipse also holds the next leg's end absorbs
  // that leg: the segment is still inside it, and the route gets shorter.
  std::vector<int> legs;
  std::vector<Eigen::Vector2d> points;
  std::vector<int> from_holders = EllipsesHolding(start);
  for (size_t k = 0; k < waypoint->size(); ++k) {
    const std::vector<int> to_holders = EllipsesHolding((*waypoint)[k]);
    int widest = (*leg_ellipse)[k];
    for (int e : to_holders) {
      if (width_[e] > width_[widest] &&
          std::find(from_holders.begin(), from_holders.end(), e) != from_holders.end()) {
        widest = e;
      }
    }
    if (!legs.empty() && ellipses_[legs.back()].Contains((*waypoint)[k]) &&
        width_[legs.back()] >= width_[widest]) {
      points.back() = (*waypoint)[k];  // the previous leg reaches this end too
    } else {
      legs.push_back(widest);
      points.push_back((*waypoint)[k]);
    }
    from_holders = to_holders;
  }
  *leg_ellipse = std::move(legs);
  *waypoint = std::move(points);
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
