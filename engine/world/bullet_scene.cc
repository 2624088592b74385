#include "engine/world/bullet_scene.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace evacsim::engine {
namespace {

// How far the capsule keeps from what it slides along or lifts into: the
// next sweep then starts clear of it, where Bullet's sweeps are reliable.
constexpr double kSkin = 0.005;
// Collide-and-slide rounds per step: a corner takes two; more would only
// jitter in a crevice.
constexpr int kSlideRounds = 4;
// The foot that looks for ground under the capsule's axis: wider than a ray,
// so a crack in a scanned floor is not a void; narrow, so a person at the
// edge of a hole does not lean out over it.
constexpr double kFootRadius = 0.05;
// Under an overhang between the head and the head lifted by a step (a door
// lintel) the capsule walks lifted only this much, clearing a flat floor.
constexpr double kLowLift = 2 * kSkin;
// Bullet's quantized BVH keeps a triangle's index in 21 bits.
constexpr int kTrianglesPerPart = 1 << 20;
// Box edges are rounded by the margin; a centimetre keeps GJK robust
// without rounding the furniture visibly.
constexpr btScalar kBoxMargin = 0.01;

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d ToEigen(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btTransform At(const Eigen::Vector3d& p) {
  return btTransform(btQuaternion::getIdentity(), ToBt(p));
}

// Stops at the first hit rather than the closest: sight only asks whether
// anything is in the way. Returning 0 makes the mesh's triangle callback
// reject every later triangle, and a closest fraction of 0 makes
// btCollisionWorld::rayTest skip the remaining objects.
struct AnyHit : btCollisionWorld::RayResultCallback {
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& hit, bool) override {
    m_collisionObject = hit.m_collisionObject;
    m_closestHitFraction = 0;
    return 0;
  }
};

// A sweep's closest hit among the surfaces the shape moves into. Those it
// touches and moves away from or along (the floor under a lifting capsule,
// the wall it slides by) are not in its way; Bullet's casters drop most of
// them already, this makes sure of it.
struct BlockingHit : btCollisionWorld::ConvexResultCallback {
  explicit BlockingHit(const btVector3& m) : motion(m) {}
  btScalar addSingleResult(btCollisionWorld::LocalConvexResult& hit,
                           bool normal_in_world) override {
    const btVector3 n = normal_in_world ? hit.m_hitNormalLocal
                                        : hit.m_hitCollisionObject->getWorldTransform().getBasis() *
                                              hit.m_hitNormalLocal;
    if (n.dot(motion) >= 0) return m_closestHitFraction;
    m_closestHitFraction = hit.m_hitFraction;
    normal = n;
    return hit.m_hitFraction;
  }
  btVector3 motion;
  btVector3 normal{0, 0, 0};
};

struct Overlap : btCollisionWorld::ContactResultCallback {
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    // Bullet reports points down to m_closestDistanceThreshold (0 here);
    // grazing at distance 0 is not overlapping.
    if (point.getDistance() < 0) overlaps = true;
    return 0;
  }
  bool overlaps = false;
};

void CheckMesh(const TriangleMesh& mesh) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument("bullet scene: the mesh is empty");
  }
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("bullet scene: a vertex is not finite");
  }
  const int n = int(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      throw std::invalid_argument("bullet scene: a triangle indexes a vertex out of range (" +
                                  std::to_string(n) + " vertices)");
    }
  }
}

void CheckCapsule(const CapsuleParams& c) {
  // A step height of 0 would leave no depth to look for ground in.
  if (!(c.radius > 0) || !(c.height >= 2 * c.radius) || !(c.step_height > 0)) {
    throw std::invalid_argument(
        "bullet scene: a capsule needs radius > 0, height >= 2 radius and step height > 0");
  }
}

}  // namespace

class BulletScene::Impl {
 public:
  Impl(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture);
  ~Impl() {
    // The world removes its objects' broadphase proxies: it goes first.
    world_.reset();
  }

