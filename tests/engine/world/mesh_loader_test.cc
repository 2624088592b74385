#include "engine/world/mesh_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstring>

#include "engine/world/mesh_error.h"
#include "tests/engine/world/mesh_files.h"
#include "tests/shared_data.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using testing::ColladaText;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;
using testing::WriteText;

void ExpectSameBox(const Eigen::AlignedBox3f& a, const Eigen::AlignedBox3f& b, float tol) {
  EXPECT_TRUE(a.min().isApprox(b.min(), tol) || (a.min() - b.min()).norm() < tol)
      << a.min().transpose() << " vs " << b.min().transpose();
  EXPECT_LT((a.max() - b.max()).norm(), tol)
      << a.max().transpose() << " vs " << b.max().transpose();
}

TEST(MeshLoaderSharedData, TheOfficeLoadsInMetresZUpWithTheExtentsOfARealOffice) {
  const auto office = testing::SharedData("meshes/osrf_first_office.dae");
  EVACSIM_REQUIRE_SHARED_DATA(office);
  const LoadedMesh loaded = LoadMesh(office, {});
  EXPECT_EQ(loaded.up, Axis::kZ);  // the file's Z_UP, honoured once
  EXPECT_EQ(loaded.up_source, "file");
  const Eigen::Vector3f size = loaded.mesh.Bounds().sizes();
  EXPECT_NEAR(size.x(), 26.2, 0.5);  // inches to metres: not 39 times too large
  EXPECT_NEAR(size.y(), 18.3, 0.5);
  EXPECT_NEAR(size.z(), 5.7, 0.2);
  EXPECT_GT(loaded.mesh.triangles.size(), 2000u);
  EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
  // Told the file is Y-up, the office lies on its side, and says so.
  MeshLoadOptions y;
  y.up = Axis::kY;
  EXPECT_NEAR(LoadMesh(office, y).mesh.Bounds().sizes().z(), 18.3, 0.5);
}

TEST(MeshLoader, EachDeclarationIsHonouredOnceAndTheSceneWins) {
  const TempDir dir;
  const TriangleMesh rooms = testing::TwoRooms();
  const Eigen::AlignedBox3f want = rooms.Bounds();
  WriteText(dir / "z_cm.dae", ColladaText(testing::AsWritten(rooms, 'z', 0.01), "Z_UP", 0.01));
  WriteText(dir / "y_m.dae", ColladaText(testing::AsWritten(rooms, 'y', 1.0), "Y_UP", 1.0));
  WriteText(dir / "default.dae", ColladaText(testing::AsWritten(rooms, 'y', 1.0), "", 1.0));
  WriteText(dir / "x_m.dae", ColladaText(testing::AsWritten(rooms, 'x', 1.0), "X_UP", 1.0));
  for (const char* name : {"z_cm.dae", "y_m.dae", "default.dae", "x_m.dae"}) {
    SCOPED_TRACE(name);
    const LoadedMesh loaded = LoadMesh(dir / name, {});
    EXPECT_EQ(loaded.up_source, "file");
    ExpectSameBox(loaded.mesh.Bounds(), want, 1e-3f);
  }
  // units_to_meters multiplies the file's own unit.
  MeshLoadOptions half;
  half.units_to_meters = 0.5;
  EXPECT_NEAR(LoadMesh(dir / "z_cm.dae", half).mesh.Bounds().sizes().x(), 6.02, 1e-3);
  // A file that declares Y_UP over Z-up data: the declaration holds, with a
  // warning that names the override; the override then fixes it.
  WriteText(dir / "lying.dae", ColladaText(rooms, "Y_UP", 1.0));
  const LoadedMesh lying = LoadMesh(dir / "lying.dae", {});
  ASSERT_EQ(lying.warnings.size(), 1u);
  EXPECT_THAT(lying.warnings[0], StartsWith((dir / "lying.dae").string() + ": warning:"));
  EXPECT_THAT(lying.warnings[0], HasSubstr("world.mesh.up: z"));
  MeshLoadOptions z;
  z.up = Axis::kZ;
  const LoadedMesh fixed = LoadMesh(dir / "lying.dae", z);
  EXPECT_TRUE(fixed.warnings.empty());
  ExpectSameBox(fixed.mesh.Bounds(), want, 1e-3f);
}

