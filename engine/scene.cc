#include "engine/scene.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <queue>
#include <set>
#include <sstream>

#include "engine/geodesic.h"
#include "engine/grid_world.h"
#include "engine/map_server.h"
#include "guidance/ellipse_overlap.h"

namespace evacsim::engine {

namespace fs = std::filesystem;

const char* ToString(GuidanceMethod method) {
  switch (method) {
    case GuidanceMethod::kContext: return "context";
    case GuidanceMethod::kNoContext: return "no-context";
    case GuidanceMethod::kHandoff: return "hand-off";
  }
  return "unknown";
}

bool ParseGuidanceMethod(const std::string& text, GuidanceMethod* method) {
  if (text == "context") {
    *method = GuidanceMethod::kContext;
  } else if (text == "no-context") {
    *method = GuidanceMethod::kNoContext;
  } else if (text == "hand-off") {
    *method = GuidanceMethod::kHandoff;
  } else {
    return false;
  }
  return true;
}

const char* ToString(HumanModel model) {
  switch (model) {
    case HumanModel::kCone: return "cone";
  }
  return "unknown";
}

fs::path Scene::Resolve(const fs::path& path) const {
  return path.is_absolute() ? path : base_dir / path;
}

namespace {

// The longest trial a scene may ask for, in steps (RunTrial reserves them).
constexpr double kMaxSteps = 1e7;

std::string Format(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
  return buf;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// A value of the scene and the line it is on: that of its key, since the mark
// of a missing or empty value points past it.
struct Field {
  YAML::Node node;
  int line = 0;
  bool present = false;  // a default YAML::Node is a defined null, so say it
  explicit operator bool() const { return present; }
};

// Reads YAML nodes into values, turning every problem into a one-line
// "FILE:LINE: problem" SceneError.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  static int Line(const YAML::Node& node) {
    const YAML::Mark mark = node.Mark();
    return mark.is_null() ? 0 : mark.line + 1;
  }

  [[noreturn]] void Fail(int line, const std::string& problem) const {
    throw SceneError(file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                     problem);
  }

