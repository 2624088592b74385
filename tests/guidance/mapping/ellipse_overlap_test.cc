// The Gilitschenski-Hanebeck overlap test and its intersection point,
// against sampling and closed forms.
#include "guidance/mapping/ellipse_overlap.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

namespace evacsim::guidance {
namespace {

// Points of the boundary of e: center + cos(t) u + sin(t) v.
struct Boundary {
  Eigen::Vector2d center, u, v;
  explicit Boundary(const Ellipse& e) : center(e.center) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(e.shape);
    u = eig.eigenvectors().col(0) / std::sqrt(eig.eigenvalues()(0));
    v = eig.eigenvectors().col(1) / std::sqrt(eig.eigenvalues()(1));
  }
  Eigen::Vector2d At(double t) const { return center + std::cos(t) * u + std::sin(t) * v; }
};

bool InBoth(const Ellipse& a, const Ellipse& b, const Eigen::Vector2d& p) {
  return a.Level(p) <= 1.0 + 1e-12 && b.Level(p) <= 1.0 + 1e-12;
}

// Ground truth by sampling: two closed convex sets meet iff the boundary of
// one meets the other (or one holds the other, whose boundary is then
// inside). So the boundaries are sampled densely, plus a grid over the box
// the two share.
bool SampledOverlap(const Ellipse& a, const Ellipse& b) {
  constexpr int kBoundary = 20000;
  const Boundary ba(a), bb(b);
  for (int i = 0; i < kBoundary; ++i) {
    const double t = 2.0 * M_PI * i / kBoundary;
    if (InBoth(a, b, ba.At(t)) || InBoth(a, b, bb.At(t))) return true;
  }
  auto box = [](const Ellipse& e) {
    const Eigen::Matrix2d inv = e.shape.inverse();
    const Eigen::Vector2d ext(std::sqrt(inv(0, 0)), std::sqrt(inv(1, 1)));
    return std::make_pair(Eigen::Vector2d(e.center - ext), Eigen::Vector2d(e.center + ext));
  };
  const auto [alo, ahi] = box(a);
  const auto [blo, bhi] = box(b);
  const Eigen::Vector2d lo = alo.cwiseMax(blo), hi = ahi.cwiseMin(bhi);
  if ((hi.array() < lo.array()).any()) return false;
  constexpr int kGrid = 200;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * i / kGrid,
                              lo.y() + (hi.y() - lo.y()) * j / kGrid);
      if (InBoth(a, b, p)) return true;
    }
  }
  return false;
}

Ellipse RandomEllipse(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> centre(-3.0, 3.0), axis(0.15, 2.5), angle(0.0, M_PI);
  return EllipseFromAxes({centre(rng), centre(rng)}, axis(rng), axis(rng), angle(rng));
}

// The intersection point is inside both ellipses, as deep as the depth
// says to within `tolerance` (see PointIsAsDeepAsItsDepth for 1e-9).
void ExpectInsideBoth(const Ellipse& a, const Ellipse& b, const Overlap& o,
                      double tolerance = 1e-6) {
  EXPECT_TRUE(o.overlaps);
  EXPECT_GE(o.depth, 0.0);
  EXPECT_LE(o.depth, 1.0 + 1e-12);
  EXPECT_LE(a.Level(o.point), 1.0 - o.depth + tolerance) << "depth " << o.depth;
  EXPECT_LE(b.Level(o.point), 1.0 - o.depth + tolerance) << "depth " << o.depth;
}

// How far intersection points fall short of their claimed depth, collected
// over many pairs so that a failure is one message with the worst case.
class Margins {
 public:
  void Add(const Ellipse& a, const Ellipse& b, const Overlap& o) {
    ++total_;
    const double excess = std::max(a.Level(o.point), b.Level(o.point)) - (1.0 - o.depth);
    if (excess > 1e-9) ++over_;
    if (excess > worst_) worst_ = excess, worst_depth_ = o.depth;
  }
  void Expect() const {
    EXPECT_LE(worst_, 1e-9) << over_ << " of " << total_
                            << " points have a level above 1 - depth + 1e-9; worst excess "
                            << worst_ << " at depth " << worst_depth_;
  }

 private:
  int total_ = 0, over_ = 0;
  double worst_ = -1.0, worst_depth_ = 0.0;
};

