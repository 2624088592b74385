// The 3D world as the trial sees it, on real meshes: the project's campus,
// small buildings written in several formats, and (where ../shared is
// present) a real office made outside this project.
#include "engine/world/mesh_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "engine/world/mesh_loader.h"
#include "tests/engine/world/mesh_files.h"
#include "tests/shared_data.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using guidance::OccupancyGrid;
using guidance::RouteStatus;
using testing::TempDir;

// A scene of only a world, as `evacsim map` reads one.
WorldModel WorldOf(const std::string& world_yaml, const std::filesystem::path& file) {
  SceneOptions options;
  options.world_only = true;
  WorldModel model;
  ParseScene(world_yaml, file, &model, options);
  return model;
}

// Cells that differ between two grids of the same shape.
double DifferingFraction(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_LT((a.origin - b.origin).norm(), 1e-4);
  if (a.cells.size() != b.cells.size()) return 1.0;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.cells.size(); ++i) differ += a.cells[i] != b.cells[i];
  return double(differ) / a.cells.size();
}

std::size_t Count(const OccupancyGrid& g, std::uint8_t value) {
  return std::count(g.cells.begin(), g.cells.end(), value);
}

// The same building written Y-up in metres and Z-up in centimetres (Collada
// declaring each) and as an OBJ that declares nothing: one map.
void ExpectSameMapInEveryExport(const TriangleMesh& building, const std::string& name) {
  const TempDir dir;
  testing::WriteText(dir / "y_m.dae",
                     testing::ColladaText(testing::AsWritten(building, 'y', 1.0), "Y_UP", 1.0));
  testing::WriteText(dir / "z_cm.dae",
                     testing::ColladaText(testing::AsWritten(building, 'z', 0.01), "Z_UP", 0.01));
  testing::WriteText(dir / "y.obj", testing::ObjText(testing::AsWritten(building, 'y', 1.0)));
  const auto map_of = [&](const char* file) {
    return WorldOf(std::string("world: {mesh: {file: ") + file + "}}", dir / "scene.yaml");
  };
  const WorldModel y_m = map_of("y_m.dae");
  const WorldModel z_cm = map_of("z_cm.dae");
  const WorldModel obj = map_of("y.obj");
  SCOPED_TRACE(name);
  EXPECT_GT(Count(*y_m.grid, OccupancyGrid::kOccupied), 100u);
  EXPECT_GT(Count(*y_m.grid, OccupancyGrid::kFree), 1000u);
  // Centimetres round differently from metres in float: a few cells on a
  // cell boundary may fall either way, no more.
  EXPECT_LT(DifferingFraction(*y_m.grid, *z_cm.grid), 0.002);
  EXPECT_LT(DifferingFraction(*y_m.grid, *obj.grid), 0.002);
}

TEST(MeshWorld, TheSameBuildingInYUpMetresAndZUpCentimetresFlattensToTheSameMap) {
  ExpectSameMapInEveryExport(testing::TwoRooms(), "two rooms");
}

TEST(MeshWorld, TwoRoomsFlattenToWallsWithTheDoorBetweenThem) {
  const TempDir dir;
  testing::WriteText(dir / "rooms.obj", testing::ObjText(testing::TwoRooms()));
  const WorldModel model = WorldOf("world: {mesh: {file: rooms.obj}}", dir / "scene.yaml");
  const guidance::RouteQuery through = model.map->Query({3, 5}, {9, 5});
  ASSERT_EQ(through.status, RouteStatus::kOk) << through.message;
  EXPECT_NEAR(through.length_m, 6.0, 0.5);        // straight through the 1.2 m door
  EXPECT_FALSE(model.world->IsFree({6.0, 2.0}));  // the middle wall
  EXPECT_FALSE(model.world->LineOfSight({3, 2}, {9, 2}));
  EXPECT_TRUE(
      model.world->LineOfSight({3, 5}, {9, 5}));  // the eye and the UAV pass under the lintel
}

// Real meshes carry strays: a few triangles hundreds of metres off and a
// lone ground plane a kilometre wide. The map covers the building, says what
// it left out, and world.mesh.bounds sets the area instead.
TEST(MeshWorld, StrayGeometryIsLeftOutOfTheMapWithAWarning) {
  const TempDir dir;
  TriangleMesh mesh = testing::TwoRooms();
  testing::AddBox({480, 510, 0}, {481, 511, 1}, &mesh);              // 12 stray triangles
  testing::AddBox({-500, -500, -0.03f}, {500, 500, -0.02f}, &mesh);  // the ground
  testing::WriteText(dir / "strays.obj", testing::ObjText(mesh));
  const WorldModel found = WorldOf("world: {mesh: {file: strays.obj}}", dir / "scene.yaml");
  const OccupancyGrid& grid = *found.grid;
  EXPECT_NEAR(grid.width * grid.resolution, 12.04, 0.15);
  EXPECT_NEAR(grid.height * grid.resolution, 10.06, 0.15);
  ASSERT_EQ(found.warnings.size(), 1u);
  EXPECT_THAT(found.warnings[0], ::testing::HasSubstr("triangles lie outside the building"));
  EXPECT_THAT(found.warnings[0], ::testing::HasSubstr("world.mesh.bounds"));
  EXPECT_EQ(found.map->Query({3, 5}, {9, 5}).status, RouteStatus::kOk);

  const WorldModel given = WorldOf(
      "world: {mesh: {file: strays.obj, bounds: [[-2, -2], [14, 12]]}}", dir / "scene.yaml");
  EXPECT_NEAR(given.grid->width * given.grid->resolution, 16.0, 0.11);
  EXPECT_NEAR(given.grid->origin.x(), -2.0, 1e-9);
  EXPECT_TRUE(given.warnings.empty());
}

