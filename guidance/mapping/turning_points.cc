#include "guidance/mapping/turning_points.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "guidance/mapping/union_find.h"

namespace evacsim::guidance {

const char* ToString(TurnType type) {
  switch (type) {
    case TurnType::kQuarter: return "quarter";
    case TurnType::kT: return "T";
    case TurnType::kCross: return "cross";
    case TurnType::kOther: return "other";
  }
  return "other";
}

double ContextWeight(TurnType type, const double (&p)[4]) {
  return p[static_cast<int>(type)];
}

namespace {

// The 8 neighbours in the circular order P2..P9 of Zhang & Suen (north first,
// clockwise), as (dx, dy) with y up.
constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {1, 1, 0, -1, -1, -1, 0, 1};

class Skeleton {
 public:
  Skeleton(int w, int h, std::vector<char> on) : w_(w), h_(h), on_(std::move(on)) {}
  bool On(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_ && on_[Idx(x, y)]; }
  size_t Idx(int x, int y) const { return size_t(y) * w_ + x; }
  void Set(int x, int y, bool v) { on_[Idx(x, y)] = v; }
  int width() const { return w_; }
  int height() const { return h_; }

  int Neighbours(int x, int y) const {
    int n = 0;
    for (int k = 0; k < 8; ++k) n += On(x + kDx[k], y + kDy[k]);
    return n;
  }
  // 0 -> 1 transitions around the pixel: 1 at an end or on a line, >= 3 at
  // a junction.
  int Crossings(int x, int y) const {
    int c = 0;
    for (int k = 0; k < 8; ++k) {
      c += !On(x + kDx[k], y + kDy[k]) && On(x + kDx[(k + 1) % 8], y + kDy[(k + 1) % 8]);
    }
    return c;
  }

  // Zhang-Suen thinning ("A fast parallel algorithm for thinning digital
  // patterns", CACM 1984). Only pixels next to an off pixel can change, so
  // each pass looks at those alone: the border, then the neighbours of what
  // the previous pass removed.
  void Thin() {
    std::vector<size_t> live, remove;
    std::vector<char> queued(on_.size(), 0);
    auto enqueue = [&](int x, int y) {
      if (!On(x, y)) return;
      const size_t i = Idx(x, y);
      if (!queued[i]) queued[i] = 1, live.push_back(i);
    };
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        if (On(x, y) && Neighbours(x, y) < 8) enqueue(x, y);
      }
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (int pass = 0; pass < 2; ++pass) {
        remove.clear();
        for (size_t i : live) {
          if (!on_[i]) continue;
          const int x = int(i % w_), y = int(i / w_);
          const int b = Neighbours(x, y);
          if (b < 2 || b > 6 || Crossings(x, y) != 1) continue;
          const bool n = On(x, y + 1), e = On(x + 1, y), s = On(x, y - 1), wv = On(x - 1, y);
          const bool ok =
              pass == 0 ? !(n && e && s) && !(e && s && wv) : !(n && e && wv) && !(n && s && wv);
          if (ok) remove.push_back(i);
        }
        for (size_t i : remove) on_[i] = 0;
        changed = changed || !remove.empty();
        // The next candidates: what is still on of the old ones (they may
        // become removable later) and the neighbours of the removed pixels.
        std::vector<size_t> old;
        old.swap(live);
        std::fill(queued.begin(), queued.end(), 0);
        for (size_t i : old) enqueue(int(i % w_), int(i / w_));
        for (size_t i : remove) {
          for (int k = 0; k < 8; ++k) enqueue(int(i % w_) + kDx[k], int(i / w_) + kDy[k]);
        }
      }
    }
  }

 private:
  int w_, h_;
  std::vector<char> on_;
};

struct Node {
  std::vector<size_t> pixels;
  bool junction = false;
};

struct Branch {
  int a = -1, b = -1;          // node indices
  std::vector<size_t> pixels;  // from a to b, end nodes excluded
  bool alive = true;
};

// Indices of the Douglas-Peucker simplification of pts.
void Simplify(const std::vector<Eigen::Vector2d>& pts, int i0, int i1, double tol,
              std::vector<int>* keep) {
  double worst = -1.0;
  int at = -1;
  const Eigen::Vector2d d = pts[i1] - pts[i0];
  const double len = d.norm();
  for (int i = i0 + 1; i < i1; ++i) {
    const Eigen::Vector2d q = pts[i] - pts[i0];
    const double dist = len > 1e-12 ? std::abs(d.x() * q.y() - d.y() * q.x()) / len : q.norm();
    if (dist > worst) worst = dist, at = i;
  }
  if (at >= 0 && worst > tol) {
    Simplify(pts, i0, at, tol, keep);
    keep->push_back(at);
    Simplify(pts, at, i1, tol, keep);
  }
}

