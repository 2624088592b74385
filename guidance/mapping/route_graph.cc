#include "guidance/mapping/route_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "guidance/mapping/union_find.h"

namespace evacsim::guidance {

std::vector<int> EllipsesHolding(const std::vector<Ellipse>& ellipses,
                                 const std::vector<double>& reach, const Eigen::Vector2d& p) {
  std::vector<int> out;
  for (int e = 0; e < int(ellipses.size()); ++e) {
    if ((p - ellipses[e].center).norm() <= reach[e] && ellipses[e].Contains(p)) out.push_back(e);
  }
  return out;
}

RouteGraph::RouteGraph(const std::vector<Ellipse>& ellipses, const std::vector<double>& reach,
                       const std::vector<double>& width, const std::vector<RouteNode>& pairs,
                       const RouteGraphParams& params) {
  ListNeighbours(int(ellipses.size()), pairs);
  SelectNodes(ellipses, reach, pairs, params.extra_node_depth);
  BuildEdges(width, params);
  FindShortestPaths();
}

void RouteGraph::ListNeighbours(int ellipses, const std::vector<RouteNode>& pairs) {
  neighbours_.assign(ellipses, {});
  for (const RouteNode& pair : pairs) {
    neighbours_[pair.ellipse_a].push_back({pair.ellipse_b, pair.position});
    neighbours_[pair.ellipse_b].push_back({pair.ellipse_a, pair.position});
  }
}

// A pair gets its own node (its deepest common point) unless a node kept
// already lies in both ellipses: that node serves the pair. Deepest pairs
// first. Every overlapping pair so has a node inside both of its ellipses,
// which keeps the graph exactly as connected as the overlaps, while rooms
// covered by many mutually overlapping ellipses get a few nodes instead of
// one per pair (thousands on depot).
void RouteGraph::SelectNodes(const std::vector<Ellipse>& ellipses, const std::vector<double>& reach,
                             const std::vector<RouteNode>& pairs, double extra_node_depth) {
  std::vector<RouteNode> deepest_first = pairs;
  std::stable_sort(deepest_first.begin(), deepest_first.end(),
                   [](const RouteNode& a, const RouteNode& b) { return a.depth > b.depth; });
  const int m = int(ellipses.size());
  members_.assign(m, {});
  std::vector<int> joined(m);  // union-find over the kept nodes
  std::iota(joined.begin(), joined.end(), 0);
  auto keep = [&](const RouteNode& pair) {
    const int k = int(nodes_.size());
    nodes_.push_back(pair);
    for (int e : EllipsesHolding(ellipses, reach, pair.position)) {
      members_[e].push_back(k);
      joined[UnionFindRoot(joined, e)] = UnionFindRoot(joined, pair.ellipse_a);
    }
  };
  auto served = [&](const RouteNode& pair) {
    const auto& in_a = members_[pair.ellipse_a];
    return std::any_of(in_a.begin(), in_a.end(), [&](int k) {
      return ellipses[pair.ellipse_b].Contains(nodes_[k].position);
    });
  };
  // First a spanning forest, deepest pairs first, which keeps the graph as
  // connected as the overlaps; then the deep pairs not served yet, which
  // shorten the routes that the forest alone makes long, at a fraction of
  // the nodes of one per pair (README, "The offline map").
  for (const RouteNode& pair : deepest_first) {
    if (UnionFindRoot(joined, pair.ellipse_a) != UnionFindRoot(joined, pair.ellipse_b)) keep(pair);
  }
  for (const RouteNode& pair : deepest_first) {
    if (!served(pair) && pair.depth >= extra_node_depth) keep(pair);
  }
}

// Edges join nodes that lie in a common ellipse (the segment between them is
// inside it, so free), through the widest such ellipse.
void RouteGraph::BuildEdges(const std::vector<double>& width, const RouteGraphParams& params) {
  std::unordered_map<std::uint64_t, int> edge_of;  // node pair -> edge
  for (int e = 0; e < int(members_.size()); ++e) {
    const std::vector<int>& mem = members_[e];
    const double narrowness = 1.0 - std::min(width[e], params.wide_m) / params.wide_m;
    for (size_t a = 0; a < mem.size(); ++a) {
      for (size_t b = a + 1; b < mem.size(); ++b) {
        const int p = std::min(mem[a], mem[b]), q = std::max(mem[a], mem[b]);
        const double length = (nodes_[p].position - nodes_[q].position).norm();
        const double cost = length * (1.0 + params.narrow_penalty * narrowness);
        const auto [it, fresh] =
            edge_of.try_emplace(std::uint64_t(p) << 32 | q, int(edges_.size()));
        if (fresh) {
          edges_.push_back({p, q, e, length, cost});
        } else if (cost < edges_[it->second].cost ||
                   (cost == edges_[it->second].cost &&
                    width[e] > width[edges_[it->second].ellipse])) {
          edges_[it->second].ellipse = e;
          edges_[it->second].cost = cost;
        }
      }
    }
  }
}

// Floyd-Warshall on the costs alone, which vectorises; paths are read back
// through the adjacency at query time.
void RouteGraph::FindShortestPaths() {
  const int v = int(nodes_.size());
  dist_.assign(size_t(v) * v, std::numeric_limits<float>::infinity());
  for (int k = 0; k < v; ++k) dist_[size_t(k) * v + k] = 0.0f;
  adjacency_.assign(v, {});
  for (int i = 0; i < int(edges_.size()); ++i) {
    const RouteEdge& edge = edges_[i];
    dist_[size_t(edge.from) * v + edge.to] = dist_[size_t(edge.to) * v + edge.from] =
        float(edge.cost);
    adjacency_[edge.from].push_back(i);
    adjacency_[edge.to].push_back(i);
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
}

// The nodes an end can reach: those inside an ellipse holding it, and those
// inside a neighbour of such an ellipse, through the pair's deepest point.
// The graph keeps no node for most shallow pairs, and without the second kind
// a query between neighbouring ellipses could detour to a distant node.
std::vector<RouteGraph::Entry> RouteGraph::Entries(const Eigen::Vector2d& p,
                                                   const std::vector<int>& hs) const {
  std::vector<Entry> best_of(nodes_.size(), Entry{-1, std::numeric_limits<double>::infinity(), -1});
  for (int e : hs) {
    for (int k : members_[e]) {
      const double c = (nodes_[k].position - p).norm();
      if (c < best_of[k].cost) best_of[k] = {k, c, e};
    }
    for (const auto& [n, point] : neighbours_[e]) {
      const double to_point = (point - p).norm();
      for (int k : members_[n]) {
        const double c = to_point + (nodes_[k].position - point).norm();
        if (c < best_of[k].cost) best_of[k] = {k, c, e, n, point};
      }
    }
  }
  std::vector<Entry> out;
  for (const Entry& en : best_of) {
    if (en.node >= 0) out.push_back(en);
  }
  return out;
}

RouteGraph::Join RouteGraph::Cheapest(const Eigen::Vector2d& start,
                                      const std::vector<int>& start_holders,
                                      const Eigen::Vector2d& goal,
                                      const std::vector<int>& goal_holders) const {
  const int v = int(nodes_.size());
  const std::vector<Entry> from_start = Entries(start, start_holders),
                           to_goal = Entries(goal, goal_holders);
  Join best;
  for (const Entry& es : from_start) {
    for (const Entry& eg : to_goal) {
      const float d = dist_[size_t(es.node) * v + eg.node];
      if (std::isinf(d)) continue;
      const double total = es.cost + d + eg.cost;
      if (total < best.cost) best = {total, es, eg};
    }
  }
  return best;
}

// Legs: start -> u -> ... -> w -> goal, each inside one ellipse that holds
// both of its ends; waypoint i ends leg i.
void RouteGraph::Legs(const Join& join, const Eigen::Vector2d& goal, std::vector<int>* leg_ellipse,
                      std::vector<Eigen::Vector2d>* waypoint) const {
  *leg_ellipse = {join.start.ellipse};
  waypoint->clear();
  if (join.start.via >= 0) {
    waypoint->push_back(join.start.via_point);
    leg_ellipse->push_back(join.start.via);
  }
  waypoint->push_back(nodes_[join.start.node].position);
  AppendPath(join.start.node, join.goal.node, leg_ellipse, waypoint);
  if (join.goal.via >= 0) {
    leg_ellipse->push_back(join.goal.via);
    waypoint->push_back(join.goal.via_point);
  }
  leg_ellipse->push_back(join.goal.ellipse);
  waypoint->push_back(goal);
}

// The next hop toward `to` is the neighbour on a shortest path, found by the
// edge that is tight.
void RouteGraph::AppendPath(int from, int to, std::vector<int>* leg_ellipse,
                            std::vector<Eigen::Vector2d>* waypoint) const {
  const int v = int(nodes_.size());
  for (int at = from; at != to;) {
    const float remaining = dist_[size_t(at) * v + to];
    int hop = -1, hop_edge = -1;
    float slack = std::numeric_limits<float>::infinity();
    for (int ei : adjacency_[at]) {
      const RouteEdge& edge = edges_[ei];
      const int other = edge.from == at ? edge.to : edge.from;
      const float s = float(edge.cost) + dist_[size_t(other) * v + to] - remaining;
      if (s < slack) slack = s, hop = other, hop_edge = ei;
    }
    leg_ellipse->push_back(edges_[hop_edge].ellipse);
    waypoint->push_back(nodes_[hop].position);
    at = hop;
  }
}

}  // namespace evacsim::guidance
