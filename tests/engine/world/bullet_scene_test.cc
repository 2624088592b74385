#include "engine/world/bullet_scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <stdexcept>

namespace evacsim::engine {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;

// How far the capsule may end up closer to a wall than its radius: the
// scene keeps 5 mm of skin, and Bullet's sweeps stop within a millimetre.
constexpr double kSkinTolerance = 0.006;

// A sheet of nu x nv grid cells, point(s, t) for s, t in [0, 1], each cell
// two triangles; a cell whose centre keep() rejects is left out (a hole).
void AddSheet(TriangleMesh& mesh, int nu, int nv,
              const std::function<Vector3f(double, double)>& point,
              const std::function<bool(const Vector3f&)>& keep = nullptr) {
  const int first = int(mesh.vertices.size());
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) mesh.vertices.push_back(point(double(i) / nu, double(j) / nv));
  }
  const auto index = [&](int i, int j) { return first + j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      if (keep && !keep(point((i + 0.5) / nu, (j + 0.5) / nv))) continue;
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
}

// The floor over [x0, x1] x [y0, y1] at height(x, y), in cells of `cell`.
void AddFloor(TriangleMesh& mesh, double x0, double x1, double y0, double y1, double cell,
              const std::function<double(double, double)>& height,
              const std::function<bool(const Vector3f&)>& keep = nullptr) {
  AddSheet(
      mesh, int(std::lround((x1 - x0) / cell)), int(std::lround((y1 - y0) / cell)),
      [&](double s, double t) {
        const double x = x0 + s * (x1 - x0), y = y0 + t * (y1 - y0);
        return Vector3f(float(x), float(y), float(height(x, y)));
      },
      keep);
}

// A vertical wall from (x0, y0) to (x1, y1), z from z0 to z1, in cells of
// about 0.25 m.
void AddWall(TriangleMesh& mesh, double x0, double y0, double x1, double y1, double z0, double z1) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  AddSheet(mesh, std::max(1, int(std::lround(length / 0.25))),
           std::max(1, int(std::lround((z1 - z0) / 0.25))), [&](double s, double t) {
             return Vector3f(float(x0 + s * (x1 - x0)), float(y0 + s * (y1 - y0)),
                             float(z0 + t * (z1 - z0)));
           });
}

double Flat(double, double) {
  return 0.0;
}

// A flat floor and a room [0, 6] x [0, 6] of walls 2.5 m high, with a door
// from x = 2.5 to 3.5 in its south wall (y = 0).
TriangleMesh Room() {
  TriangleMesh mesh;
  AddFloor(mesh, -1, 9, -3, 9, 0.5, Flat);
  AddWall(mesh, 0, 0, 2.5, 0, 0, 2.5);
  AddWall(mesh, 3.5, 0, 6, 0, 0, 2.5);
  AddWall(mesh, 6, 0, 6, 6, 0, 2.5);
  AddWall(mesh, 6, 6, 0, 6, 0, 2.5);
  AddWall(mesh, 0, 6, 0, 0, 0, 2.5);
  return mesh;
}

// Three smooth 4 cm bumps along y = 0, at x = 2, 3 and 4.
double Bumps(double x, double y) {
  double z = 0;
  for (double cx : {2.0, 3.0, 4.0}) {
    z += 0.04 * std::exp(-((x - cx) * (x - cx) + y * y) / (2 * 0.2 * 0.2));
  }
  return z;
}

// Floor at 0 for x < 3, a riser at x = 3, floor at `rise` beyond.
TriangleMesh Step(double rise) {
  TriangleMesh mesh;
  AddFloor(mesh, -1, 3, -2, 2, 0.25, Flat);
  AddSheet(mesh, 16, 1,
           [&](double s, double t) { return Vector3f(3.0f, float(-2 + 4 * s), float(t * rise)); });
  AddFloor(mesh, 3, 7, -2, 2, 0.25, [&](double, double) { return rise; });
  return mesh;
}

