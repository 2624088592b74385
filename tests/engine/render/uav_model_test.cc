#include "engine/render/uav_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tests/engine/render/mesh_checks.h"

namespace evacsim::engine {
namespace {

using testing::Centroid;
using testing::FaceColor;
using testing::IndicesInRange;
using testing::OpenOrMisorientedEdges;
using testing::SignedVolume;
using testing::SmallestArea;
using testing::TriangleCount;
using testing::UnitNormal;

// The colour of the highest upward-facing triangle whose centre lies within
// `radius` of `centre` in xy, beyond `inner`; nullptr when none or mixed.
const TriangleMesh::Color* TopColorNear(const TriangleMesh& m, const Eigen::Vector2f& centre,
                                        float inner, float radius) {
  int best = -1;
  for (int t = 0; t < TriangleCount(m); ++t) {
    const Eigen::Vector3f c = Centroid(m, t);
    const float d = (c.head<2>() - centre).norm();
    if (UnitNormal(m, t).z() <= 0.9f || d > radius || d < inner) continue;
    if (best < 0 || c.z() > Centroid(m, best).z()) best = t;
  }
  return best < 0 ? nullptr : FaceColor(m, best);
}

TEST(UavModel, IsSoundClosedAndOutward) {
  const TriangleMesh uav = UavModel();
  ASSERT_TRUE(IndicesInRange(uav));
  EXPECT_EQ(uav.colors.size(), uav.vertices.size());
  EXPECT_GT(SmallestArea(uav), 1e-7);
  EXPECT_EQ(OpenOrMisorientedEdges(uav), 0);
  EXPECT_GT(SignedVolume(uav), 0.0);
  std::printf("UAV: %zu vertices, %d triangles\n", uav.vertices.size(), TriangleCount(uav));
}

TEST(UavModel, SpansItsParameterAndIsFlat) {
  for (float span : {0.5f, 0.8f, 0.3f}) {
    SCOPED_TRACE(span);
    UavModelParams p;
    p.span_m = span;
    const Eigen::AlignedBox3f box = UavModel(p).Bounds();
    EXPECT_NEAR(box.sizes().x(), span, 0.1f * span);
    EXPECT_NEAR(box.sizes().y(), span, 0.1f * span);
    EXPECT_LT(box.sizes().z(), 0.4f * span);
    EXPECT_GT(box.sizes().z(), 0.1f * span);
    // Centred on its body: symmetric in xy, the origin inside it in z.
    EXPECT_NEAR(box.center().x(), 0.0f, 1e-4f);
    EXPECT_NEAR(box.center().y(), 0.0f, 1e-4f);
    EXPECT_LT(box.min().z(), 0.0f);
    EXPECT_GT(box.max().z(), 0.0f);
  }
}

TEST(UavModel, TheBodyIsToppedWithTheMarkerColour) {
  for (TriangleMesh::Color marker : {TriangleMesh::Color{255, 100, 0}, {255, 0, 255}}) {
    UavModelParams p;
    p.marker = marker;
    const TriangleMesh uav = UavModel(p);
    const TriangleMesh::Color* top = TopColorNear(uav, {0, 0}, 0.0f, 0.06f);
    ASSERT_NE(top, nullptr);
    EXPECT_EQ(*top, marker);
  }
}

// The sides too: from the person's eye, a little below the UAV, the body's
// sides are most of the marker it shows.
TEST(UavModel, TheBodysSidesAreTheMarkerColour) {
  const UavModelParams p;
  const TriangleMesh uav = UavModel(p);
  int sides = 0;
  for (int t = 0; t < TriangleCount(uav); ++t) {
    const Eigen::Vector3f c = Centroid(uav, t);
    if (std::abs(UnitNormal(uav, t).z()) > 0.1f || c.head<2>().norm() > 0.105f) continue;
    // Not the arms' sides through the body (near z = 0), nor the legs below.
    if (std::abs(c.z()) < 0.01f || std::abs(c.z()) > 0.04f) continue;
    ++sides;
    const TriangleMesh::Color* colour = FaceColor(uav, t);
    ASSERT_NE(colour, nullptr);
    EXPECT_EQ(*colour, p.marker) << t;
  }
  EXPECT_GE(sides, 16);  // the octagon's eight quads
}

TEST(UavModel, TheFrontRotorsDifferInColourFromTheBackOnes) {
  const UavModelParams p;
  const TriangleMesh uav = UavModel(p);
  const float offset = 0.5f * (p.span_m - p.rotor_diameter_m);
  const float rim = 0.5f * p.rotor_diameter_m;
  // Seen from above, between the hub and the rim.
  const auto rotor = [&](float sx, float sy) {
    return TopColorNear(uav, {sx * offset, sy * offset}, 0.3f * rim, rim);
  };
  for (float sy : {-1.0f, 1.0f}) {
    ASSERT_NE(rotor(1, sy), nullptr);
    ASSERT_NE(rotor(-1, sy), nullptr);
    EXPECT_EQ(*rotor(1, sy), p.front_rotors);
    EXPECT_EQ(*rotor(-1, sy), p.back_rotors);
  }
  EXPECT_NE(*rotor(1, 1), *rotor(-1, 1));
}

TEST(UavModel, RotorsHaveTheirDiameterAndSegments) {
  UavModelParams p;
  p.rotor_diameter_m = 0.1f;
  p.rotor_segments = 20;
  const TriangleMesh uav = UavModel(p);
  int front_vertices = 0;
  for (std::size_t i = 0; i < uav.vertices.size(); ++i) {
    if (uav.colors[i] != p.front_rotors) continue;
    ++front_vertices;
    const Eigen::Vector2f centre(0.5f * (p.span_m - 0.1f),
                                 0.5f * (p.span_m - 0.1f) * (uav.vertices[i].y() > 0 ? 1 : -1));
    EXPECT_LE((uav.vertices[i].head<2>() - centre).norm(), 0.05f + 1e-5f);
  }
  EXPECT_EQ(front_vertices, 2 * (2 * 20 + 2));  // two discs of two rings and two cap centres
}

TEST(UavModel, RefusesRotorsThatWouldOverlap) {
  UavModelParams p;
  p.span_m = 0.2f;
  EXPECT_THROW(UavModel(p), std::invalid_argument);
  p = {};
  p.rotor_segments = 2;
  EXPECT_THROW(UavModel(p), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