TEST(EllipseOverlapTest, AgreesWithSamplingOnRandomPairs) {
  std::mt19937_64 rng(20240611);
  int checked = 0, overlapping = 0, skipped = 0;
  for (int n = 0; n < 600; ++n) {
    const Ellipse a = RandomEllipse(rng), b = RandomEllipse(rng);
    const Overlap o = TestOverlap(a, b);
    ASSERT_TRUE(std::isfinite(o.depth)) << "pair " << n;
    EXPECT_EQ(o.overlaps, o.depth >= 0.0) << "pair " << n;
    EXPECT_GT(o.s, 0.0);
    EXPECT_LT(o.s, 1.0);
    if (std::abs(o.depth) <= 1e-3) {  // too near tangency for the sampling
      ++skipped;
      continue;
    }
    ++checked;
    const bool sampled = SampledOverlap(a, b);
    EXPECT_EQ(o.overlaps, sampled) << "pair " << n << ": depth " << o.depth << ", a at "
                                   << a.center.transpose() << ", b at " << b.center.transpose();
    if (o.overlaps) {
      ++overlapping;
      ExpectInsideBoth(a, b, o);
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(overlapping, 100);
  EXPECT_GT(checked - overlapping, 100);
  EXPECT_LT(skipped, 20);
}

TEST(EllipseOverlapTest, IsSymmetric) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    const Ellipse a = RandomEllipse(rng), b = RandomEllipse(rng);
    const Overlap ab = TestOverlap(a, b), ba = TestOverlap(b, a);
    EXPECT_NEAR(ab.depth, ba.depth, 1e-9) << "pair " << n;
    EXPECT_NEAR(ab.s, 1.0 - ba.s, 1e-4) << "pair " << n;
    if (std::abs(ab.depth) > 1e-9) {
      EXPECT_EQ(ab.overlaps, ba.overlaps) << "pair " << n;
    }
    if (ab.depth > 1e-6) {
      EXPECT_LT((ab.point - ba.point).norm(), 1e-4) << "pair " << n;
    }
  }
}

// Two discs of radii r1, r2 at distance d: K(s) = 1 - d^2 / (r1^2/(1-s) +
// r2^2/s), whose minimum is 1 - d^2/(r1 + r2)^2 at s = r2/(r1 + r2). They
// overlap iff d <= r1 + r2, and the deepest point divides the centres in
// the ratio r1 : r2.
TEST(EllipseOverlapTest, DiscsOverlapIffTheirDistanceIsAtMostTheSumOfRadii) {
  const double radii[][2] = {{1.0, 1.0}, {0.3, 0.3}, {2.0, 0.5}, {0.25, 1.7}};
  for (const auto& r : radii) {
    const double sum = r[0] + r[1];
    for (int i = 0; i <= 60; ++i) {
      const double d = sum * (0.01 + 2.0 * i / 60.0);
      if (std::abs(d - sum) < 1e-6) continue;
      const Eigen::Vector2d dir = Eigen::Vector2d(0.6, -0.8);
      const Ellipse a = EllipseFromAxes({1.0, 2.0}, r[0], r[0], 0.3);
      const Ellipse b = EllipseFromAxes(a.center + d * dir, r[1], r[1], 1.1);
      const Overlap o = TestOverlap(a, b);
      SCOPED_TRACE(::testing::Message() << "r " << r[0] << ", " << r[1] << ", d " << d);
      EXPECT_EQ(o.overlaps, d <= sum);
      EXPECT_NEAR(o.depth, 1.0 - d * d / (sum * sum), 1e-9);
      // K is flat in s when the centres are close, so s is loose there.
      if (d > 0.2 * sum) {
        EXPECT_NEAR(o.s, r[1] / sum, 1e-6);
      }
      if (o.overlaps) {
        ExpectInsideBoth(a, b, o);
        EXPECT_LT((o.point - (a.center + d * r[0] / sum * dir)).norm(), 1e-6);
      }
    }
  }
}

TEST(EllipseOverlapTest, TangentCirclesTouchAtTheirCommonPoint) {
  const Ellipse a = EllipseFromAxes({0.0, 0.0}, 1.0, 1.0);
  const Ellipse b = EllipseFromAxes({2.0, 0.0}, 1.0, 1.0);
  const Overlap o = TestOverlap(a, b);
  EXPECT_NEAR(o.depth, 0.0, 1e-9);
  EXPECT_NEAR(o.s, 0.5, 1e-6);
  EXPECT_LT((o.point - Eigen::Vector2d(1.0, 0.0)).norm(), 1e-6);
  // A hair closer they overlap, a hair further they do not.
  EXPECT_TRUE(TestOverlap(a, EllipseFromAxes({2.0 - 1e-6, 0.0}, 1.0, 1.0)).overlaps);
  EXPECT_FALSE(TestOverlap(a, EllipseFromAxes({2.0 + 1e-6, 0.0}, 1.0, 1.0)).overlaps);
  // Tangent ellipses of different shapes: x-semi-axes 2 and 0.5 meeting at x = 2.
  const Ellipse c = EllipseFromAxes({0.0, 0.0}, 2.0, 0.7);
  const Overlap t = TestOverlap(c, EllipseFromAxes({2.5, 0.0}, 0.5, 1.5));
  EXPECT_NEAR(t.depth, 0.0, 1e-9);
  EXPECT_LT((t.point - Eigen::Vector2d(2.0, 0.0)).norm(), 1e-4);
  EXPECT_FALSE(TestOverlap(c, EllipseFromAxes({2.5 + 1e-5, 0.0}, 0.5, 1.5)).overlaps);
  EXPECT_TRUE(TestOverlap(c, EllipseFromAxes({2.5 - 1e-5, 0.0}, 0.5, 1.5)).overlaps);
}