TEST(MeshLoader, FilesThatDeclareNoAxisAreJudgedByTheirFloor) {
  const TempDir dir;
  const TriangleMesh rooms = testing::TwoRooms();
  for (char up : {'x', 'y', 'z'}) {
    SCOPED_TRACE(up);
    WriteText(dir / "r.obj", testing::ObjText(testing::AsWritten(rooms, up, 1.0)));
    WriteText(dir / "r.ply", testing::PlyText(testing::AsWritten(rooms, up, 1.0)));
    for (const char* name : {"r.obj", "r.ply"}) {
      const LoadedMesh loaded = LoadMesh(dir / name, {});
      EXPECT_EQ(loaded.up_source, "geometry");
      EXPECT_EQ(ToString(loaded.up), std::string(1, up)) << name;
      ExpectSameBox(loaded.mesh.Bounds(), rooms.Bounds(), 1e-3f);
    }
  }
}

TEST(MeshLoader, DegenerateTrianglesAreDroppedAndCounted) {
  const TempDir dir;
  TriangleMesh rooms = testing::TwoRooms();
  const std::size_t real = rooms.triangles.size();
  rooms.triangles.emplace_back(0, 0, 1);
  rooms.triangles.emplace_back(2, 2, 2);
  WriteText(dir / "d.obj", testing::ObjText(rooms));
  const LoadedMesh loaded = LoadMesh(dir / "d.obj", {});
  EXPECT_EQ(loaded.dropped_degenerate, 2);
  EXPECT_EQ(loaded.mesh.triangles.size(), real);
}

// Each bad file gets one line that names it, quickly and in bounded memory.
void ExpectRefused(const std::filesystem::path& file, const std::string& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    LoadMesh(file, {});
    ADD_FAILURE() << file << " loaded";
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, StartsWith(file.string() + ": ")) << what;
    EXPECT_THAT(what, HasSubstr(problem)) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0)
      << file;
}

TEST(MeshLoader, BadFilesGetOneLineNamingTheFile) {
  const TempDir dir;
  ExpectRefused(dir / "missing.ply", "no such mesh file");
  ExpectRefused(dir.path(), "not a regular file");
  ASSERT_EQ(::mkfifo((dir / "fifo.ply").c_str(), 0600), 0);
  ExpectRefused(dir / "fifo.ply", "not a regular file");
  ExpectRefused("/dev/zero", "not a regular file");
  WriteText(dir / "empty.obj", "");
  ExpectRefused(dir / "empty.obj", "empty");
  WriteText(dir / "garbage.ply", "ply\nthis is not a mesh\n");
  ExpectRefused(dir / "garbage.ply", "PLY");
  WriteText(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  ExpectRefused(dir / "nan.obj", "not finite");
  WriteText(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectRefused(dir / "points.obj", "");
  WriteText(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  ExpectRefused(dir / "flat.obj", "degenerate");
}

// assimp allocates what a file declares: these would take gigabytes.
TEST(MeshLoader, DeclaredCountsBeyondTheFilesSizeAreRefusedBeforeReading) {
  const TempDir dir;
  WriteText(dir / "huge_ascii.ply",
            "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float "
            "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n");
  ExpectRefused(dir / "huge_ascii.ply", "2000000000 vertices");
  WriteText(dir / "huge_binary.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
            "float y\nproperty float z\nelement face 2000000000\nproperty list uchar int "
            "vertex_indices\nend_header\n" +
                std::string(36, '\0'));
  ExpectRefused(dir / "huge_binary.ply", "faces");
  WriteText(dir / "huge.dae", std::string(R"(<?xml version="1.0"?><COLLADA><library_geometries>)"
                                          R"(<float_array id="a" count="2000000000">0 0 0)"
                                          R"(</float_array></library_geometries></COLLADA>)"));
  ExpectRefused(dir / "huge.dae", "count=");
  std::string stl(84, '\0');
  const std::uint32_t count = 100'000'000;
  std::memcpy(stl.data() + 80, &count, 4);
  WriteText(dir / "huge.stl", stl);
  ExpectRefused(dir / "huge.stl", "triangles");
  const std::string json =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":12}],"bufferViews":[{"buffer":0,)"
      R"("byteLength":12}],"accessors":[{"bufferView":0,"componentType":5126,"count":900000000,)"
      R"("type":"VEC3"}]})";
  std::string glb = "glTF";
  const std::uint32_t header[] = {2, 0, static_cast<std::uint32_t>(json.size()), 0x4E4F534A};
  glb.append(reinterpret_cast<const char*>(header), sizeof header);
  glb += json + std::string(12, '\0');
  WriteText(dir / "huge.glb", glb);
  ExpectRefused(dir / "huge.glb", "accessor");
}

}  // namespace
}  // namespace evacsim::engine