  // Bullet walks every BVH node a ray crosses, whatever it has hit, so a
  // long sight line is cast in pieces from its start and stops at the first
  // piece that hits: most blocked lines are blocked near one end. Each piece
  // reaches a centimetre into the next, as a ray that ends on a surface does
  // not see it.
  bool SegmentClear(const btVector3& a, const btVector3& b) const {
    constexpr btScalar kPieceM = 4.0, kOverlapM = 0.01;
    const btScalar length = (b - a).length();
    const btVector3 dir = (b - a) / length;
    for (btScalar s = 0; s < length; s += kPieceM) {
      const btVector3 from = a + dir * s;
      const btVector3 to = s + kPieceM >= length ? b : a + dir * (s + kPieceM + kOverlapM);
      AnyHit hit;
      world_->rayTest(from, to, hit);
      if (hit.hasHit()) return false;
    }
    return true;
  }
  std::optional<double> FirstHitZ(const btVector3& a, const btVector3& b) const {
    btCollisionWorld::ClosestRayResultCallback hit(a, b);
    world_->rayTest(a, b, hit);
    if (!hit.hasHit()) return std::nullopt;
    return double(hit.m_hitPointWorld.z());
  }
  bool SphereCollides(const Eigen::Vector3d& c, double r) const;
  // The fraction of from -> to the shape moves before something blocks it
  // (1 if nothing does), and the blocking surface's normal.
  double Sweep(const btConvexShape& shape, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
               Eigen::Vector3d* normal = nullptr) const;
  // The capsule centre after collide-and-slide along the horizontal motion.
  Eigen::Vector3d Slide(const btConvexShape& body, Eigen::Vector3d centre,
                        Eigen::Vector3d motion) const;

 private:
  void AddMesh(const TriangleMesh& mesh);
  void AddBox(const FurnitureBox& box);

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  // The BVH reads the mesh in place, so the scene keeps its own copy.
  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::unique_ptr<btTriangleIndexVertexArray> mesh_arrays_;
  std::unique_ptr<btBvhTriangleMeshShape> mesh_shape_;
  std::vector<std::unique_ptr<btBoxShape>> box_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  // Held by pointer, so the const queries may call contactTest, which Bullet
  // does not mark const though it leaves the world as it was (no
  // `mutable` needed: a unique_ptr's constness is not the world's).
  std::unique_ptr<btCollisionWorld> world_;
};

BulletScene::Impl::Impl(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture)
    : vertices_(mesh.vertices), triangles_(mesh.triangles) {
  world_ = std::make_unique<btCollisionWorld>(&dispatcher_, &broadphase_, &config_);
  AddMesh(mesh);
  for (const FurnitureBox& box : furniture) AddBox(box);
}

void BulletScene::Impl::AddMesh(const TriangleMesh& mesh) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed vertices");
  static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "packed triangles");
  mesh_arrays_ = std::make_unique<btTriangleIndexVertexArray>();
  for (size_t first = 0; first < triangles_.size(); first += kTrianglesPerPart) {
    btIndexedMesh part;
    part.m_numTriangles = int(std::min(triangles_.size() - first, size_t(kTrianglesPerPart)));
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(triangles_[first].data());
    part.m_triangleIndexStride = sizeof(Eigen::Vector3i);
    part.m_numVertices = int(vertices_.size());
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(vertices_.front().data());
    part.m_vertexStride = sizeof(Eigen::Vector3f);
    part.m_vertexType = PHY_FLOAT;
    mesh_arrays_->addIndexedMesh(part, PHY_INTEGER);
  }
  // Given the bounds, Bullet skips its six passes over every triangle to
  // find them.
  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  mesh_arrays_->setPremadeAabb(ToBt(bounds.min().cast<double>()),
                               ToBt(bounds.max().cast<double>()));
  mesh_shape_ = std::make_unique<btBvhTriangleMeshShape>(mesh_arrays_.get(), true, true);
  auto object = std::make_unique<btCollisionObject>();
  object->setCollisionShape(mesh_shape_.get());
  object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  world_->addCollisionObject(object.get());
  objects_.push_back(std::move(object));
}

void BulletScene::Impl::AddBox(const FurnitureBox& box) {
  if (!(box.half_extents.array() > 0).all()) {
    throw std::invalid_argument("bullet scene: a furniture box needs positive half extents");
  }
  auto shape = std::make_unique<btBoxShape>(ToBt(box.half_extents));
  shape->setMargin(std::min(kBoxMargin, btScalar(box.half_extents.minCoeff() / 2)));
  auto object = std::make_unique<btCollisionObject>();
  object->setCollisionShape(shape.get());
  object->setWorldTransform(
      btTransform(btQuaternion(btVector3(0, 0, 1), btScalar(box.yaw)), ToBt(box.center)));
  object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  world_->addCollisionObject(object.get());
  box_shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(object));
}

bool BulletScene::Impl::SphereCollides(const Eigen::Vector3d& c, double r) const {
  btSphereShape sphere{btScalar(r)};
  btCollisionObject probe;
  probe.setCollisionShape(&sphere);
  probe.setWorldTransform(At(c));
  Overlap overlap;
  world_->contactTest(&probe, overlap);
  return overlap.overlaps;
}

double BulletScene::Impl::Sweep(const btConvexShape& shape, const Eigen::Vector3d& from,
                                const Eigen::Vector3d& to, Eigen::Vector3d* normal) const {
  BlockingHit hit(ToBt(to - from));
  world_->convexSweepTest(&shape, At(from), At(to), hit);
  if (normal) *normal = ToEigen(hit.normal);
  return hit.hasHit() ? double(hit.m_closestHitFraction) : 1.0;
}