const CapsuleParams kPerson;

// Walks the person from `feet` toward `goal` in steps of at most `stride`,
// as the trial would, and returns every feet position after the start.
std::vector<Vector3d> Walk(const BulletScene& scene, Vector3d feet, const Vector2d& goal, int steps,
                           double stride = 0.1) {
  std::vector<Vector3d> path;
  for (int i = 0; i < steps; ++i) {
    const Vector2d here = feet.head<2>();
    const Vector2d to_goal = goal - here;
    const Vector2d target =
        to_goal.norm() <= stride ? goal : Vector2d(here + to_goal.normalized() * stride);
    feet = scene.WalkCapsule(feet, target, kPerson);
    path.push_back(feet);
  }
  return path;
}

TEST(BulletScene, AnEmptyMeshAnIndexOutOfRangeOrANanThrows) {
  EXPECT_THROW(BulletScene(TriangleMesh{}, {}), std::invalid_argument);
  TriangleMesh bad;
  bad.vertices = {Vector3f(0, 0, 0), Vector3f(1, 0, 0), Vector3f(0, 1, 0)};
  bad.triangles = {Eigen::Vector3i(0, 1, 3)};
  EXPECT_THROW(BulletScene(bad, {}), std::invalid_argument);
  bad.triangles = {Eigen::Vector3i(0, 1, 2)};
  EXPECT_NO_THROW(BulletScene(bad, {}));
  FurnitureBox flat;
  flat.half_extents.z() = 0;
  EXPECT_THROW(BulletScene(bad, {flat}), std::invalid_argument);
  bad.vertices[1].x() = std::nanf("");
  EXPECT_THROW(BulletScene(bad, {}), std::invalid_argument);
}

TEST(BulletScene, SightIsBlockedByAWallAndClearAlongACorridorAndThroughTheDoor) {
  const BulletScene scene(Room(), {});
  EXPECT_TRUE(scene.SegmentClear({0.5, 0.5, 1.5}, {0.5, 5.5, 1.5}));  // along the west wall
  EXPECT_TRUE(scene.SegmentClear({3, 3, 1.5}, {3, -2, 1.5}));         // out of the door
  EXPECT_FALSE(scene.SegmentClear({3, 3, 1.5}, {1, -2, 1.5}));        // through the wall beside it
  EXPECT_FALSE(scene.SegmentClear({1, -2, 1.5}, {3, 3, 1.5}));        // either way
  // The any-hit query still only sees what lies on the segment.
  EXPECT_TRUE(scene.SegmentClear({3, 3, 1}, {5.9, 3, 1}));
  EXPECT_FALSE(scene.SegmentClear({3, 3, 1}, {6.1, 3, 1}));
  EXPECT_TRUE(scene.SegmentClear({3, 3, 2.6}, {9, 3, 2.6}));  // over the wall
  EXPECT_FALSE(scene.SegmentClear({3, 3, 1}, {3, 3, -0.1}));  // into the floor
}

// The sight test against the walls' planes, on random segments in the room
// (above the floor, below the walls' top): the first hit found is a hit on
// the segment, and every hit is found.
TEST(BulletScene, SightAgreesWithTheWallPlanesOnRandomSegments) {
  const BulletScene scene(Room(), {});
  struct Wall {
    int axis;             // 0: the plane x = at, 1: y = at
    double at, from, to;  // along the other axis
    double gap_from = 0, gap_to = 0;
  };
  const std::vector<Wall> walls = {
      {1, 0, 0, 6, 2.5, 3.5}, {0, 6, 0, 6}, {1, 6, 0, 6}, {0, 0, 0, 6}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-0.5, 6.5), z(0.1, 2.4);
  int checked = 0, blocked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    bool hits = false, ambiguous = false;
    for (const Wall& w : walls) {
      const double da = a[w.axis] - w.at, db = b[w.axis] - w.at;
      if (std::abs(da) < 1e-3 || std::abs(db) < 1e-3) ambiguous = true;
      if (da * db >= 0) continue;
      const double along = a[1 - w.axis] + (b[1 - w.axis] - a[1 - w.axis]) * da / (da - db);
      for (double edge : {w.from, w.to, w.gap_from, w.gap_to}) {
        if (std::abs(along - edge) < 1e-3) ambiguous = true;
      }
      const bool in_gap = along > w.gap_from && along < w.gap_to;
      if (along > w.from && along < w.to && !in_gap) hits = true;
    }
    if (ambiguous) continue;
    ++checked;
    blocked += hits;
    EXPECT_EQ(scene.SegmentClear(a, b), !hits) << a.transpose() << " -> " << b.transpose();
  }
  EXPECT_GT(checked, 2900);
  EXPECT_GT(blocked, 500);
  EXPECT_LT(blocked, checked - 500);
}

