// The exact Euclidean distance transform, against brute force.
#include "guidance/mapping/distance_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace evacsim::guidance {
namespace {

// The distance (cells) from each cell centre to the nearest site, by trying
// every site.
std::vector<double> BruteForce(const std::vector<bool>& site, int width, int height) {
  std::vector<double> out(site.size(), std::numeric_limits<double>::infinity());
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int sy = 0; sy < height; ++sy) {
        for (int sx = 0; sx < width; ++sx) {
          if (!site[size_t(sy) * width + sx]) continue;
          best = std::min(best, std::hypot(double(x - sx), double(y - sy)));
        }
      }
      out[size_t(y) * width + x] = best;
    }
  }
  return out;
}

std::vector<bool> RandomMask(int width, int height, double density, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution is_site(density);
  std::vector<bool> mask(size_t(width) * height);
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = is_site(rng);
  return mask;
}

void ExpectMatchesBruteForce(const std::vector<bool>& site, int width, int height) {
  const std::vector<double> got = DistanceToSites(site, width, height);
  const std::vector<double> want = BruteForce(site, width, height);
  ASSERT_EQ(got.size(), want.size());
  int bad = 0;
  for (size_t i = 0; i < got.size() && bad < 5; ++i) {
    const bool ok =
        std::isinf(want[i]) ? std::isinf(got[i]) && got[i] > 0 : std::abs(got[i] - want[i]) <= 1e-9;
    if (!ok) {
      ++bad;
      ADD_FAILURE() << width << "x" << height << " cell (" << i % width << ", " << i / width
                    << "): got " << got[i] << ", brute force " << want[i];
    }
  }
}

struct Size {
  int width, height;
};

TEST(DistanceTransformTest, MatchesBruteForceOnRandomMasks) {
  const Size sizes[] = {{1, 1}, {1, 17}, {23, 1}, {2, 3}, {7, 5}, {16, 16}, {31, 9}, {13, 40}};
  const double densities[] = {0.01, 0.05, 0.2, 0.5, 0.9};
  std::uint64_t seed = 1;
  for (const Size& s : sizes) {
    for (double density : densities) {
      for (int rep = 0; rep < 3; ++rep) {
        SCOPED_TRACE(::testing::Message()
                     << s.width << "x" << s.height << " density " << density << " seed " << seed);
        ExpectMatchesBruteForce(RandomMask(s.width, s.height, density, seed++), s.width, s.height);
      }
    }
  }
}

// Long lines: the squared distances exceed the spacing of doubles near the
// "far" value used for non-sites, which must not leak into the result.
TEST(DistanceTransformTest, MatchesBruteForceOnLongLinesWithFewSites) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    ExpectMatchesBruteForce(RandomMask(1, 700, 0.004, seed), 1, 700);
    ExpectMatchesBruteForce(RandomMask(700, 1, 0.004, seed), 700, 1);
    ExpectMatchesBruteForce(RandomMask(60, 45, 0.002, seed), 60, 45);
  }
  std::vector<bool> one(700, false);
  one[699] = true;
  const std::vector<double> d = DistanceToSites(one, 700, 1);
  EXPECT_DOUBLE_EQ(d[0], 699.0);
  EXPECT_DOUBLE_EQ(d[699], 0.0);
}

TEST(DistanceTransformTest, NoSitesIsInfinityEverywhere) {
  const Size sizes[] = {{1, 1}, {1, 9}, {9, 1}, {12, 7}};
  for (const Size& s : sizes) {
    const std::vector<double> d =
        DistanceToSites(std::vector<bool>(size_t(s.width) * s.height, false), s.width, s.height);
    ASSERT_EQ(d.size(), size_t(s.width) * s.height);
    for (double v : d) {
      EXPECT_TRUE(std::isinf(v) && v > 0) << s.width << "x" << s.height << ": " << v;
    }
  }
}

TEST(DistanceTransformTest, AllSitesIsZeroEverywhere) {
  const Size sizes[] = {{1, 1}, {1, 9}, {9, 1}, {12, 7}};
  for (const Size& s : sizes) {
    const std::vector<double> d =
        DistanceToSites(std::vector<bool>(size_t(s.width) * s.height, true), s.width, s.height);
    ASSERT_EQ(d.size(), size_t(s.width) * s.height);
    for (double v : d) EXPECT_EQ(v, 0.0) << s.width << "x" << s.height;
  }
}

TEST(DistanceTransformTest, SingleSiteGivesEuclideanDistances) {
  const int w = 9, h = 6;
  std::vector<bool> site(w * h, false);
  site[2 * w + 3] = true;  // (3, 2)
  const std::vector<double> d = DistanceToSites(site, w, h);
  EXPECT_EQ(d[2 * w + 3], 0.0);
  EXPECT_NEAR(d[5 * w + 7], 5.0, 1e-12);  // (7, 5): a 3-4-5 triangle
  EXPECT_NEAR(d[0], std::sqrt(13.0), 1e-12);
  EXPECT_NEAR(d[2 * w + 8], 5.0, 1e-12);
}

}  // namespace
}  // namespace evacsim::guidance