// Positions and lengths in metres of the pieces of the skeleton graph.
struct Metric {
  const OccupancyGrid& g;
  const std::vector<double>& clearance;  // cells

  Eigen::Vector2d Pos(size_t i) const { return g.CellCenter(int(i % g.width), int(i / g.width)); }
  Eigen::Vector2d NodePos(const Node& node) const {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (size_t i : node.pixels) c += Pos(i);
    return Eigen::Vector2d(c / double(node.pixels.size()));
  }
  double NodeClearanceM(const Node& node) const {
    double c = 0.0;
    for (size_t i : node.pixels) c = std::max(c, clearance[i]);
    return c * g.resolution;
  }
  double LengthM(const Branch& br) const { return (br.pixels.size() + 1.0) * g.resolution; }
};

Skeleton ThinFreeSpace(const OccupancyGrid& g, const std::vector<bool>& blocked) {
  std::vector<char> on(blocked.size());
  for (size_t i = 0; i < blocked.size(); ++i) on[i] = !blocked[i];
  Skeleton sk(g.width, g.height, std::move(on));
  sk.Thin();
  return sk;
}

// The 8-connected cluster of junction pixels at (x, y), as node `index`.
Node JunctionCluster(const Skeleton& sk, int x, int y, int index, std::vector<int>* node_of) {
  Node node;
  node.junction = true;
  std::vector<Eigen::Vector2i> stack = {{x, y}};
  (*node_of)[sk.Idx(x, y)] = index;
  while (!stack.empty()) {
    const Eigen::Vector2i p = stack.back();
    stack.pop_back();
    node.pixels.push_back(sk.Idx(p.x(), p.y()));
    for (int k = 0; k < 8; ++k) {
      const int qx = p.x() + kDx[k], qy = p.y() + kDy[k];
      if (sk.On(qx, qy) && (*node_of)[sk.Idx(qx, qy)] < 0 && sk.Crossings(qx, qy) >= 3) {
        (*node_of)[sk.Idx(qx, qy)] = index;
        stack.push_back({qx, qy});
      }
    }
  }
  return node;
}

// Nodes: 8-connected clusters of junction pixels, and single end pixels.
// node_of (one entry per pixel, -1 at first) gets the node of each.
std::vector<Node> FindNodes(const Skeleton& sk, std::vector<int>* node_of) {
  std::vector<Node> nodes;
  for (int y = 0; y < sk.height(); ++y) {
    for (int x = 0; x < sk.width(); ++x) {
      if (!sk.On(x, y) || (*node_of)[sk.Idx(x, y)] >= 0) continue;
      const int c = sk.Crossings(x, y);
      const int nb = sk.Neighbours(x, y);
      if (c >= 3) {
        nodes.push_back(JunctionCluster(sk, x, y, int(nodes.size()), node_of));
      } else if (nb <= 1) {
        (*node_of)[sk.Idx(x, y)] = int(nodes.size());
        nodes.push_back({{sk.Idx(x, y)}, false});
      }
    }
  }
  return nodes;
}

// Walks a branch of node n from its pixel (px, py) on through (x, y) along
// unvisited line pixels into br->pixels, and returns the pixel it stopped at:
// a node's, or the last of a loop closed on itself or of a dead line.
size_t WalkBranch(const Skeleton& sk, const std::vector<int>& node_of, int n, int px, int py, int x,
                  int y, std::vector<char>* visited, Branch* br) {
  size_t i = sk.Idx(x, y);
  while (node_of[i] < 0 && !(*visited)[i]) {
    (*visited)[i] = 1;
    br->pixels.push_back(i);
    int nx = -1, ny = -1;
    // Prefer 4-neighbours, so that staircases are walked in order.
    for (int pass = 0; pass < 2 && nx < 0; ++pass) {
      for (int kk = pass; kk < 8; kk += 2) {
        const int qx = x + kDx[kk], qy = y + kDy[kk];
        if (!sk.On(qx, qy) || (qx == px && qy == py)) continue;
        const size_t qi = sk.Idx(qx, qy);
        if ((node_of[qi] >= 0 && node_of[qi] != n) || (node_of[qi] < 0 && !(*visited)[qi]) ||
            (node_of[qi] == n && br->pixels.size() > 2)) {
          nx = qx, ny = qy;
          break;
        }
      }
    }
    if (nx < 0) break;  // a loop closed on itself, or a dead line
    px = x, py = y, x = nx, y = ny;
    i = sk.Idx(x, y);
  }
  return i;
}