TEST(BulletScene, SightIsBlockedByAFurnitureBoxTurnedByItsYaw) {
  TriangleMesh floor;
  AddFloor(floor, -1, 7, -1, 7, 0.5, Flat);
  FurnitureBox table;
  table.center = {3, 3, 0.4};
  table.half_extents = {0.8, 0.3, 0.4};
  table.yaw = M_PI / 4;
  const BulletScene scene(floor, {table});
  EXPECT_FALSE(scene.SegmentClear({0, 3, 0.5}, {6, 3, 0.5}));
  EXPECT_TRUE(scene.SegmentClear({0, 3, 0.9}, {6, 3, 0.9}));  // over it
  // Down onto the long corner the yaw turned out of the unturned box, and
  // onto a corner of the unturned box that the yaw turned away.
  const double c = 3 + 0.75 / std::sqrt(2.0);
  EXPECT_FALSE(scene.SegmentClear({c, c, 1.5}, {c, c, 0.05}));
  EXPECT_TRUE(scene.SegmentClear({3.7, 2.75, 1.5}, {3.7, 2.75, 0.05}));
}

// Long sight lines are cast in 4 m pieces: a wall anywhere along one, at a
// joint of two pieces or just before its end, blocks it; none, it is clear.
TEST(BulletScene, ALongSightLineIsBlockedByAWallAnywhereAlongIt) {
  for (double at : {0.5, 3.99, 4.0, 4.005, 8.0, 19.7, 29.99}) {
    SCOPED_TRACE(at);
    TriangleMesh wall;
    AddWall(wall, at, -1, at, 1, 0, 3);
    const BulletScene scene(wall, {});
    EXPECT_FALSE(scene.SegmentClear({0, 0, 1.6}, {30, 0, 1.8}));
    EXPECT_FALSE(scene.SegmentClear({30, 0, 1.6}, {0, 0, 1.8}));
    EXPECT_TRUE(scene.SegmentClear({0, 2, 1.6}, {30, 2, 1.8}));  // beside it
  }
}

TEST(BulletScene, TheUavSphereCollidesWithAWallOnlyWithinItsRadius) {
  FurnitureBox box;
  box.center = {3, 3, 0.4};
  box.half_extents = {0.5, 0.5, 0.4};
  const BulletScene scene(Room(), {box});
  const double r = 0.3;
  EXPECT_TRUE(scene.SphereCollides({6 - 0.29, 2, 1.2}, r));
  EXPECT_FALSE(scene.SphereCollides({6 - 0.31, 2, 1.2}, r));
  EXPECT_TRUE(scene.SphereCollides({6 + 0.29, 2, 1.2}, r));  // a wall has two sides
  EXPECT_FALSE(scene.SphereCollides({6 + 0.31, 2, 1.2}, r));
  EXPECT_TRUE(scene.SphereCollides({3, 3, 0.8 + 0.29}, r));  // on the box
  EXPECT_FALSE(scene.SphereCollides({3, 3, 0.8 + 0.31}, r));
  EXPECT_TRUE(scene.SphereCollides({1.5, 1.5, 0.29}, r));  // on the floor
  EXPECT_FALSE(scene.SphereCollides({1.5, 1.5, 1.2}, r));
}

