// The command line on mesh worlds: evacsim run, map and bench world on the
// campus, a user's own building as a world-only scene, and bad meshes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/app/run_evacsim.h"
#include "tests/engine/world/mesh_files.h"
#include "tests/shared_data.h"

namespace {

namespace fs = std::filesystem;
using evacsim::testing::Evacsim;
using evacsim::testing::Lines;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::TempDir;
using evacsim::testing::WriteText;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kCampus = std::string(EVACSIM_SOURCE_DIR) + "/scenes/campus.yaml";

nlohmann::json LastJson(const Output& o) {
  const std::vector<std::string> lines = Lines(o.out);
  return nlohmann::json::parse(lines.empty() ? "null" : lines.back());
}

TEST(MeshCli, RunGuidesThePersonAcrossTheCampusAtMediumMessiness) {
  const TempDir dir;
  const Output o =
      Evacsim("run " + Quote(kCampus) + " --messiness medium --out " + Quote((dir / "o").string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "o" / "summary.json"));
  EXPECT_EQ(summary.at("messiness"), "medium");
  EXPECT_EQ(summary.at("human"), "vision");  // the campus's person follows their rendered view
  EXPECT_GT(summary.at("attention_rate"), 0.8);
  EXPECT_EQ(summary.at("furniture"), 40);
  EXPECT_EQ(summary.at("reached"), true);
  EXPECT_EQ(summary.at("collisions"), 0);
  const std::vector<std::string> csv = Lines(ReadText(dir / "o" / "trajectory.csv"));
  ASSERT_GT(csv.size(), 500u);
  EXPECT_THAT(csv[0], StartsWith("t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z,"));
  // The UAV flies at uav.height; the person walks on the floor's bumps.
  std::vector<std::string> row;
  std::stringstream last(csv.back());
  for (std::string cell; std::getline(last, cell, ',');) row.push_back(cell);
  EXPECT_NEAR(std::stod(row[7]), 1.8, 0.05);
  EXPECT_NEAR(std::stod(row[3]), 0.0, 0.06);
  EXPECT_TRUE(fs::exists(dir / "o" / "trajectory.png"));
}

// The paper's Table II, with the cone person (the vision person's sweep is
// the README's): zero and high messiness, both methods, two repeats, each
// repeat with its own furniture.
TEST(MeshCli, TrialsAtTwoLevelsFillThePapersTableII) {
  const TempDir dir;
  const fs::path out = dir / "t2";
  const Output o = Evacsim("trials " + Quote(kCampus) +
                           " --human cone --messiness zero,high --methods context,no-context "
                           "--repeat 2 --jobs 2 --out " +
                           Quote(out.string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::vector<std::string> rows = Lines(ReadText(out / "results.csv"));
  ASSERT_EQ(rows.size(), 9u);
  for (int i = 0; i < 8; ++i) {
    std::vector<std::string> f;
    std::stringstream in(rows[i + 1]);
    for (std::string cell; std::getline(in, cell, ',');) f.push_back(cell);
    EXPECT_EQ(f[2], i < 4 ? "zero" : "high") << rows[i + 1];
    EXPECT_EQ(f[13], "1") << rows[i + 1];  // reached
  }
  // Each high repeat closes its own two pathways; the way out can only grow.
  const auto run = [&](const std::string& name) {
    return nlohmann::json::parse(ReadText(out / "runs" / "context" / name / "summary.json"));
  };
  EXPECT_TRUE(run("campus-zero-0").at("blocked_pathways").empty());
  const nlohmann::json high0 = run("campus-high-0"), high1 = run("campus-high-1");
  EXPECT_EQ(high0.at("blocked_pathways").size(), 2u);
  EXPECT_EQ(high1.at("blocked_pathways").size(), 2u);
  EXPECT_NE(high0.at("blocked_pathways"), high1.at("blocked_pathways"));
  EXPECT_GE(high0.at("geodesic_m").get<double>(),
            run("campus-zero-0").at("geodesic_m").get<double>() - 1e-9);
  const std::string table = ReadText(out / "table.md");
  EXPECT_THAT(table, HasSubstr("### campus: the paper's Table II"));
  EXPECT_THAT(table, ::testing::ContainsRegex(
                         "\\| Without context \\| [0-9.]+ \\(167.0\\) \\| - \\(269.2\\) "
                         "\\| [0-9.]+ \\(470.7\\) \\|"));
  EXPECT_THAT(table, ::testing::ContainsRegex("\\| context \\| high \\| 2 \\| 2/2 \\|"));
}

TEST(MeshCli, MapDrawsTheFlattenedCampusAndHighMessinessClosesTwoPathways) {
  const TempDir dir;
  const Output zero = Evacsim("map " + Quote(kCampus) + " --out " + Quote((dir / "z").string()));
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  EXPECT_TRUE(fs::exists(dir / "z" / "map.png"));
  EXPECT_TRUE(fs::exists(dir / "z" / "graph.json"));
  const nlohmann::json z = LastJson(zero);
  EXPECT_GE(z.at("triangles"), 100000);
  EXPECT_LE(z.at("triangles"), 300000);
  EXPECT_EQ(z.at("furniture"), 0);
  const Output high =
      Evacsim("map " + Quote(kCampus) + " --messiness high --out " + Quote((dir / "h").string()));
  ASSERT_EQ(high.exit_code, 0) << high.err;
  const nlohmann::json h = LastJson(high);
  EXPECT_EQ(h.at("messiness"), "high");
  EXPECT_EQ(h.at("blocked_pathways").size(), 2u);
  EXPECT_GT(h.at("furniture"), 40);
}

TEST(MeshCli, MapTakesASceneOfOnlyAWorld) {
  const TempDir dir;
  WriteText(dir / "rooms.obj", evacsim::testing::ObjText(evacsim::testing::TwoRooms()));
  WriteText(dir / "mine.yaml", "world: {mesh: {file: rooms.obj, up: z}}\n");
  const Output o = Evacsim("map " + Quote((dir / "mine.yaml").string()) + " --out " +
                           Quote((dir / "m").string()) + " --start 3 5 --goal 9 5");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NEAR(LastJson(o).at("route_length_m").get<double>(), 6.0, 0.5);
  EXPECT_TRUE(fs::exists(dir / "m" / "map.png"));
}

TEST(MeshCliSharedData, MapTakesTheOfficeAsAWorldOnlyScene) {
  const fs::path office = evacsim::testing::SharedData("meshes/osrf_first_office.dae");
  EVACSIM_REQUIRE_SHARED_DATA(office);
  const TempDir dir;
  WriteText(dir / "office.yaml", "world: {mesh: {file: " + office.string() + ", up: z}}\n");
  const Output o = Evacsim("map " + Quote((dir / "office.yaml").string()) + " --out " +
                           Quote((dir / "m").string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_GT(LastJson(o).at("ellipses").get<int>(), 20);
  EXPECT_TRUE(fs::exists(dir / "m" / "map.png"));
}

TEST(MeshCli, BenchWorldPrintsItsFiguresAsJson) {
  const Output o = Evacsim("bench world --repeats 1 --queries 2000");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = LastJson(o);
  EXPECT_EQ(j.at("bench"), "world");
  EXPECT_GE(j.at("triangles"), 100000);
  for (const char* key : {"load_flatten_s", "los_us", "step_us"}) {
    EXPECT_GT(j.at(key).get<double>(), 0.0) << key;
  }
  EXPECT_EQ(j.at("trial_reached"), true);
}

// A scene of two rooms whose mesh, world or starts are made bad: every bad
// input gets one line naming the file and the problem, a non-zero exit, and
// no output.
struct BadMesh {
  const char* name;
  std::string mesh_text;  // written as the mesh file; empty: none written
  const char* mesh_name;
  std::string world_extra;  // appended inside world.mesh
  std::string rest;         // the rest of the scene; empty: a goal and starts that work
  const char* problem;
};

const char* const kRoomsRest =
    "goal: [9.0, 5.0]\nstart: {human: [2.0, 5.0, 0.0], uav: [3.5, 5.0, 0.0]}\n";

class MeshCliBadInput : public ::testing::TestWithParam<BadMesh> {};

TEST_P(MeshCliBadInput, OneLineNamingTheFileAndNoOutput) {
  const BadMesh& bad = GetParam();
  const TempDir dir;
  const fs::path mesh = dir / bad.mesh_name;
  if (!bad.mesh_text.empty()) WriteText(mesh, bad.mesh_text);
  if (std::string(bad.name) == "Fifo") {
    ASSERT_EQ(::mkfifo(mesh.c_str(), 0600), 0);
  }
  if (std::string(bad.name) == "Folder") fs::create_directory(mesh);
  WriteText(dir / "bad.yaml", "world:\n  mesh:\n    file: " + mesh.string() + "\n" +
                                  bad.world_extra + (bad.rest.empty() ? kRoomsRest : bad.rest));
  for (const char* command : {"run", "map"}) {
    SCOPED_TRACE(command);
    const fs::path out = dir / (std::string("out_") + command);
    const Output o = Evacsim(std::string(command) + " " + Quote((dir / "bad.yaml").string()) +
                             " --out " + Quote(out.string()));
    EXPECT_NE(o.exit_code, 0);
    const std::vector<std::string> lines = Lines(o.err);
    ASSERT_EQ(lines.size(), 1u) << o.err;
    EXPECT_THAT(lines[0], StartsWith("evacsim: " + (dir / "bad.yaml").string() + ":"));
    EXPECT_THAT(lines[0], HasSubstr(bad.problem));
    EXPECT_FALSE(fs::exists(out)) << "partial output";
  }
}

std::string HugePly() {
  return "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n";
}

std::string RoomsObj() {
  return evacsim::testing::ObjText(evacsim::testing::TwoRooms());
}

INSTANTIATE_TEST_SUITE_P(
    Mesh, MeshCliBadInput,
    ::testing::Values(
        BadMesh{"Missing", "", "nothing.ply", "", "", "nothing.ply: no such mesh file"},
        BadMesh{"Folder", "", "folder.ply", "", "", "not a regular file"},
        BadMesh{"Fifo", "", "fifo.ply", "", "", "not a regular file"},
        BadMesh{"DevZero", "", "/dev/zero", "", "", "/dev/zero: not a regular file"},
        BadMesh{"Empty", "\n", "empty.obj", "", "", "empty.obj"},
        BadMesh{"Garbage", "ply\nnot a mesh at all\n", "garbage.ply", "", "", "garbage.ply"},
        BadMesh{"NaN", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "nan.obj", "", "", "not finite"},
        BadMesh{"NoTriangles", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "flat.obj", "", "",
                "no triangles"},
        BadMesh{"DeclaresTooMuch", HugePly(), "huge.ply", "", "", "2000000000 vertices"},
        BadMesh{"BadUp", RoomsObj(), "rooms.obj", "    up: w\n", "",
                "'world.mesh.up' must be x, y or z"},
        BadMesh{"BadUnits", RoomsObj(), "rooms.obj", "    units_to_meters: -1\n", "",
                "world.mesh.units_to_meters"},
        BadMesh{"GridTooLarge", RoomsObj(), "rooms.obj",
                "    cell: 0.01\n    bounds: [[0, 0], [2000, 2000]]\n", "", "kMaxGridCells"},
        BadMesh{"StartInAWall", RoomsObj(), "rooms.obj", "",
                "goal: [9.0, 5.0]\nstart: {human: [2.0, 5.0, 0.0], uav: [6.0, 2.0, 0.0]}\n",
                "start.uav"},
        BadMesh{"GoalOutsideTheBuilding", RoomsObj(), "rooms.obj", "",
                "goal: [30.0, 30.0]\nstart: {human: [2.0, 5.0, 0.0], uav: [3.5, 5.0, 0.0]}\n",
                "goal"},
        BadMesh{"MessinessWithoutFurniture", RoomsObj(), "rooms.obj", "",
                std::string(kRoomsRest) + "messiness: high\n", "needs a 'world.furniture'"}),
    [](const ::testing::TestParamInfo<BadMesh>& p) { return std::string(p.param.name); });

}  // namespace