Eigen::Vector3d BulletScene::Impl::Slide(const btConvexShape& body, Eigen::Vector3d centre,
                                         Eigen::Vector3d motion) const {
  const Eigen::Vector3d wanted = motion;
  for (int round = 0; round < kSlideRounds && motion.norm() > 1e-6; ++round) {
    Eigen::Vector3d normal;
    const double fraction = Sweep(body, centre, centre + motion, &normal);
    if (fraction >= 1) return centre + motion;
    // Stop a skin short of the hit, along the motion, so that the capsule
    // never ends inside what it hit.
    const double length = motion.norm();
    centre += motion * (std::max(0.0, fraction * length - kSkin) / length);
    // Slide the rest along the obstacle, horizontally: a hit on a step's edge
    // has a normal tilted up, which would otherwise lift the capsule.
    Eigen::Vector3d n(normal.x(), normal.y(), 0);
    if (n.norm() < 1e-6) break;
    n.normalize();
    motion *= 1 - fraction;
    motion -= n * motion.dot(n);
    // Pushed back into where it came from (a corner): stop here.
    if (motion.dot(wanted) <= 0) break;
  }
  return centre;
}

BulletScene::BulletScene(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture) {
  CheckMesh(mesh);
  impl_ = std::make_unique<Impl>(mesh, furniture);
}

BulletScene::~BulletScene() = default;
BulletScene::BulletScene(BulletScene&&) noexcept = default;
BulletScene& BulletScene::operator=(BulletScene&&) noexcept = default;

bool BulletScene::SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (a == b) return true;
  return impl_->SegmentClear(ToBt(a), ToBt(b));
}

bool BulletScene::SphereCollides(const Eigen::Vector3d& c, double r) const {
  if (!(r > 0)) throw std::invalid_argument("bullet scene: a sphere needs a radius > 0");
  return impl_->SphereCollides(c, r);
}

std::optional<double> BulletScene::GroundBelow(const Eigen::Vector3d& p, double max_drop) const {
  // A ray that starts on a plane does not hit it: start a hair above.
  constexpr double kAbove = 1e-3;
  const Eigen::Vector3d from = p + Eigen::Vector3d::UnitZ() * kAbove;
  const Eigen::Vector3d to = p - Eigen::Vector3d::UnitZ() * std::max(0.0, max_drop);
  return impl_->FirstHitZ(ToBt(from), ToBt(to));
}

// Lift by the step height, slide horizontally, then drop back onto the
// ground: what the lift clears (bumps, kerbs) is climbed, what it does not
// (walls, high steps) is slid along.
Eigen::Vector3d BulletScene::WalkCapsule(const Eigen::Vector3d& feet, const Eigen::Vector2d& target,
                                         const CapsuleParams& capsule) const {
  CheckCapsule(capsule);
  const double r = capsule.radius, step = capsule.step_height;
  btCapsuleShapeZ body(btScalar(r), btScalar(capsule.height - 2 * r));
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d to_centre = up * (capsule.height / 2);

  // Lift, less under a low ceiling.
  const Eigen::Vector3d start = feet + to_centre;
  const double lift_fraction = impl_->Sweep(body, start, start + up * step);
  const double lift = lift_fraction >= 1 ? step : std::max(0.0, lift_fraction * step - kSkin);
  const Eigen::Vector3d lifted = start + up * lift;

  const Eigen::Vector3d motion(target.x() - feet.x(), target.y() - feet.y(), 0);
  Eigen::Vector3d moved = impl_->Slide(body, lifted, motion);
  const auto progress = [&](const Eigen::Vector3d& c) { return (c - start).dot(motion); };
  if (progress(moved) < motion.squaredNorm() && lift > kLowLift) {
    const Eigen::Vector3d low = impl_->Slide(body, start + up * kLowLift, motion);
    if (progress(low) > progress(moved)) moved = low;
  }

  // Ground under the axis within 2 steps below the old feet, else a void.
  const double drop = moved.z() - start.z() + 2 * step;
  const double foot = std::min(kFootRadius, r);
  btSphereShape foot_shape{btScalar(foot)};
  const Eigen::Vector3d foot_centre = moved - to_centre + up * foot;
  if (impl_->Sweep(foot_shape, foot_centre, foot_centre - up * drop) >= 1) return feet;
  // The capsule comes to rest on the ground; no skin, as the next step lifts
  // away from it.
  const double fall = impl_->Sweep(body, moved, moved - up * drop);
  if (fall >= 1) return feet;
  return moved - up * (fall * drop) - to_centre;
}

}  // namespace evacsim::engine
