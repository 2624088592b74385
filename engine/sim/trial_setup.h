// What one trial needs, whether a scene describes it (engine/scene/trial_builder.h)
// or a caller builds it: the world, the route, the configuration and the method.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/humans/key_human.h"
#include "engine/humans/key_script.h"
#include "engine/humans/vision_human.h"
#include "engine/sim/handoff_trial.h"
#include "engine/sim/trial.h"
#include "engine/world/triangle_mesh.h"
#include "engine/world/world.h"
#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/occupancy_grid.h"
#include "guidance/mapping/offline_map.h"
#include "guidance/mapping/route.h"

namespace evacsim::engine {

enum class GuidanceMethod {
  kContext,    // C_context on: the sum of P_context of nearby turning points
  kNoContext,  // C_context off (context_sum forced to 0)
  kHandoff,    // no guide: the person follows checkpoints on the global path
};
const char* ToString(GuidanceMethod method);
// Accepts "context", "no-context" and "hand-off". Returns false on anything else.
bool ParseGuidanceMethod(const std::string& text, GuidanceMethod* method);

// Who is guided: the paper's cone human (TrialConfig::human), the person who
// follows their rendered view (3D worlds), or a recorded key file.
enum class HumanModel { kCone, kVision, kKeys };
const char* ToString(HumanModel model);  // cone, vision, keys
bool ParseHumanModel(const std::string& text, HumanModel* model);

struct PersonSetup {
  HumanModel model = HumanModel::kCone;
  VisionHumanParams vision;
  KeyHumanParams keys;
  KeyScript key_script;  // kKeys: read from human.keys_file
};

// The part of a trial's set-up that does not depend on the starts: built once
// per scene and shared by every trial of a sweep (the offline map takes about
// a second to build).
struct WorldModel {
  std::shared_ptr<const World> world;
  std::shared_ptr<const guidance::OfflineMap> map;  // map worlds only
  // The person's free space as cells, for the geodesic and the pictures: the
  // map itself, or the ellipses rasterised at 5 cm.
  std::shared_ptr<const guidance::OccupancyGrid> grid;
  std::vector<guidance::Ellipse> ellipses;  // the free-space ellipses, either kind
  // Mesh worlds: the building (z up, metres), its furniture, the pathways
  // that high messiness closed, and what loading warned about (one line each,
  // naming the file; the caller prints them).
  std::shared_ptr<const TriangleMesh> mesh;
  std::vector<FurnitureBox> furniture;
  std::vector<int> blocked_pathways;
  std::vector<std::string> warnings;
};

// What a trial takes: its world, route, configuration and method.
struct TrialSetup : WorldModel {
  GuidanceMethod method = GuidanceMethod::kContext;
  HandoffConfig handoff;                    // the hand-off method's
  PersonSetup person;                       // the guided methods' person
  guidance::Route route;                    // the UAV's, from its start
  std::vector<Eigen::Vector2d> human_path;  // start.human, the waypoints, the exit
  TrialConfig config;
  double geodesic_m = 0.0;  // GridGeodesic from start.human to the exit
};

}  // namespace evacsim::engine
