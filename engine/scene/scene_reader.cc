#include <algorithm>
#include <string>

#include "engine/common/printable.h"
#include "engine/common/read_file.h"
#include "engine/common/yaml_reader.h"
#include "engine/scene/mesh_scene_reader.h"
#include "engine/scene/render_scene_reader.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"

namespace evacsim::engine {

namespace fs = std::filesystem;

fs::path Scene::Resolve(const fs::path& path) const {
  return path.is_absolute() ? path : base_dir / path;
}

namespace {

// The longest trial a scene may ask for, in steps (RunTrial reserves them).
constexpr double kMaxSteps = 1e7;

// A P_context weight above this is a typo rather than a choice: the paper's
// are 0.05 to 0.2, and the cost term is the viewpoint distance times their sum.
constexpr double kMaxContextWeight = 10.0;

void ReadWorld(const YamlReader& r, const Field& world_field, SceneWorld* world) {
  r.CheckMap(world_field, "world", {"ellipses", "map", "mesh", "furniture"});
  int sources = 0, last_line = 0;
  for (const char* key : {"ellipses", "map", "mesh"}) {
    if (const Field f = YamlReader::Get(world_field, key))
      ++sources, last_line = std::max(last_line, f.line);
  }
  if (sources > 1) {
    r.Fail(last_line, "'world' takes one of 'ellipses', 'map' and 'mesh', not several");
  }
  const Field furniture = YamlReader::Get(world_field, "furniture");
  if (furniture && !YamlReader::Get(world_field, "mesh")) {
    r.Fail(furniture.line, "'world.furniture' needs a 'world.mesh'");
  }
  if (const Field f = YamlReader::Get(world_field, "mesh")) {
    world->kind = WorldKind::kMesh;
    ReadSceneMesh(r, f, &world->mesh);
    if (furniture) {
      ReadFurnitureLayout(r, furniture, &world->furniture);
      world->furniture_line = furniture.line;
    }
    return;
  }
  if (const Field f = YamlReader::Get(world_field, "map")) {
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
    const Field e = YamlReader::Element(ellipses, i);
    const std::string where = "world.ellipses[" + std::to_string(i) + "]";
    r.CheckMap(e, where, {"center", "axes", "angle_deg"});
    EllipseSpec spec;
    spec.line = e.line;
    spec.center = r.Vector(r.Required(e, "center", where), where + ".center", 2, "[x, y]");
    const Field axes = r.Required(e, "axes", where);
    spec.axes = r.Vector(axes, where + ".axes", 2, "[a, b]");
    for (int k = 0; k < 2; ++k) {
      if (!(spec.axes[k] > 0.0)) {
        r.Fail(YamlReader::Element(axes, k).line, "'" + where +
                                                      ".axes' must be two semi-axes > 0 (got " +
                                                      YamlReader::Got(axes.node[k]) + ")");
      }
    }
    if (const Field f = YamlReader::Get(e, "angle_deg")) {
      spec.angle_deg = r.Number(f, where + ".angle_deg");
    }
    world->ellipses.push_back(spec);
  }
}

Pose2 ReadPose(const YamlReader& r, const Field& f, const std::string& name) {
  const Eigen::VectorXd v = r.Vector(f, name, 3, "[x, y, yaw]");
  Pose2 pose;
  pose.position = v.head<2>();
  pose.yaw = v[2];
  return pose;
}

// guidance.context_weights: one weight for every turn type (the paper's
// L-corridor), or [quarter, T, cross, other].
void ReadContextWeights(const YamlReader& r, const Field& f, std::array<double, 4>* weights) {
  const char* name = "guidance.context_weights";
  const char* rule = "in [0, 10]";
  const auto ok = [](double w) { return w >= 0.0 && w <= kMaxContextWeight; };
  if (!f.node.IsSequence()) {
    weights->fill(r.Number(f, name, rule, ok));
    return;
  }
  const Eigen::VectorXd v = r.Vector(f, name, 4, "[quarter, T, cross, other]");
  for (int k = 0; k < 4; ++k) {
    const Field element = YamlReader::Element(f, k);
    if (!ok(v[k])) {
      r.Fail(element.line, std::string("'") + name + "' must be numbers " + rule + " (got " +
                               YamlReader::Got(element.node) + ")");
    }
    (*weights)[k] = v[k];
  }
}

// The guidance section's named choices: method, viewpoint and solver.
void ReadGuidanceChoices(const YamlReader& r, const Field& map, SceneGuidance* g) {
  if (const Field f = YamlReader::Get(map, "method")) {
    const std::string text = r.String(f, "guidance.method");
    if (!ParseGuidanceMethod(text, &g->method)) {
      r.Fail(f.line, "'guidance.method' must be context, no-context or hand-off (got '" +
                         Printable(text) + "')");
    }
  }
  if (const Field f = YamlReader::Get(map, "viewpoint")) {
    const std::string text = r.String(f, "guidance.viewpoint");
    if (text != "ahead" && text != "heading") {
      r.Fail(f.line,
             "'guidance.viewpoint' must be ahead or heading (got '" + Printable(text) + "')");
    }
    g->viewpoint_ahead = text == "ahead";
  }
  if (const Field f = YamlReader::Get(map, "solver")) {
    const std::string text = r.String(f, "guidance.solver");
    if (!ParseSolverKind(text, &g->solver)) {
      r.Fail(f.line,
             "'guidance.solver' must be ipopt or structured (got '" + Printable(text) + "')");
    }
  }
}

void ReadGuidance(const YamlReader& r, const Field& map, SceneGuidance* g) {
  r.CheckMap(map, "guidance",
             {"method",
              "viewpoint",
              "solver",
              "viewpoint_distance",
              "viewpoint_margin",
              "control_weight",
              "lookahead",
              "beta",
              "c",
              "gamma",
              "steps",
              "horizon",
              "v_max",
              "omega_max",
              "a_max",
              "alpha_max",
              "context_sum",
              "context_weights",
              "context_radius",
              "personal_space",
              "personal_space_weight"});
  ReadGuidanceChoices(r, map, g);
  guidance::NmpcParams& p = g->nmpc;
  const auto get = [&](const char* key, double* out, bool positive) {
    if (const Field f = YamlReader::Get(map, key)) {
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
  if (const Field f = YamlReader::Get(map, "gamma")) {
    p.gamma = r.Number(f, "guidance.gamma", "in [0, 1]", [](double v) { return v >= 0 && v <= 1; });
  }
  if (const Field f = YamlReader::Get(map, "steps")) {
    p.steps = r.Integer(f, "guidance.steps");
    if (p.steps < 2)
      r.Fail(f.line, "'guidance.steps' must be >= 2 (got " + YamlReader::Got(f.node) + ")");
  }
  get("horizon", &p.horizon_s, true);
  get("v_max", &p.bounds.v_max, true);
  get("omega_max", &p.bounds.omega_max, true);
  get("a_max", &p.bounds.a_max, true);
  get("alpha_max", &p.bounds.alpha_max, true);
  get("context_sum", &g->context_sum, false);
  get("context_radius", &g->context_radius_m, true);
  if (const Field f = YamlReader::Get(map, "context_weights")) {
    ReadContextWeights(r, f, &g->context_weights);
  }
}

void ReadHuman(const YamlReader& r, const Field& map, SceneHuman* h) {
  r.CheckMap(map, "human",
             {"model", "keys_file", "fov_deg", "range", "speed", "stop_distance", "scan_rate",
              "turn_rate", "perception_rate", "eye_height"});
  if (const Field f = YamlReader::Get(map, "model")) {
    const std::string text = r.String(f, "human.model");
    if (!ParseHumanModel(text, &h->model)) {
      r.Fail(f.line, "'human.model' must be cone, vision or keys (got '" + Printable(text) + "')");
    }
  }
  if (const Field f = YamlReader::Get(map, "keys_file")) {
    h->keys_file = r.String(f, "human.keys_file");
    h->keys_line = f.line;
  }
  if (const Field f = YamlReader::Get(map, "turn_rate")) {
    h->turn_rate_rps = r.Number(f, "human.turn_rate", "in (0, 20] rad/s",
                                [](double v) { return v > 0.0 && v <= 20.0; });
  }
  if (const Field f = YamlReader::Get(map, "perception_rate")) {
    h->perception_hz = r.Number(f, "human.perception_rate", "in [1, 100] Hz",
                                [](double v) { return v >= 1.0 && v <= 100.0; });
  }
  ConeHumanParams& c = h->cone;
  if (const Field f = YamlReader::Get(map, "fov_deg")) {
    c.fov_deg =
        r.Number(f, "human.fov_deg", "in (0, 360]", [](double v) { return v > 0 && v <= 360; });
  }
  if (const Field f = YamlReader::Get(map, "range")) c.range_m = r.Positive(f, "human.range");
  if (const Field f = YamlReader::Get(map, "speed")) c.speed_mps = r.NonNegative(f, "human.speed");
  if (const Field f = YamlReader::Get(map, "stop_distance")) {
    c.stop_distance_m = r.NonNegative(f, "human.stop_distance");
  }
  if (const Field f = YamlReader::Get(map, "scan_rate")) {
    c.scan_rate_rps = r.NonNegative(f, "human.scan_rate");
  }
  if (const Field f = YamlReader::Get(map, "eye_height")) {
    h->eye_height_m =
        r.Number(f, "human.eye_height", "in (0, 3)", [](double v) { return v > 0.0 && v < 3.0; });
  }
}

void ReadUav(const YamlReader& r, const Field& map, SceneUav* uav) {
  r.CheckMap(map, "uav", {"height", "radius"});
  if (const Field f = YamlReader::Get(map, "height")) {
    uav->height_m =
        r.Number(f, "uav.height", "in (0, 100)", [](double v) { return v > 0.0 && v < 100.0; });
  }
  if (const Field f = YamlReader::Get(map, "radius")) {
    uav->radius_m =
        r.Number(f, "uav.radius", "in (0, 5)", [](double v) { return v > 0.0 && v < 5.0; });
  }
}

void ReadMessiness(const YamlReader& r, const Field& f, Scene* scene) {
  const std::string text = r.String(f, "messiness");
  if (!ParseMessiness(text, &scene->messiness)) {
    r.Fail(f.line, "'messiness' must be zero, medium or high (got '" + Printable(text) + "')");
  }
  scene->messiness_line = f.line;
}

void ReadSim(const YamlReader& r, const Field& map, SceneSim* s) {
  r.CheckMap(map, "sim", {"dt", "max_time", "stall_time", "seed"});
  if (const Field f = YamlReader::Get(map, "dt")) s->dt_s = r.Positive(f, "sim.dt");
  if (const Field f = YamlReader::Get(map, "max_time"))
    s->max_time_s = r.Positive(f, "sim.max_time");
  if (const Field f = YamlReader::Get(map, "stall_time")) {
    s->stall_time_s = r.NonNegative(f, "sim.stall_time");
  }
  if (const Field f = YamlReader::Get(map, "seed")) s->seed = r.Unsigned(f, "sim.seed");
  if (s->max_time_s / s->dt_s > kMaxSteps) {
    r.Fail(map.line, "'sim.max_time' / 'sim.dt' must be at most " +
                         std::to_string(static_cast<long>(kMaxSteps)) + " steps");
  }
}

// The pose source (PoseTrackingParams): `tracking: {}` is the paper's LPS.
void ReadTracking(const YamlReader& r, const Field& map, Scene* scene) {
  r.CheckMap(map, "tracking", {"rate", "noise"});
  PoseTrackingParams p;
  if (const Field f = YamlReader::Get(map, "rate")) {
    p.rate_hz = r.Number(f, "tracking.rate", "in (0, 1000] Hz",
                         [](double v) { return v > 0.0 && v <= 1000.0; });
  }
  if (const Field f = YamlReader::Get(map, "noise")) {
    p.noise_m =
        r.Number(f, "tracking.noise", "in [0, 1] m", [](double v) { return v >= 0.0 && v <= 1.0; });
  }
  scene->tracking = p;
}

void ReadScene(const YamlReader& r, const YAML::Node& root_node, Scene* scene) {
  if (root_node.IsNull()) r.Fail(0, "the scene is empty (expected world, goal and start)");
  const Field root{root_node, 0, true};  // a missing top-level key has no line
  r.CheckMap(root, "",
             {"world", "goal", "start", "guidance", "human", "sim", "uav", "messiness", "render",
              "tracking"});
  ReadWorld(r, r.Required(root, "world", ""), &scene->world);
  if (const Field f = YamlReader::Get(root, "messiness")) ReadMessiness(r, f, scene);
  if (const Field f = YamlReader::Get(root, "uav")) ReadUav(r, f, &scene->uav);
  if (const Field f = YamlReader::Get(root, "render")) ReadRenderSettings(r, f, &scene->render);
  if (const Field f = YamlReader::Get(root, "guidance")) ReadGuidance(r, f, &scene->guidance);
  if (const Field f = YamlReader::Get(root, "human")) ReadHuman(r, f, &scene->human);
  if (const Field f = YamlReader::Get(root, "sim")) ReadSim(r, f, &scene->sim);
  if (const Field f = YamlReader::Get(root, "tracking")) ReadTracking(r, f, scene);
  scene->render.eye_height_m = scene->human.eye_height_m;
  if (scene->world_only && !YamlReader::Get(root, "goal") && !YamlReader::Get(root, "start")) {
    return;
  }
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
  scene->world_only = false;  // a whole scene, checked as one
}

}  // namespace

Scene ParseScene(const std::string& yaml, const fs::path& file, WorldModel* model,
                 const SceneOptions& options) {
  Scene scene;
  scene.file = file.string();
  scene.world_only = options.world_only;
  const fs::path dir = file.parent_path();
  std::error_code ec;
  scene.base_dir = fs::absolute(dir.empty() ? fs::path(".") : dir, ec).lexically_normal();
  if (ec) scene.base_dir = dir;
  const YamlReader reader(scene.file,
                          [](const std::string& message) { throw SceneError(message); });
  const Field root = reader.Parse(yaml);
  try {
    ReadScene(reader, root.node, &scene);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks before converting
    reader.Fail(e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  if (options.messiness) scene.messiness = *options.messiness;
  if (options.seed) scene.sim.seed = *options.seed;
  if (scene.messiness != Messiness::kZero && scene.world.furniture_line == 0) {
    reader.Fail(scene.messiness_line, std::string("messiness ") + ToString(scene.messiness) +
                                          " needs a 'world.furniture' block in a mesh world");
  }
  WorldModel built = BuildWorldModel(scene);
  if (!scene.world_only) MakeTrialSetup(scene, built);  // the world-dependent checks
  if (model) *model = std::move(built);
  return scene;
}

Scene LoadScene(const fs::path& file, WorldModel* model, const SceneOptions& options) {
  std::string text;
  try {
    text = ReadFile(file, "scene");
  } catch (const FileError& e) {
    throw SceneError(e.what());
  }
  return ParseScene(text, file, model, options);
}

}  // namespace evacsim::engine