  // `f` must be a mapping whose keys are all in `allowed`, each once.
  // `where` names it in messages, e.g. "human" ("" for the whole scene).
  void CheckMap(const Field& f, const std::string& where,
                std::initializer_list<const char*> allowed) const {
    const std::string quoted = where.empty() ? "the scene" : "'" + where + "'";
    if (!f.node.IsMap()) Fail(f.line, quoted + " must be a mapping of keys to values");
    std::set<std::string> seen;
    for (const auto& entry : f.node) {
      const YAML::Node& key = entry.first;
      if (!key.IsScalar()) Fail(Line(key), "keys in " + quoted + " must be plain names");
      const std::string name = key.Scalar();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) ==
          allowed.end()) {
        std::string hint;
        size_t best = 3;  // suggest only near misses
        for (const char* a : allowed) {
          const size_t d = EditDistance(name, a);
          if (d < best) best = d, hint = std::string(" (did you mean '") + a + "'?)";
        }
        Fail(Line(key), "unknown key '" + name + "' in " + quoted + hint);
      }
      if (!seen.insert(name).second) Fail(Line(key), "duplicate key '" + name + "' in " + quoted);
    }
  }

  // The value of `key` in a checked mapping, with the key's line; undefined
  // when absent.
  static Field Get(const Field& map, const char* key) {
    for (const auto& entry : map.node) {
      if (entry.first.Scalar() == key) return Field{entry.second, Line(entry.first), true};
    }
    return Field{};
  }
  Field Required(const Field& map, const char* key, const std::string& where) const {
    const Field f = Get(map, key);
    if (!f) {
      Fail(map.line, "missing key '" + std::string(key) + "'" +
                         (where.empty() ? std::string() : " in '" + where + "'"));
    }
    return f;
  }
  // Element i of a sequence, on its own line unless it is empty.
  static Field Element(const Field& seq, size_t i) {
    const YAML::Node node = seq.node[i];
    const int line = Line(node);
    return Field{node, node.IsNull() || line == 0 ? seq.line : line, true};
  }

  static std::string Got(const YAML::Node& node) {
    if (node.IsNull()) return "nothing";
    if (node.IsSequence()) return "a list of " + std::to_string(node.size());
    if (node.IsMap()) return "a mapping";
    return "'" + node.Scalar() + "'";
  }

  double Number(const Field& f, const std::string& name) const {
    double value = 0.0;
    bool ok = f.node.IsScalar();
    if (ok) {
      try {
        value = f.node.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok) Fail(f.line, "'" + name + "' must be a number (got " + Got(f.node) + ")");
    if (!std::isfinite(value)) {
      Fail(f.line, "'" + name + "' must be a finite number (got " + Got(f.node) + ")");
    }
    return value;
  }

  // A number that satisfies `ok`; `rule` says what that means, e.g. "> 0".
  template <typename Predicate>
  double Number(const Field& f, const std::string& name, const char* rule, Predicate ok) const {
    const double value = Number(f, name);
    if (!ok(value)) Fail(f.line, "'" + name + "' must be " + rule + " (got " + Got(f.node) + ")");
    return value;
  }
  double Positive(const Field& f, const std::string& name) const {
    return Number(f, name, "> 0", [](double v) { return v > 0.0; });
  }
  double NonNegative(const Field& f, const std::string& name) const {
    return Number(f, name, ">= 0", [](double v) { return v >= 0.0; });
  }

  int Integer(const Field& f, const std::string& name) const {
    int value = 0;
    bool ok = f.node.IsScalar();
    if (ok) {
      try {
        value = f.node.as<int>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok) Fail(f.line, "'" + name + "' must be an integer (got " + Got(f.node) + ")");
    return value;
  }

  std::uint64_t Unsigned(const Field& f, const std::string& name) const {
    std::uint64_t value = 0;
    bool ok = f.node.IsScalar() && !f.node.Scalar().empty() && f.node.Scalar()[0] != '-';
    if (ok) {
      try {
        value = f.node.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok) Fail(f.line, "'" + name + "' must be an integer >= 0 (got " + Got(f.node) + ")");
    return value;
  }

  std::string String(const Field& f, const std::string& name) const {
    if (!f.node.IsScalar()) Fail(f.line, "'" + name + "' must be a name (got " + Got(f.node) + ")");
    return f.node.Scalar();
  }

  // A list of exactly `size` finite numbers; `form` shows it, e.g. "[x, y]".
  Eigen::VectorXd Vector(const Field& f, const std::string& name, int size,
                         const char* form) const {
    if (!f.node.IsSequence() || static_cast<int>(f.node.size()) != size) {
      Fail(f.line, "'" + name + "' must be " + form + ", a list of " + std::to_string(size) +
                       " numbers (got " + Got(f.node) + ")");
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) {
      v[i] = Number(Element(f, i), name + "[" + std::to_string(i) + "]");
    }
    return v;
  }

 private:
  std::string file_;
};

void ReadWorld(const Reader& r, const Field& world_field, SceneWorld* world) {
  r.CheckMap(world_field, "world", {"ellipses", "map", "mesh"});
  if (const Field f = Reader::Get(world_field, "mesh")) {
    r.Fail(f.line, "'world.mesh' is not supported yet; use 'world.map' or 'world.ellipses'");
  }
  if (const Field f = Reader::Get(world_field, "map")) {
    if (Reader::Get(world_field, "ellipses")) {
      r.Fail(f.line, "'world' takes either 'map' or 'ellipses', not both");
    }
    if (!f.node.IsScalar() || f.node.Scalar().empty()) {
      r.Fail(f.line, "'world.map' must be the path of a map_server YAML");
    }
    world->kind = WorldKind::kMap;
    world->map = f.node.Scalar();
    world->map_line = f.line;
    return;
  }
  const Field ellipses = r.Required(world_field, "ellipses", "world");
  if (!ellipses.node.IsSequence() || ellipses.node.size() == 0) {
    r.Fail(ellipses.line, "'world.ellipses' must be a non-empty list of {center, axes, angle_deg}");
  }
  world->kind = WorldKind::kEllipses;
  world->ellipses.clear();
  for (size_t i = 0; i < ellipses.node.size(); ++i) {
    const Field e = Reader::Element(ellipses, i);
    const std::string where = "world.ellipses[" + std::to_string(i) + "]";
    r.CheckMap(e, where, {"center", "axes", "angle_deg"});
    EllipseSpec spec;
    spec.line = e.line;
    spec.center = r.Vector(r.Required(e, "center", where), where + ".center", 2, "[x, y]");
    const Field axes = r.Required(e, "axes", where);
    spec.axes = r.Vector(axes, where + ".axes", 2, "[a, b]");
    for (int k = 0; k < 2; ++k) {
      if (!(spec.axes[k] > 0.0)) {
        r.Fail(Reader::Element(axes, k).line, "'" + where +
                                                  ".axes' must be two semi-axes > 0 (got " +
                                                  Reader::Got(axes.node[k]) + ")");
      }
    }
    if (const Field f = Reader::Get(e, "angle_deg")) {
      spec.angle_deg = r.Number(f, where + ".angle_deg");
    }
    world->ellipses.push_back(spec);
  }
}

Pose2 ReadPose(const Reader& r, const Field& f, const std::string& name) {
  const Eigen::VectorXd v = r.Vector(f, name, 3, "[x, y, yaw]");
  Pose2 pose;
  pose.position = v.head<2>();
  pose.yaw = v[2];
  return pose;
}

void ReadGuidance(const Reader& r, const Field& map, SceneGuidance* g) {
  r.CheckMap(
      map, "guidance",
      {"method", "viewpoint", "solver", "viewpoint_distance", "viewpoint_margin", "control_weight",
       "lookahead", "beta", "c", "gamma", "steps", "horizon", "v_max", "omega_max", "a_max",
       "alpha_max", "context_sum", "personal_space", "personal_space_weight"});
  if (const Field f = Reader::Get(map, "method")) {
    const std::string text = r.String(f, "guidance.method");
    if (!ParseGuidanceMethod(text, &g->method)) {
      r.Fail(f.line,
             "'guidance.method' must be context, no-context or hand-off (got '" + text + "')");
    }
  }
  if (const Field f = Reader::Get(map, "viewpoint")) {
    const std::string text = r.String(f, "guidance.viewpoint");
    if (text != "ahead" && text != "heading") {
      r.Fail(f.line, "'guidance.viewpoint' must be ahead or heading (got '" + text + "')");
    }
    g->viewpoint_ahead = text == "ahead";
  }
  if (const Field f = Reader::Get(map, "solver")) {
    const std::string text = r.String(f, "guidance.solver");
    if (!ParseSolverKind(text, &g->solver)) {
      r.Fail(f.line, "'guidance.solver' must be ipopt or structured (got '" + text + "')");
    }
  }
  guidance::NmpcParams& p = g->nmpc;
  const auto get = [&](const char* key, double* out, bool positive) {
    if (const Field f = Reader::Get(map, key)) {
      const std::string name = std::string("guidance.") + key;
      *out = positive ? r.Positive(f, name) : r.NonNegative(f, name);
    }
  };
  get("viewpoint_distance", &p.viewpoint_distance, false);
  get("control_weight", &p.control_weight, false);
  get("personal_space", &p.personal_space, false);
  get("personal_space_weight", &p.personal_space_weight, false);
  get("viewpoint_margin", &g->viewpoint_margin_m, false);
  get("lookahead", &g->lookahead_m, true);
  get("beta", &p.beta, false);
  get("c", &p.c, false);
  if (const Field f = Reader::Get(map, "gamma")) {
    p.gamma = r.Number(f, "guidance.gamma", "in [0, 1]", [](double v) { return v >= 0 && v <= 1; });
  }
  if (const Field f = Reader::Get(map, "steps")) {
    p.steps = r.Integer(f, "guidance.steps");
    if (p.steps < 2)
      r.Fail(f.line, "'guidance.steps' must be >= 2 (got " + Reader::Got(f.node) + ")");
  }
  get("horizon", &p.horizon_s, true);
  get("v_max", &p.bounds.v_max, true);
  get("omega_max", &p.bounds.omega_max, true);
  get("a_max", &p.bounds.a_max, true);
  get("alpha_max", &p.bounds.alpha_max, true);
  get("context_sum", &g->context_sum, false);
}

void ReadHuman(const Reader& r, const Field& map, SceneHuman* h) {
  r.CheckMap(map, "human", {"model", "fov_deg", "range", "speed", "stop_distance", "scan_rate"});
  if (const Field f = Reader::Get(map, "model")) {
    const std::string text = r.String(f, "human.model");
    if (text == "vision" || text == "keys") {
      r.Fail(f.line, "'human.model' " + text + " is not supported yet (only cone)");
    }
    if (text != "cone") r.Fail(f.line, "'human.model' must be cone (got '" + text + "')");
    h->model = HumanModel::kCone;
  }
  ConeHumanParams& c = h->cone;
  if (const Field f = Reader::Get(map, "fov_deg")) {
    c.fov_deg =
        r.Number(f, "human.fov_deg", "in (0, 360]", [](double v) { return v > 0 && v <= 360; });
  }
  if (const Field f = Reader::Get(map, "range")) c.range_m = r.Positive(f, "human.range");
  if (const Field f = Reader::Get(map, "speed")) c.speed_mps = r.NonNegative(f, "human.speed");
  if (const Field f = Reader::Get(map, "stop_distance")) {
    c.stop_distance_m = r.NonNegative(f, "human.stop_distance");
  }
  if (const Field f = Reader::Get(map, "scan_rate")) {
    c.scan_rate_rps = r.NonNegative(f, "human.scan_rate");
  }
}

void ReadSim(const Reader& r, const Field& map, SceneSim* s) {
  r.CheckMap(map, "sim", {"dt", "max_time", "stall_time", "seed"});
  if (const Field f = Reader::Get(map, "dt")) s->dt_s = r.Positive(f, "sim.dt");
  if (const Field f = Reader::Get(map, "max_time")) s->max_time_s = r.Positive(f, "sim.max_time");
  if (const Field f = Reader::Get(map, "stall_time")) {
    s->stall_time_s = r.NonNegative(f, "sim.stall_time");
  }
  if (const Field f = Reader::Get(map, "seed")) s->seed = r.Unsigned(f, "sim.seed");
  if (s->max_time_s / s->dt_s > kMaxSteps) {
    r.Fail(map.line, "'sim.max_time' / 'sim.dt' must be at most " +
                         std::to_string(static_cast<long>(kMaxSteps)) + " steps");
  }
}

void ReadScene(const Reader& r, const YAML::Node& root_node, Scene* scene) {
  if (root_node.IsNull()) r.Fail(0, "the scene is empty (expected world, goal and start)");
  const Field root{root_node, 0, true};  // a missing top-level key has no line
  r.CheckMap(root, "", {"world", "goal", "start", "guidance", "human", "sim"});
  ReadWorld(r, r.Required(root, "world", ""), &scene->world);
  const Field goal = r.Required(root, "goal", "");
  scene->goal = r.Vector(goal, "goal", 2, "[x, y]");
  scene->lines.goal = goal.line;
  const Field start = r.Required(root, "start", "");
  r.CheckMap(start, "start", {"human", "uav"});
  const Field human = r.Required(start, "human", "start");
  const Field uav = r.Required(start, "uav", "start");
  scene->human_start = ReadPose(r, human, "start.human");
  scene->uav_start = ReadPose(r, uav, "start.uav");
  scene->lines.human_start = human.line;
  scene->lines.uav_start = uav.line;
  if (const Field f = Reader::Get(root, "guidance")) ReadGuidance(r, f, &scene->guidance);
  if (const Field f = Reader::Get(root, "human")) ReadHuman(r, f, &scene->human);
  if (const Field f = Reader::Get(root, "sim")) ReadSim(r, f, &scene->sim);
}

}  // namespace

bool BuildEllipseRoute(const std::vector<guidance::Ellipse>& ellipses, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, guidance::Route* route) {
  const int n = static_cast<int>(ellipses.size());
  // Breadth-first from every ellipse that holds the start; the first ellipse
  // reached that holds the goal ends the chain of fewest ellipses.
  std::vector<int> parent(n, -2);  // -2: not reached, -1: a root
  std::queue<int> queue;
  for (int i = 0; i < n; ++i) {
    if (ellipses[i].Contains(start)) parent[i] = -1, queue.push(i);
  }
  int last = -1;
  while (!queue.empty() && last < 0) {
    const int i = queue.front();
    queue.pop();
    if (ellipses[i].Contains(goal)) {
      last = i;
      break;
    }
    for (int j = 0; j < n; ++j) {
      if (parent[j] == -2 && guidance::TestOverlap(ellipses[i], ellipses[j]).overlaps) {
        parent[j] = i;
        queue.push(j);
      }
    }
  }
  if (last < 0) return false;
  std::vector<int> chain;
  for (int i = last; i >= 0; i = parent[i]) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());

  guidance::Route out;
  for (size_t k = 0; k < chain.size(); ++k) {
    out.ellipses.push_back(ellipses[chain[k]]);
    Eigen::Vector2d waypoint = goal;
    if (k + 1 < chain.size()) {
      const guidance::Overlap o = guidance::TestOverlap(ellipses[chain[k]], ellipses[chain[k + 1]]);
      if (!(o.depth > 0.0)) return false;  // touching only on the boundary
      waypoint = o.point;                  // the deepest point of both
    }
    out.waypoints.push_back(waypoint);
  }
  *route = std::move(out);
  return true;
}