TEST(BulletScene, GroundBelowFindsTheFloorUnderAPoint) {
  TriangleMesh mesh;
  AddFloor(mesh, 0, 6, -1, 1, 0.05, Bumps, [](const Vector3f& p) { return p.x() < 5; });
  const BulletScene scene(mesh, {});
  const std::optional<double> ground = scene.GroundBelow({2.02, 0.03, 1}, 2);
  ASSERT_TRUE(ground.has_value());
  EXPECT_NEAR(*ground, Bumps(2.02, 0.03), 1e-3);
  EXPECT_GT(*ground, 0.03);                                           // on the bump
  EXPECT_FALSE(scene.GroundBelow({2.02, 0.03, 1}, 0.9).has_value());  // too far down
  EXPECT_FALSE(scene.GroundBelow({5.5, 0, 1}, 5).has_value());        // no floor there
  // Feet standing on the floor find it.
  const std::optional<double> underfoot = scene.GroundBelow({1, 0.5, 0}, 0.1);
  ASSERT_TRUE(underfoot.has_value());
  EXPECT_NEAR(*underfoot, 0, 1e-4);
}

TEST(BulletScene, TheCapsuleStopsAtAWall) {
  const BulletScene scene(Room(), {});
  const std::vector<Vector3d> path = Walk(scene, {3, 3, 0}, {8, 3}, 40);
  const Vector3d end = path.back();
  EXPECT_GE(6 - end.x(), kPerson.radius - kSkinTolerance);
  EXPECT_LE(6 - end.x(), kPerson.radius + 0.02);  // it got there
  EXPECT_NEAR(end.y(), 3, 1e-3);
  EXPECT_NEAR(end.z(), 0, 0.005);
  for (const Vector3d& feet : path) EXPECT_LE(feet.x(), 6 - kPerson.radius + kSkinTolerance);
}

TEST(BulletScene, TheCapsuleSlidesAlongAWallItWalksIntoAtAnAngle) {
  const BulletScene scene(Room(), {});
  Vector3d feet(5.5, 1, 0);
  double progress = 0;
  for (int i = 0; i < 20; ++i) {
    const Vector2d target = feet.head<2>() + Vector2d(0.1, 0.1);  // 45 degrees into the east wall
    const Vector3d next = scene.WalkCapsule(feet, target, kPerson);
    EXPECT_LE(next.x(), 6 - kPerson.radius + kSkinTolerance);
    progress += next.y() - feet.y();
    feet = next;
  }
  // Along the wall it keeps all of the wanted motion's component.
  EXPECT_GT(progress, 0.9 * 20 * 0.1);
  EXPECT_NEAR(feet.x(), 6 - kPerson.radius, 0.02);
}

TEST(BulletScene, TheCapsuleStaysOutOfACornerAndOutOfFurniture) {
  FurnitureBox cupboard;
  cupboard.center = {2, 4, 0.6};
  cupboard.half_extents = {0.3, 0.6, 0.6};
  cupboard.yaw = 0.3;
  const BulletScene scene(Room(), {cupboard});
  for (const Vector3d& feet : Walk(scene, {4, 4, 0}, {8, 8}, 40)) {  // into the north-east corner
    ASSERT_LE(feet.x(), 6 - kPerson.radius + kSkinTolerance);
    ASSERT_LE(feet.y(), 6 - kPerson.radius + kSkinTolerance);
  }
  // Into the cupboard's turned face: it slides off it, never nearer than
  // its radius to the cupboard's footprint.
  const Eigen::Rotation2Dd to_cupboard(-cupboard.yaw);
  double nearest = 1e9;
  for (const Vector3d& feet : Walk(scene, {4, 4, 0}, {0.5, 4}, 40)) {
    const Vector2d local = to_cupboard * Vector2d(feet.head<2>() - cupboard.center.head<2>());
    const Vector2d outside =
        (local.cwiseAbs() - cupboard.half_extents.head<2>()).cwiseMax(Vector2d::Zero());
    nearest = std::min(nearest, outside.norm());
  }
  EXPECT_GE(nearest, kPerson.radius - kSkinTolerance);
  EXPECT_LE(nearest, kPerson.radius + 0.02);  // it got there
}

