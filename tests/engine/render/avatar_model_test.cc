#include "engine/render/avatar_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "tests/engine/render/mesh_checks.h"

namespace evacsim::engine {
namespace {

using testing::IndicesInRange;
using testing::OpenOrMisorientedEdges;
using testing::SignedVolume;
using testing::SmallestArea;
using testing::TriangleCount;

constexpr float kPi = 3.14159265358979f;

AvatarPose Walking(float phase, float walking = 1.0f) {
  AvatarPose pose;
  pose.walk_phase = phase;
  pose.walking = walking;
  return pose;
}

// The mean and the lowest point of the vertices of one colour that pass `where`.
struct Part {
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  float lowest_z = 1e9f;
  int vertices = 0;
};
Part PartOf(const TriangleMesh& m, const TriangleMesh::Color& color,
            const std::function<bool(const Eigen::Vector3f&)>& where) {
  Part part;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if (m.colors[i] != color || !where(m.vertices[i])) continue;
    part.mean += m.vertices[i];
    part.lowest_z = std::fmin(part.lowest_z, m.vertices[i].z());
    ++part.vertices;
  }
  if (part.vertices > 0) part.mean /= float(part.vertices);
  return part;
}

bool Left(const Eigen::Vector3f& v) {
  return v.y() > 0.0f;
}

TEST(AvatarModel, IsSoundClosedAndOutwardStandingAndWalking) {
  for (const AvatarPose& pose : {AvatarPose{}, Walking(0.3f), Walking(2.0f, 0.5f)}) {
    const TriangleMesh avatar = AvatarModel(pose);
    ASSERT_TRUE(IndicesInRange(avatar));
    EXPECT_EQ(avatar.colors.size(), avatar.vertices.size());
    EXPECT_GT(SmallestArea(avatar), 1e-6);
    EXPECT_EQ(OpenOrMisorientedEdges(avatar), 0);
    EXPECT_GT(SignedVolume(avatar), 0.0);
  }
  const TriangleMesh avatar = AvatarModel({});
  std::printf("Avatar: %zu vertices, %d triangles\n", avatar.vertices.size(),
              TriangleCount(avatar));
}

TEST(AvatarModel, StandsItsHeightOnTheGroundFacingForward) {
  for (float height : {1.75f, 1.5f, 1.9f}) {
    SCOPED_TRACE(height);
    AvatarParams p;
    p.height_m = height;
    const TriangleMesh avatar = AvatarModel({}, p);
    const Eigen::AlignedBox3f box = avatar.Bounds();
    EXPECT_NEAR(box.max().z(), height, 0.02f);
    EXPECT_NEAR(box.min().z(), 0.0f, 0.001f);
    // Both soles on the ground, and nothing else as low.
    EXPECT_NEAR(PartOf(avatar, p.shoes, Left).lowest_z, 0.0f, 0.001f);
    EXPECT_NEAR(PartOf(avatar, p.shoes, [](auto& v) { return !Left(v); }).lowest_z, 0.0f, 0.001f);
    EXPECT_GT(PartOf(avatar, p.trousers, [](auto&) { return true; }).lowest_z, 0.02f * height);
    // Shoulders with arms: about a quarter to a third of the height wide, thinner front to back.
    const float k = height / 1.75f;
    EXPECT_GT(box.sizes().y(), 0.4f * k);
    EXPECT_LT(box.sizes().y(), 0.65f * k);
    EXPECT_LT(box.sizes().x(), 0.45f * k);
    // Origin between the feet; the toes point forward.
    EXPECT_NEAR(box.center().y(), 0.0f, 1e-4f);
    const Part left_foot = PartOf(avatar, p.shoes, Left);
    EXPECT_GT(left_foot.mean.x(), 0.02f);
    EXPECT_LT(left_foot.mean.x(), 0.15f);
    EXPECT_GT(left_foot.mean.y(), 0.04f * k);
  }
}

TEST(AvatarModel, TheLegsSwingWithThePhase) {
  const AvatarParams p;
  const Part forward = PartOf(AvatarModel(Walking(kPi / 2), p), p.shoes, Left);
  const Part back = PartOf(AvatarModel(Walking(3 * kPi / 2), p), p.shoes, Left);
  EXPECT_GT(forward.mean.x(), 0.1f);
  EXPECT_LT(back.mean.x(), -0.1f);
  EXPECT_GT(forward.mean.x() - back.mean.x(), 0.3f);
  // Half the amplitude, about half the stride.
  const Part half = PartOf(AvatarModel(Walking(kPi / 2, 0.5f), p), p.shoes, Left);
  EXPECT_LT(half.mean.x(), forward.mean.x() - 0.1f);
  EXPECT_GT(half.mean.x(), 0.05f);
}

TEST(AvatarModel, EachArmSwingsOppositeToTheLegOnItsSide) {
  const AvatarParams p;
  // The left forearm and hand: skin on the left below the shoulders.
  const auto left_hand = [](const Eigen::Vector3f& v) { return Left(v) && v.z() < 1.2f; };
  const Part leg_forward = PartOf(AvatarModel(Walking(kPi / 2), p), p.skin, left_hand);
  const Part leg_back = PartOf(AvatarModel(Walking(3 * kPi / 2), p), p.skin, left_hand);
  ASSERT_GT(leg_forward.vertices, 0);
  EXPECT_LT(leg_forward.mean.x(), leg_back.mean.x() - 0.2f);
}

TEST(AvatarModel, WalkingFeetStayOnTheGround) {
  const AvatarParams p;
  for (float phase = 0.0f; phase < 2 * kPi; phase += 0.5f) {
    SCOPED_TRACE(phase);
    const TriangleMesh avatar = AvatarModel(Walking(phase), p);
    EXPECT_NEAR(avatar.Bounds().min().z(), 0.0f, 0.001f);
    EXPECT_NEAR(PartOf(avatar, p.shoes, [](auto&) { return true; }).lowest_z, 0.0f, 0.001f);
    EXPECT_GT(avatar.Bounds().max().z(), p.height_m - 0.15f);  // lowered by the stride, a little
  }
}

TEST(AvatarModel, StandingDoesNotDependOnThePhase) {
  const TriangleMesh reference = AvatarModel(Walking(0.0f, 0.0f));
  for (float phase : {1.0f, kPi / 2, 3 * kPi / 2, 5.0f}) {
    const TriangleMesh other = AvatarModel(Walking(phase, 0.0f));
    ASSERT_EQ(other.vertices.size(), reference.vertices.size());
    for (std::size_t i = 0; i < other.vertices.size(); ++i)
      ASSERT_TRUE(other.vertices[i].isApprox(reference.vertices[i], 1e-6f)) << phase << " " << i;
  }
  // While a walking figure does.
  EXPECT_FALSE(
      AvatarModel(Walking(1.0f)).vertices[0].isApprox(AvatarModel(Walking(4.0f)).vertices[0]));
}

TEST(AvatarModel, RefusesAnAmplitudeOutOfRangeAndANonPositiveHeight) {
  EXPECT_THROW(AvatarModel(Walking(0.0f, 1.5f)), std::invalid_argument);
  EXPECT_THROW(AvatarModel(Walking(NAN, 0.5f)), std::invalid_argument);
  AvatarParams p;
  p.height_m = 0.0f;
  EXPECT_THROW(AvatarModel({}, p), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