// Branches: walked from every node pixel along unvisited line pixels.
std::vector<Branch> TraceBranches(const Skeleton& sk, const std::vector<Node>& nodes,
                                  const std::vector<int>& node_of) {
  std::vector<char> visited(node_of.size(), 0);
  std::vector<Branch> branches;
  for (int n = 0; n < int(nodes.size()); ++n) {
    for (size_t start : nodes[n].pixels) {
      const int sx = int(start % sk.width()), sy = int(start / sk.width());
      for (int k = 0; k < 8; ++k) {
        const int x = sx + kDx[k], y = sy + kDy[k];
        if (!sk.On(x, y)) continue;
        const size_t first = sk.Idx(x, y);
        if (node_of[first] == n || visited[first]) continue;
        Branch br;
        br.a = n;
        const size_t i = WalkBranch(sk, node_of, n, sx, sy, x, y, &visited, &br);
        br.b = node_of[i] >= 0 ? node_of[i] : -1;
        if (br.b >= 0 && !(br.b == n && br.pixels.empty())) branches.push_back(std::move(br));
      }
    }
  }
  return branches;
}

// The live branches at each node.
void CountDegrees(const std::vector<Branch>& branches, std::vector<int>* degree) {
  std::fill(degree->begin(), degree->end(), 0);
  for (const Branch& br : branches) {
    if (!br.alive) continue;
    ++(*degree)[br.a];
    ++(*degree)[br.b];
  }
}

// Prunes short spurs (a branch to an end node), repeatedly; leaves the
// degrees of what is left.
void PruneSpurs(const Metric& metric, const std::vector<Node>& nodes, const TurnParams& params,
                std::vector<Branch>* branches, std::vector<int>* degree) {
  std::vector<int>& d = *degree;
  for (bool pruned = true; pruned;) {
    pruned = false;
    CountDegrees(*branches, degree);
    for (Branch& br : *branches) {
      if (!br.alive) continue;
      const bool a_end = !nodes[br.a].junction || d[br.a] <= 1;
      const bool b_end = !nodes[br.b].junction || d[br.b] <= 1;
      if (a_end == b_end) continue;  // an inner branch, or an isolated line
      const Node& j = nodes[a_end ? br.b : br.a];
      if (metric.LengthM(br) < std::max(params.min_spur_m, 2.0 * metric.NodeClearanceM(j))) {
        br.alive = false;
        pruned = true;
        --d[br.a];
        --d[br.b];
      }
    }
  }
  CountDegrees(*branches, degree);
}

// Merges junctions joined by a branch shorter than the corridor there, into
// the sets of `parent`; internal[r] counts the branch ends inside set r.
void MergeJunctions(const Metric& metric, const TurnParams& params, const std::vector<int>& degree,
                    std::vector<Branch>* branches, std::vector<int>* parent,
                    std::vector<int>* internal) {
  for (Branch& br : *branches) {
    if (!br.alive || degree[br.a] < 3 || degree[br.b] < 3) continue;
    // The corridor width along the branch: a crossing's junction pixels sit
    // where the clearance peaks (about sqrt(2) times the half width), which
    // would merge neighbouring crossings of a grid of corridors.
    double narrowest = std::numeric_limits<double>::infinity();
    for (size_t i : br.pixels) narrowest = std::min(narrowest, metric.clearance[i]);
    const double reach = br.pixels.empty() ? 0.0 : 2.0 * narrowest * metric.g.resolution;
    if (metric.LengthM(br) < std::max(params.min_spur_m, reach)) {
      const int ra = UnionFindRoot(*parent, br.a), rb = UnionFindRoot(*parent, br.b);
      br.alive = false;
      if (ra != rb) {
        (*parent)[rb] = ra;
        (*internal)[ra] += (*internal)[rb];
      }
      (*internal)[ra] += 2;  // the merged branch no longer leads anywhere
    }
  }
}

