#include "engine/render/mesh_building.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/engine/render/mesh_checks.h"

namespace evacsim::engine {
namespace {

using testing::AreaNormal;
using testing::Centroid;
using testing::IndicesInRange;
using testing::OpenOrMisorientedEdges;
using testing::SignedVolume;
using testing::SmallestArea;
using testing::TriangleCount;

const TriangleMesh::Color kRed = {200, 10, 10};
constexpr double kPi = 3.14159265358979;

// Sound, closed and wound outwards; the primitives are convex and centred,
// so each face's normal also points away from the origin.
void ExpectClosedConvexAboutOrigin(const TriangleMesh& m) {
  ASSERT_TRUE(IndicesInRange(m));
  EXPECT_EQ(m.colors.size(), m.vertices.size());
  EXPECT_GT(SmallestArea(m), 1e-8);
  EXPECT_EQ(OpenOrMisorientedEdges(m), 0);
  EXPECT_GT(SignedVolume(m), 0.0);
  for (int t = 0; t < TriangleCount(m); ++t)
    EXPECT_GT(AreaNormal(m, t).dot(Centroid(m, t)), 0.0f) << "triangle " << t << " faces inwards";
}

TEST(MeshBuilding, BoxIsClosedOutwardAndOfItsVolume) {
  const TriangleMesh box = Box({0.3f, 0.2f, 0.1f}, kRed);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(TriangleCount(box), 12);
  ExpectClosedConvexAboutOrigin(box);
  EXPECT_NEAR(SignedVolume(box), 8 * 0.3 * 0.2 * 0.1, 1e-6);
  EXPECT_TRUE(box.Bounds().max().isApprox(Eigen::Vector3f(0.3f, 0.2f, 0.1f)));
  EXPECT_TRUE(box.Bounds().min().isApprox(Eigen::Vector3f(-0.3f, -0.2f, -0.1f)));
  for (const TriangleMesh::Color& c : box.colors) EXPECT_EQ(c, kRed);
}

TEST(MeshBuilding, PrismIsClosedOutwardAndOfItsVolume) {
  for (int sides : {3, 8, 16}) {
    SCOPED_TRACE(sides);
    const TriangleMesh prism = Prism(0.06f, 0.01f, sides, kRed);
    EXPECT_EQ(TriangleCount(prism), 4 * sides);
    ExpectClosedConvexAboutOrigin(prism);
    const double area = 0.5 * sides * 0.06 * 0.06 * std::sin(2 * kPi / sides);
    EXPECT_NEAR(SignedVolume(prism), area * 0.01, 1e-7);
    EXPECT_NEAR(prism.Bounds().max().z(), 0.005f, 1e-7f);
    EXPECT_NEAR(prism.Bounds().min().z(), -0.005f, 1e-7f);
    EXPECT_NEAR(prism.Bounds().max().x(), 0.06f, 1e-7f);
  }
}

TEST(MeshBuilding, SphereIsClosedOutwardNearlyRoundWithExactPoles) {
  for (auto [rings, segments] : {std::pair{2, 3}, std::pair{8, 12}, std::pair{16, 24}}) {
    SCOPED_TRACE(::testing::Message() << rings << " x " << segments);
    const TriangleMesh sphere = Sphere(0.11f, rings, segments, kRed);
    EXPECT_EQ(TriangleCount(sphere), 2 * segments * (rings - 1));
    ExpectClosedConvexAboutOrigin(sphere);
    for (const Eigen::Vector3f& v : sphere.vertices) EXPECT_NEAR(v.norm(), 0.11f, 1e-6f);
    EXPECT_FLOAT_EQ(sphere.Bounds().max().z(), 0.11f);
    EXPECT_FLOAT_EQ(sphere.Bounds().min().z(), -0.11f);
  }
  // Inscribed, so a little smaller than the sphere, the more so the coarser.
  const double ball = 4.0 / 3.0 * kPi * std::pow(0.11, 3);
  EXPECT_GT(SignedVolume(Sphere(0.11f, 8, 12, kRed)), 0.85 * ball);
  EXPECT_LT(SignedVolume(Sphere(0.11f, 8, 12, kRed)), ball);
}

TEST(MeshBuilding, AppendTransformedMovesThePartAndOffsetsItsIndices) {
  TriangleMesh out = Prism(0.1f, 0.2f, 6, kRed);
  const std::size_t first_vertices = out.vertices.size();
  const int first_triangles = TriangleCount(out);
  const TriangleMesh::Color blue = {0, 0, 255};
  const TriangleMesh box = Box({0.5f, 0.1f, 0.05f}, blue);
  const Eigen::Isometry3f pose = Eigen::Translation3f(2.0f, -1.0f, 0.5f) *
                                 Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized());
  AppendTransformed(box, pose, &out);

  ASSERT_EQ(out.vertices.size(), first_vertices + 8);
  ASSERT_EQ(TriangleCount(out), first_triangles + 12);
  ASSERT_EQ(out.colors.size(), out.vertices.size());
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_TRUE(out.vertices[first_vertices + i].isApprox(pose * box.vertices[i], 1e-6f));
    EXPECT_EQ(out.colors[first_vertices + i], blue);
  }
  for (int t = 0; t < 12; ++t)
    EXPECT_EQ(out.triangles[first_triangles + t],
              box.triangles[t] + Eigen::Vector3i::Constant(int(first_vertices)));
  EXPECT_EQ(out.colors[0], kRed);
  // A rigid move keeps both parts closed, outward and of their volumes.
  EXPECT_EQ(OpenOrMisorientedEdges(out), 0);
  EXPECT_NEAR(SignedVolume(out), SignedVolume(Prism(0.1f, 0.2f, 6, kRed)) + SignedVolume(box),
              1e-5);
}

TEST(MeshBuilding, AppendTransformedPaintsAColourlessPartWhite) {
  TriangleMesh out = Box({1, 1, 1}, kRed);
  TriangleMesh bare = Box({1, 1, 1}, kRed);
  bare.colors.clear();
  AppendTransformed(bare, Eigen::Isometry3f::Identity(), &out);
  ASSERT_EQ(out.colors.size(), 16u);
  EXPECT_EQ(out.colors[7], kRed);
  EXPECT_EQ(out.colors[8], (TriangleMesh::Color{255, 255, 255}));
}

TEST(MeshBuilding, AppendTransformedKeepsTheColoursOfThePartItStartsAMeshWith) {
  TriangleMesh out;
  AppendTransformed(Box({1, 1, 1}, kRed), Eigen::Isometry3f::Identity(), &out);
  ASSERT_EQ(out.colors.size(), 8u);
  for (const TriangleMesh::Color& c : out.colors) EXPECT_EQ(c, kRed);
}

TEST(MeshBuilding, PrimitivesRefuseBadSizes) {
  EXPECT_THROW(Box({0.1f, 0.0f, 0.1f}, kRed), std::invalid_argument);
  EXPECT_THROW(Prism(0.1f, 0.1f, 2, kRed), std::invalid_argument);
  EXPECT_THROW(Prism(-0.1f, 0.1f, 8, kRed), std::invalid_argument);
  EXPECT_THROW(Sphere(0.1f, 1, 8, kRed), std::invalid_argument);
  EXPECT_THROW(Sphere(NAN, 4, 8, kRed), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