TEST(BulletScene, TheCapsuleNeitherPassesThroughNorSticksToANoisyThinWall) {
  TriangleMesh mesh;
  AddFloor(mesh, -1, 6, -5, 5, 0.5, Flat);
  // A single sheet at x = 3, every vertex moved up to 3 cm either way.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-0.03f, 0.03f);
  AddSheet(mesh, 100, 25, [&](double s, double t) {
    return Vector3f(3.0f + noise(rng), float(-5 + 10 * s), float(2.5 * t));
  });
  const BulletScene scene(mesh, {});

  const std::vector<Vector3d> straight = Walk(scene, {1, -2, 0}, {5, -2}, 40);
  for (const Vector3d& feet : straight) {
    EXPECT_LE(feet.x(), 3.03 - kPerson.radius + kSkinTolerance);
  }
  EXPECT_GT(straight.back().x(), 2.97 - kPerson.radius - 0.03);  // it got there

  Vector3d feet(2.5, -3, 0);
  for (int i = 0; i < 30; ++i) {
    feet = scene.WalkCapsule(feet, feet.head<2>() + Vector2d(0.1, 0.1), kPerson);
    ASSERT_LE(feet.x(), 3.03 - kPerson.radius + kSkinTolerance);
  }
  EXPECT_GT(feet.y(), -3 + 0.6 * 30 * 0.1);  // it slid along, if less freely than on a plane
}

TEST(BulletScene, TheCapsuleClimbsSmallBumpsWithItsFeetOnTheFloor) {
  TriangleMesh mesh;
  AddFloor(mesh, 0, 6, -1, 1, 0.05, Bumps);
  const BulletScene scene(mesh, {});
  const std::vector<Vector3d> path = Walk(scene, {0.5, 0, 0}, {5.5, 0}, 60);
  double highest = 0;
  for (const Vector3d& feet : path) {
    EXPECT_NEAR(feet.z(), Bumps(feet.x(), feet.y()), 0.01) << "at x = " << feet.x();
    highest = std::max(highest, feet.z());
  }
  EXPECT_NEAR(path.back().x(), 5.5, 1e-6);
  EXPECT_GT(highest, 0.035);  // it went over the tops
}

TEST(BulletScene, TheCapsuleClimbsAKerbButNotAHalfMetreStep) {
  const BulletScene kerb(Step(0.10), {});
  const Vector3d up = Walk(kerb, {1, 0, 0}, {5, 0}, 50).back();
  EXPECT_NEAR(up.x(), 5, 1e-6);
  EXPECT_NEAR(up.z(), 0.10, 0.01);

  const BulletScene wall(Step(0.5), {});
  const Vector3d stopped = Walk(wall, {1, 0, 0}, {5, 0}, 50).back();
  EXPECT_GE(3 - stopped.x(), kPerson.radius - kSkinTolerance);
  EXPECT_LE(3 - stopped.x(), kPerson.radius + 0.02);
  EXPECT_NEAR(stopped.z(), 0, 0.005);
}

TEST(BulletScene, TheCapsuleWalksUnderABeamAboveItsHeadButNotUnderALowerOne) {
  for (const double beam : {1.8, 1.6}) {
    TriangleMesh mesh;
    AddFloor(mesh, -1, 6, -2, 2, 0.25, Flat);
    AddFloor(mesh, 2, 3, -2, 2, 0.25, [&](double, double) { return beam; });  // a slab
    const BulletScene scene(mesh, {});
    const Vector3d end = Walk(scene, {0.5, 0, 0}, {4.5, 0}, 50).back();
    if (beam > kPerson.height) {
      EXPECT_NEAR(end.x(), 4.5, 1e-6) << "beam at " << beam;
    } else {
      EXPECT_NEAR(end.x(), 2 - kPerson.radius, 0.02) << "beam at " << beam;
    }
    EXPECT_NEAR(end.z(), 0, 0.005);
  }
}