// A T, cross or other turn at each group of merged junctions with two ways on
// or more, at the mean position of its junctions.
std::vector<TurningPoint> JunctionTurns(const Metric& metric, const std::vector<Node>& nodes,
                                        const std::vector<int>& degree, std::vector<int>* parent,
                                        const std::vector<int>& internal) {
  std::vector<int> group_degree(nodes.size(), 0);
  std::vector<Eigen::Vector2d> group_sum(nodes.size(), Eigen::Vector2d::Zero());
  std::vector<int> group_count(nodes.size(), 0);
  for (int n = 0; n < int(nodes.size()); ++n) {
    const int r = UnionFindRoot(*parent, n);
    group_degree[r] += degree[n];
    if (degree[n] >= 3) group_sum[r] += metric.NodePos(nodes[n]), ++group_count[r];
  }
  std::vector<TurningPoint> turns;
  for (int n = 0; n < int(nodes.size()); ++n) {
    if (UnionFindRoot(*parent, n) != n || group_count[n] == 0) continue;
    const int ways = group_degree[n] - internal[n] - 1;  // ways on, coming in by one branch
    if (ways < 2) continue;
    TurningPoint t;
    t.position = group_sum[n] / group_count[n];
    t.ways_on = ways;
    t.type = ways == 2 ? TurnType::kT : ways == 3 ? TurnType::kCross : TurnType::kOther;
    turns.push_back(t);
  }
  return turns;
}

// Bends: vertices of each surviving branch's simplified polyline where the
// way turns by more than min_bend_deg, away from the branch's ends (those are
// junctions already).
void AddBends(const Metric& metric, const std::vector<Node>& nodes,
              const std::vector<Branch>& branches, const TurnParams& params,
              std::vector<TurningPoint>* turns) {
  const double cos_bend = std::cos(params.min_bend_deg * M_PI / 180.0);
  for (const Branch& br : branches) {
    if (!br.alive || br.pixels.size() < 3) continue;
    std::vector<Eigen::Vector2d> pts;
    pts.push_back(metric.NodePos(nodes[br.a]));
    for (size_t i : br.pixels) pts.push_back(metric.Pos(i));
    pts.push_back(metric.NodePos(nodes[br.b]));
    std::vector<int> keep = {0};
    Simplify(pts, 0, int(pts.size()) - 1, params.simplify_m, &keep);
    keep.push_back(int(pts.size()) - 1);
    for (size_t k = 1; k + 1 < keep.size(); ++k) {
      const Eigen::Vector2d in = pts[keep[k]] - pts[keep[k - 1]];
      const Eigen::Vector2d out = pts[keep[k + 1]] - pts[keep[k]];
      const double reach = std::max(
          params.min_spur_m,
          metric.clearance[br.pixels[std::min<size_t>(keep[k] - 1, br.pixels.size() - 1)]] *
              metric.g.resolution);
      if (in.norm() < reach || out.norm() < reach) continue;  // a wiggle, not a corner
      if (in.normalized().dot(out.normalized()) < cos_bend) {
        turns->push_back({pts[keep[k]], TurnType::kQuarter, 1});
      }
    }
  }
}

}  // namespace

std::vector<TurningPoint> FindTurningPoints(const OccupancyGrid& g,
                                            const std::vector<bool>& blocked,
                                            const std::vector<double>& clearance,
                                            const TurnParams& params) {
  const Skeleton sk = ThinFreeSpace(g, blocked);
  std::vector<int> node_of(blocked.size(), -1);
  const std::vector<Node> nodes = FindNodes(sk, &node_of);
  std::vector<Branch> branches = TraceBranches(sk, nodes, node_of);
  const Metric metric{g, clearance};
  std::vector<int> degree(nodes.size());
  PruneSpurs(metric, nodes, params, &branches, &degree);
  std::vector<int> parent(nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> internal(nodes.size(), 0);
  MergeJunctions(metric, params, degree, &branches, &parent, &internal);
  std::vector<TurningPoint> turns = JunctionTurns(metric, nodes, degree, &parent, internal);
  AddBends(metric, nodes, branches, params, &turns);
  // Deterministic order: by position.
  std::sort(turns.begin(), turns.end(), [](const TurningPoint& a, const TurningPoint& b) {
    return a.position.x() != b.position.x() ? a.position.x() < b.position.x()
                                            : a.position.y() < b.position.y();
  });
  return turns;
}

}  // namespace evacsim::guidance