namespace {

// Builds a SceneError "FILE[:LINE]: problem" for the scene.
using Fail = std::function<SceneError(int line, const std::string& problem)>;
Fail SceneFail(const Scene& scene) {
  const std::string file = scene.file.empty() ? std::string("scene") : scene.file;
  return [file](int line, const std::string& problem) {
    return SceneError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                      problem);
  };
}

// The ellipses' union as cells of `resolution`, over their bounding box.
guidance::OccupancyGrid RasterizeEllipses(const EllipseWorld& world, double resolution) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const guidance::Ellipse& e : world.ellipses()) {
    // The half extents of {d : d' S d <= 1} along x and y: sqrt(diag(S^-1)).
    const Eigen::Vector2d half = e.shape.inverse().diagonal().cwiseSqrt();
    lo = lo.cwiseMin(e.center - half);
    hi = hi.cwiseMax(e.center + half);
  }
  lo.array() -= resolution;
  hi.array() += resolution;
  const Eigen::Vector2i size = ((hi - lo) / resolution).array().ceil().cast<int>();
  guidance::OccupancyGrid grid(size.x(), size.y(), resolution, lo,
                               guidance::OccupancyGrid::kOccupied);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (world.IsFree(grid.CellCenter(x, y))) grid.at(x, y) = guidance::OccupancyGrid::kFree;
    }
  }
  return grid;
}

}  // namespace