// missing_floor: a model without a floor (only walls) is walkable when told
// so, and unknown when told that; auto takes the first, as under half of it
// has a floor.
TEST(MeshWorld, MissingFloorSaysWhatACellWithoutFloorIs) {
  const TempDir dir;
  TriangleMesh walls = testing::TwoRooms();
  walls.triangles.erase(walls.triangles.begin(), walls.triangles.begin() + 12);  // no slab
  testing::WriteText(dir / "walls.obj", testing::ObjText(walls));
  const auto free_cells = [&](const std::string& policy) {
    const WorldModel m = WorldOf("world: {mesh: {file: walls.obj" + policy + "}}", dir / "s.yaml");
    return Count(*m.grid, OccupancyGrid::kFree);
  };
  EXPECT_GT(free_cells(""), 8000u);
  EXPECT_EQ(free_cells(", missing_floor: free"), free_cells(""));
  EXPECT_THROW(free_cells(", missing_floor: unknown"), SceneError);  // nothing left to walk on
  EXPECT_THROW(free_cells(", missing_floor: sometimes"), SceneError);
}

TEST(MeshWorldSharedData, TheOfficeFlattensIntoWallsWithARouteFromTheHallToTheLobby) {
  const auto office = testing::SharedData("meshes/osrf_first_office.dae");
  EVACSIM_REQUIRE_SHARED_DATA(office);
  const WorldModel model =
      WorldOf("world: {mesh: {file: " + office.string() + "}}", office.parent_path() / "s.yaml");
  const OccupancyGrid& grid = *model.grid;
  EXPECT_NEAR(grid.width * grid.resolution, 26.2, 0.6);  // metres, not inches
  EXPECT_NEAR(grid.height * grid.resolution, 18.3, 0.6);
  EXPECT_GT(Count(grid, OccupancyGrid::kOccupied), grid.cells.size() / 50);
  // The hall and the entrance lobby beside it are joined; the walls keep the
  // hall from the terrace outside.
  const guidance::RouteQuery lobby = model.map->Query({-0.1, -0.9}, {-12.8, 1.0});
  ASSERT_EQ(lobby.status, RouteStatus::kOk) << lobby.message;
  EXPECT_GT(lobby.length_m, 12.7);
  EXPECT_LT(lobby.length_m, 20.0);
  EXPECT_EQ(model.map->Query({-0.1, -0.9}, {5.0, -9.5}).status, RouteStatus::kUnreachable);
}

TEST(MeshWorldSharedData, TheOfficeInYUpMetresAndZUpCentimetresFlattensToTheSameMap) {
  const auto office = testing::SharedData("meshes/osrf_first_office.dae");
  EVACSIM_REQUIRE_SHARED_DATA(office);
  ExpectSameMapInEveryExport(LoadMesh(office, {}).mesh, "office");
}

// The paper's real corridor (Sec. IV-D): 5 m x 24 m with one turn, as a mesh.
TEST(MeshWorld, TheLCorridorIsGuidedRoundItsTurnToTheExit) {
  WorldModel model;
  const Scene scene =
      LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/corridor_l.yaml", &model);
  ASSERT_TRUE(model.mesh);
  const Eigen::Vector3f size = model.mesh->Bounds().sizes();
  EXPECT_NEAR(size.x(), 24.0, 0.5);
  EXPECT_NEAR(size.y(), 5.0, 0.5);
  const TrialSetup setup = MakeTrialSetup(scene, model);
  const TrialResult result = RunSetupTrial(setup);
  EXPECT_TRUE(result.reached);
  EXPECT_EQ(result.collisions, 0);
  EXPECT_GT(result.attention_rate, 0.9);
  // Round the turn: the person ends up the short leg, north of the long one.
  EXPECT_GT(result.steps.back().human.position.y(), 3.0);
}

// The campus, built once for the suite (about 2 s).
class CampusWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new WorldModel;
    scene_ = new Scene(LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/campus.yaml", model_));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete scene_;
  }
  static const MeshWorld& world() { return dynamic_cast<const MeshWorld&>(*model_->world); }
  static WorldModel* model_;
  static Scene* scene_;
};
WorldModel* CampusWorld::model_ = nullptr;
Scene* CampusWorld::scene_ = nullptr;