TEST(EllipseOverlapTest, OneInsideTheOther) {
  const Ellipse big = EllipseFromAxes({1.0, -1.0}, 4.0, 2.0, 0.4);
  const Ellipse small[] = {
      EllipseFromAxes({1.0, -1.0}, 0.5, 0.2, 1.0),   // concentric
      EllipseFromAxes({2.5, -0.2}, 0.4, 0.3, -0.7),  // off-centre, well inside
      EllipseFromAxes({1.0, -1.0}, 4.0, 2.0, 0.4),   // identical
  };
  for (const Ellipse& s : small) {
    for (int order = 0; order < 2; ++order) {
      const Ellipse& a = order ? s : big;
      const Ellipse& b = order ? big : s;
      const Overlap o = TestOverlap(a, b);
      SCOPED_TRACE(::testing::Message()
                   << "small at " << s.center.transpose() << " order " << order);
      ExpectInsideBoth(a, b, o);
      EXPECT_GT(o.depth, 0.5);
    }
  }
  // Concentric: K is 1 for every s, and the point is the common centre.
  const Overlap c = TestOverlap(big, small[0]);
  EXPECT_NEAR(c.depth, 1.0, 1e-12);
  EXPECT_LT((c.point - big.center).norm(), 1e-12);
}

TEST(EllipseOverlapTest, CrossingAndParallelThinEllipses) {
  const Ellipse h = EllipseFromAxes({0.0, 0.0}, 5.0, 0.05);
  // A thin one across it: an X of two needles.
  const Overlap x = TestOverlap(h, EllipseFromAxes({3.0, 0.0}, 5.0, 0.05, M_PI / 2));
  ExpectInsideBoth(h, EllipseFromAxes({3.0, 0.0}, 5.0, 0.05, M_PI / 2), x);
  EXPECT_LT((x.point - Eigen::Vector2d(3.0, 0.0)).norm(), 0.05);
  // Parallel needles 0.11 apart do not meet; 0.09 apart they do.
  EXPECT_FALSE(TestOverlap(h, EllipseFromAxes({1.0, 0.11}, 5.0, 0.05)).overlaps);
  EXPECT_TRUE(TestOverlap(h, EllipseFromAxes({1.0, 0.09}, 5.0, 0.05)).overlaps);
  // End to end along their axis: 10 apart touch, 10.01 do not.
  EXPECT_FALSE(TestOverlap(h, EllipseFromAxes({10.01, 0.0}, 5.0, 0.05)).overlaps);
  EXPECT_TRUE(TestOverlap(h, EllipseFromAxes({9.99, 0.0}, 5.0, 0.05)).overlaps);
}

// Both levels at the intersection point are at most 1 - depth (the
// contract in ellipse_overlap.h, and the margin route nodes rely on), to
// 1e-9: on random pairs, discs, nested and crossing ellipses.
TEST(EllipseOverlapTest, PointIsAsDeepAsItsDepth) {
  Margins margins;
  std::mt19937_64 rng(20240611);
  for (int n = 0; n < 2000; ++n) {
    const Ellipse a = RandomEllipse(rng), b = RandomEllipse(rng);
    const Overlap o = TestOverlap(a, b);
    if (o.overlaps) margins.Add(a, b, o);
  }
  for (double d : {0.1, 0.5, 1.0, 1.5, 1.9}) {
    const Ellipse a = EllipseFromAxes({1.0, 2.0}, 1.0, 1.0);
    const Ellipse b = EllipseFromAxes({1.0 + 0.6 * d, 2.0 - 0.8 * d}, 1.0, 1.0);
    margins.Add(a, b, TestOverlap(a, b));
  }
  const Ellipse big = EllipseFromAxes({1.0, -1.0}, 4.0, 2.0, 0.4);
  const Ellipse small = EllipseFromAxes({2.5, -0.2}, 0.4, 0.3, -0.7);
  margins.Add(big, small, TestOverlap(big, small));
  const Ellipse h = EllipseFromAxes({0.0, 0.0}, 5.0, 0.05);
  const Ellipse v = EllipseFromAxes({3.0, 0.0}, 5.0, 0.05, M_PI / 2);
  margins.Add(h, v, TestOverlap(h, v));
  margins.Expect();
}

}  // namespace
}  // namespace evacsim::guidance