WorldModel BuildWorldModel(const Scene& scene) {
  const Fail fail = SceneFail(scene);
  WorldModel model;
  if (scene.world.kind == WorldKind::kMap) {
    std::shared_ptr<guidance::OfflineMap> map;
    try {
      map = std::make_shared<guidance::OfflineMap>(LoadMapServerMap(scene.Resolve(scene.world.map)),
                                                   guidance::OfflineMapParams{});
    } catch (const std::exception& e) {  // MapError names the map file
      throw fail(scene.world.map_line, "world.map: " + std::string(e.what()));
    }
    model.world = std::make_shared<GridWorld>(map->grid(), map->blocked());
    model.grid = std::shared_ptr<const guidance::OccupancyGrid>(map, &map->grid());
    model.ellipses = map->ellipses();
    model.map = std::move(map);
    return model;
  }
  for (size_t i = 0; i < scene.world.ellipses.size(); ++i) {
    const EllipseSpec& s = scene.world.ellipses[i];
    try {
      model.ellipses.push_back(
          guidance::EllipseFromAxes(s.center, s.axes.x(), s.axes.y(), s.angle_deg * M_PI / 180.0));
    } catch (const std::invalid_argument& e) {
      throw fail(s.line, "world.ellipses[" + std::to_string(i) + "]: " + e.what());
    }
  }
  if (model.ellipses.empty()) throw fail(0, "the world has no free-space ellipse");
  const auto world = std::make_shared<EllipseWorld>(model.ellipses);
  model.grid = std::make_shared<guidance::OccupancyGrid>(RasterizeEllipses(*world, 0.05));
  model.world = world;
  return model;
}