TEST_F(CampusWorld, SightIsClearAlongACorridorAndBlockedByTheRoomsBetweenTwo) {
  EXPECT_TRUE(world().LineOfSight({14.0, 2.15}, {50.0, 2.15}));   // corridor S
  EXPECT_TRUE(world().LineOfSight({20.0, 13.5}, {28.0, 13.5}));   // corridor M1
  EXPECT_FALSE(world().LineOfSight({30.0, 2.15}, {30.0, 13.5}));  // the rooms between them
  EXPECT_FALSE(world().LineOfSight({30.0, 13.5}, {30.0, 26.5}));
}

TEST_F(CampusWorld, TheUavSphereCollidesWithAWallAndNotInTheCorridor) {
  EXPECT_FALSE(world().UavCollides({30.0, 2.15}));
  // The outer wall's inner face is near y = 0.3: the 0.25 m sphere touches it
  // from y = 0.5 down.
  EXPECT_TRUE(world().UavCollides({30.0, 0.35}));
  EXPECT_NEAR(world().UavHeight(), 1.8, 0.05);
}

TEST_F(CampusWorld, ThePersonStopsAtAWallAndFollowsTheFloorsBumps) {
  // Walking south into the outer wall (a bin may stand against it): the
  // capsule stops, never closer to the wall's face than its radius.
  Eigen::Vector2d p(30.0, 2.15);
  Eigen::Vector2d before_last_steps = p;
  for (int i = 0; i < 40; ++i) {
    if (i == 30) before_last_steps = p;
    p = world().Walk(p, p + Eigen::Vector2d(0.0, -0.1));
  }
  EXPECT_GT(p.y(), 0.3 + 0.25 - 0.02);
  EXPECT_LT(p.y(), 1.2);
  EXPECT_LT((p - before_last_steps).norm(), 0.1);  // it has stopped
  // Walking east along the corridor: the feet rise and fall with the floor.
  p = {14.0, 2.15};
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d next = world().Walk(p, p + Eigen::Vector2d(0.1, 0.0));
    ASSERT_GT(next.x(), p.x() + 0.05) << "stuck at " << p.transpose();
    p = next;
    const double z = world().FloorHeight(p);
    EXPECT_NEAR(z, world().flat().FloorAt(p), 0.03);
    lo = std::min(lo, z), hi = std::max(hi, z);
  }
  EXPECT_GT(hi - lo, 0.01);  // the floor is uneven
  EXPECT_LT(hi - lo, 0.12);
}

// The pathway a route follows: the one whose polyline its waypoints keep
// closest to.
int PathwayOf(const std::vector<Eigen::Vector2d>& route, const FurnitureLayout& layout) {
  int best = -1;
  double best_sum = 1e18;
  for (std::size_t k = 0; k < layout.pathways.size(); ++k) {
    double sum = 0.0;
    for (const Eigen::Vector2d& w : route) {
      double d = 1e18;
      const auto& line = layout.pathways[k];
      for (std::size_t i = 1; i < line.size(); ++i) {
        const Eigen::Vector2d ab = line[i] - line[i - 1];
        const double t = std::clamp((w - line[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        d = std::min(d, (line[i - 1] + t * ab - w).norm());
      }
      sum += d;
    }
    if (sum < best_sum) best_sum = sum, best = int(k);
  }
  return best;
}

TEST_F(CampusWorld, HighMessinessThatBlocksTheRoutesPathwayChangesTheRoute) {
  const TrialSetup zero = MakeTrialSetup(*scene_, *model_);
  const FurnitureLayout& layout = scene_->world.furniture;
  const int used = PathwayOf(zero.route.waypoints, layout);
  ASSERT_GE(used, 0);
  for (std::uint64_t seed = 1; seed < 30; ++seed) {
    SceneOptions options;
    options.messiness = Messiness::kHigh;
    options.seed = seed;
    WorldModel high;
    const Scene scene = LoadScene(scene_->file, &high, options);
    if (std::find(high.blocked_pathways.begin(), high.blocked_pathways.end(), used) ==
        high.blocked_pathways.end()) {
      continue;
    }
    const TrialSetup setup = MakeTrialSetup(scene, high);
    const int now = PathwayOf(setup.route.waypoints, layout);
    EXPECT_NE(now, used) << "seed " << seed;
    EXPECT_FALSE(high.world->IsFree(layout.blocks[used].center()));
    // No leg of the new route passes through the closed block.
    std::vector<Eigen::Vector2d> path = {scene.uav_start.position};
    path.insert(path.end(), setup.route.waypoints.begin(), setup.route.waypoints.end());
    for (std::size_t i = 1; i < path.size(); ++i) {
      for (double t = 0.0; t <= 1.0; t += 0.01) {
        EXPECT_FALSE(layout.blocks[used].contains(path[i - 1] + t * (path[i] - path[i - 1])))
            << "seed " << seed << " leg " << i;
      }
    }
    return;
  }
  FAIL() << "no seed below 30 blocks pathway " << used;
}

}  // namespace
}  // namespace evacsim::engine