TEST(BulletScene, TheCapsulePassesThroughTheDoorButNotTheWallBesideIt) {
  const BulletScene scene(Room(), {});
  const Vector3d out = Walk(scene, {3, 3, 0}, {3, -2}, 60).back();
  EXPECT_NEAR(out.y(), -2, 1e-6);
  const Vector3d blocked = Walk(scene, {1.5, 3, 0}, {1.5, -2}, 60).back();
  EXPECT_GE(blocked.y(), kPerson.radius - kSkinTolerance);
  EXPECT_LE(blocked.y(), kPerson.radius + 0.02);
}

// A floor with a hole over x in (3, 4), |y| < 1, and under it, if depth is
// given, the floor of a pit that deep.
TriangleMesh Hole(std::optional<double> depth) {
  TriangleMesh mesh;
  AddFloor(mesh, -1, 7, -2, 2, 0.25, Flat,
           [](const Vector3f& p) { return !(p.x() > 3 && p.x() < 4 && std::abs(p.y()) < 1); });
  if (depth) AddFloor(mesh, 2.5, 4.5, -1.5, 1.5, 0.25, [&](double, double) { return -*depth; });
  return mesh;
}

TEST(BulletScene, TheCapsuleDoesNotWalkIntoAHoleInTheFloor) {
  for (const std::optional<double> depth : {std::optional<double>(), std::optional<double>(0.5)}) {
    const BulletScene scene(Hole(depth), {});
    const std::vector<Vector3d> path = Walk(scene, {1, 0, 0}, {6, 0}, 60);
    const Vector3d end = path.back();
    // The axis stops at the edge: its foot still on the floor.
    EXPECT_LE(end.x(), 3.06);
    EXPECT_GE(end.x(), 2.9);
    for (const Vector3d& feet : path) EXPECT_NEAR(feet.z(), 0, 0.01);
    // Beside the hole the floor goes on.
    EXPECT_NEAR(Walk(scene, {1, 1.5, 0}, {6, 1.5}, 60).back().x(), 6, 1e-6);
  }
}

TEST(BulletScene, TheCapsuleStepsDownIntoAShallowPit) {
  const BulletScene scene(Hole(0.2), {});  // deeper than a step, within two
  const std::vector<Vector3d> path = Walk(scene, {1, 0, 0}, {3.5, 0}, 40);
  EXPECT_NEAR(path.back().x(), 3.5, 1e-6);
  EXPECT_NEAR(path.back().z(), -0.2, 0.01);
}

TEST(BulletScene, TheSameWalkGivesTheSameSteps) {
  const BulletScene scene(Room(), {});
  const std::vector<Vector3d> first = Walk(scene, {1, 1, 0}, {7, 5}, 80);
  const std::vector<Vector3d> second = Walk(scene, {1, 1, 0}, {7, 5}, 80);
  ASSERT_EQ(first.size(), second.size());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], second[i]) << "step " << i;
}

TEST(BulletScene, AnUnfitCapsuleOrSphereThrows) {
  const BulletScene scene(Room(), {});
  CapsuleParams squat;
  squat.height = 0.4;
  EXPECT_THROW(scene.WalkCapsule({1, 1, 0}, {1.1, 1}, squat), std::invalid_argument);
  CapsuleParams flat_footed;
  flat_footed.step_height = 0;
  EXPECT_THROW(scene.WalkCapsule({1, 1, 0}, {1.1, 1}, flat_footed), std::invalid_argument);
  EXPECT_THROW(scene.SphereCollides({1, 1, 1}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