TrialSetup MakeTrialSetup(const Scene& scene, const WorldModel& model) {
  const Fail fail = SceneFail(scene);
  TrialSetup setup;
  static_cast<WorldModel&>(setup) = model;
  TrialConfig& config = setup.config;
  config.nmpc = scene.guidance.nmpc;
  config.lookahead_m = scene.guidance.lookahead_m;
  config.viewpoint_margin_m = scene.guidance.viewpoint_margin_m;
  config.viewpoint_ahead = scene.guidance.viewpoint_ahead;
  config.solver = scene.guidance.solver;
  config.context_sum =
      scene.guidance.method == GuidanceMethod::kContext ? scene.guidance.context_sum : 0.0;
  config.human = scene.human.cone;
  config.human_start = scene.human_start;
  config.uav_start << scene.uav_start.position, scene.uav_start.yaw, 0.0, 0.0;
  config.exit = scene.goal;
  config.dt_s = scene.sim.dt_s;
  config.max_time_s = scene.sim.max_time_s;
  config.stall_time_s = scene.sim.stall_time_s;
  config.seed = scene.sim.seed;
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    throw fail(0, e.what());
  }

  std::vector<Eigen::Vector2d> from_human;
  if (const auto& map = model.map) {
    const auto route_from = [&](const Eigen::Vector2d& start, int start_line, const char* who) {
      guidance::RouteQuery q = map->Query(start, scene.goal);
      if (q.status != guidance::RouteStatus::kOk) {
        // An unreachable goal names the goal's line, as in an ellipse world.
        const bool goal_bad = q.status == guidance::RouteStatus::kGoalBlocked ||
                              q.status == guidance::RouteStatus::kGoalOutsideMap ||
                              q.status == guidance::RouteStatus::kUnreachable;
        throw fail(goal_bad ? scene.lines.goal : start_line, std::string(who) + ": " + q.message);
      }
      return q.route;
    };
    setup.route = route_from(scene.uav_start.position, scene.lines.uav_start, "start.uav");
    // The NMPC keeps the UAV inside the route's ellipses from the first step,
    // so a start in the few percent of free space the cover leaves out (thin
    // gaps along walls) has no feasible plan at all.
    if (!setup.route.ellipses.front().Contains(scene.uav_start.position)) {
      throw fail(scene.lines.uav_start,
                 "start.uav " + Format(scene.uav_start.position) +
                     " is in no free-space ellipse of the offline map (too near an obstacle "
                     "for the planner; move it toward the middle of the free space)");
    }
    from_human =
        route_from(scene.human_start.position, scene.lines.human_start, "start.human").waypoints;
    if (scene.guidance.method == GuidanceMethod::kContext) {
      config.context_at = [map](const Eigen::Vector2d& p) {
        return map->ContextSum(p, guidance::kContextRadiusM, guidance::kContextWeights);
      };
    }
  } else {
    const auto require_free = [&](const Eigen::Vector2d& p, const char* name, int line) {
      if (!model.world->IsFree(p)) {
        throw fail(line, std::string(name) + " " + Format(p) +
                             " is outside the free space (in no world ellipse)");
      }
    };
    require_free(scene.uav_start.position, "start.uav", scene.lines.uav_start);
    require_free(scene.human_start.position, "start.human", scene.lines.human_start);
    require_free(scene.goal, "goal", scene.lines.goal);
    const auto route_from = [&](const Eigen::Vector2d& start, const char* who) {
      guidance::Route route;
      if (!BuildEllipseRoute(model.ellipses, start, scene.goal, &route)) {
        throw fail(scene.lines.goal, "goal " + Format(scene.goal) + " cannot be reached from " +
                                         who +
                                         ": no chain of overlapping world ellipses joins them");
      }
      return route;
    };
    setup.route = route_from(scene.uav_start.position, "start.uav");
    from_human = route_from(scene.human_start.position, "start.human").waypoints;
  }
  setup.human_path = {scene.human_start.position};
  setup.human_path.insert(setup.human_path.end(), from_human.begin(), from_human.end());
  setup.geodesic_m = GridGeodesic(*model.grid, scene.human_start.position, scene.goal);
  return setup;
}

TrialSetup MakeTrialSetup(const Scene& scene) {
  return MakeTrialSetup(scene, BuildWorldModel(scene));
}

Scene ParseScene(const std::string& yaml, const fs::path& file, WorldModel* model) {
  Scene scene;
  scene.file = file.string();
  const fs::path dir = file.parent_path();
  std::error_code ec;
  scene.base_dir = fs::absolute(dir.empty() ? fs::path(".") : dir, ec).lexically_normal();
  if (ec) scene.base_dir = dir;
  const Reader reader(scene.file);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    reader.Fail(e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  try {
    ReadScene(reader, root, &scene);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks before converting
    reader.Fail(e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  WorldModel built = BuildWorldModel(scene);
  MakeTrialSetup(scene, built);  // the world-dependent checks
  if (model) *model = std::move(built);
  return scene;
}

Scene LoadScene(const fs::path& file, WorldModel* model) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw SceneError(file.string() + ": cannot open (a directory)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(file.string() + ": cannot read (" + std::strerror(errno) + ")");
  return ParseScene(text.str(), file, model);
}

}  // namespace evacsim::engine
