// Tukey HSD against textbook comparisons, the pooled t-test for two groups,
// constant groups, and its bad input.
#include "engine/analysis/tukey_hsd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/studentized_range.h"
#include "tests/engine/analysis/textbook_data.h"

namespace evacsim::engine {
namespace {

using test_data::ErrorOf;
using test_data::kKentonFood;
using test_data::kPlasmaEtching;
using ::testing::HasSubstr;

TEST(TukeyHsd, ReproducesMontgomerysPlasmaEtchingComparisons) {
  // Montgomery Sec. 3.5, Tukey's test on Example 3.1: the mean differences 36.2, 74.2, 155.8, 38.0,
  // 119.6 and 81.6 all exceed T = q_0.05(4, 16) sqrt(MS_E / n), so every pair differs at 5%;
  // q_0.05(4, 16) = 4.046 (Harter's table; Montgomery rounds it to 4.05).
  const std::vector<TukeyPair> pairs = TukeyHsd(kPlasmaEtching);
  ASSERT_EQ(pairs.size(), 6u);
  const double expected[][3] = {{0, 1, 36.2}, {0, 2, 74.2},  {0, 3, 155.8},
                                {1, 2, 38.0}, {1, 3, 119.6}, {2, 3, 81.6}};
  const double se = std::sqrt(333.70 / 5);
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].a, expected[i][0]);
    EXPECT_EQ(pairs[i].b, expected[i][1]);
    EXPECT_NEAR(pairs[i].diff, expected[i][2], 1e-9);
    EXPECT_NEAR(pairs[i].q, expected[i][2] / se, 1e-5);
    EXPECT_LT(pairs[i].p, 0.05);
    EXPECT_NEAR((pairs[i].upper - pairs[i].diff) / se, 4.046, 5e-4);
    EXPECT_NEAR(pairs[i].diff - pairs[i].lower, pairs[i].upper - pairs[i].diff, 1e-9);
  }
  // The closest pair, 160 W against 180 W, is the least significant.
  EXPECT_GT(pairs[0].p, pairs[2].p);
  EXPECT_GT(pairs[0].p, 0.01);
}

TEST(TukeyHsd, UsesTheTukeyKramerErrorForUnequalGroups) {
  // Kenton Food: means 14.6, 13.4, 19.5, 27.2. Pair (0, 2) has n = 5 and 4, so its
  // error is sqrt(MSE / 2 (1/5 + 1/4)) and its 95% half-width that times
  // q_0.95(4, 15) = 4.076 (Harter's table).
  const std::vector<TukeyPair> pairs = TukeyHsd(kKentonFood);
  ASSERT_EQ(pairs.size(), 6u);
  const double mse = 158.2 / 15;
  const double se = std::sqrt(mse / 2 * (1.0 / 5 + 1.0 / 4));
  EXPECT_NEAR(pairs[1].diff, 19.5 - 14.6, 1e-9);
  EXPECT_NEAR(pairs[1].q, (19.5 - 14.6) / se, 1e-9);
  EXPECT_NEAR(pairs[1].p, StudentizedRangeSf(pairs[1].q, 4, 15), 1e-12);
  EXPECT_NEAR((pairs[1].upper - pairs[1].diff) / se, 4.076, 5e-4);
  // A pair is significant at 5% exactly when its 95% interval leaves out 0.
  for (const TukeyPair& pair : pairs) {
    EXPECT_EQ(pair.p<0.05, pair.lower> 0 || pair.upper < 0) << pair.a << "-" << pair.b;
  }
}

TEST(TukeyHsd, ForTwoGroupsGivesThePooledTTestPValue) {
  // q = sqrt(2) |t| and P(Q > q) = P(|T| > |t|) for k = 2: an exact identity.
  const std::vector<std::vector<double>> groups = {{4.1, 5.3, 6.0, 5.5, 4.8},
                                                   {6.2, 5.9, 7.4, 6.8, 7.0, 6.1, 6.6}};
  const double na = 5, nb = 7;
  const double ma = (4.1 + 5.3 + 6.0 + 5.5 + 4.8) / na;
  const double mb = (6.2 + 5.9 + 7.4 + 6.8 + 7.0 + 6.1 + 6.6) / nb;
  double ss = 0;
  for (double v : groups[0]) ss += (v - ma) * (v - ma);
  for (double v : groups[1]) ss += (v - mb) * (v - mb);
  const double t = (mb - ma) / std::sqrt(ss / (na + nb - 2) * (1 / na + 1 / nb));
  const boost::math::students_t dist(na + nb - 2);
  const double p = 2 * boost::math::cdf(boost::math::complement(dist, std::abs(t)));
  const std::vector<TukeyPair> pairs = TukeyHsd(groups);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(pairs[0].q, std::sqrt(2.0) * std::abs(t), 1e-9);
  EXPECT_NEAR(pairs[0].p, p, 1e-10);
  // The 95% interval is then the pooled t interval.
  const double half = boost::math::quantile(boost::math::complement(dist, 0.025)) * (mb - ma) / t;
  EXPECT_NEAR(pairs[0].upper - pairs[0].diff, half, 1e-8);
}

TEST(TukeyHsd, ConstantGroupsGiveCertainAnswers) {
  const std::vector<TukeyPair> pairs = TukeyHsd({{1, 1}, {1, 1, 1}, {2, 2}});
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].q, 0);  // equal means
  EXPECT_EQ(pairs[0].p, 1);
  EXPECT_EQ(pairs[1].q, std::numeric_limits<double>::infinity());
  EXPECT_EQ(pairs[1].p, 0);
  EXPECT_EQ(pairs[1].lower, 1);
  EXPECT_EQ(pairs[1].upper, 1);
}

TEST(TukeyHsd, BadGroupsThrowAsTheAnovaDoes) {
  EXPECT_THAT(ErrorOf([] { TukeyHsd({{1, 2, 3}}); }), HasSubstr("at least 2 groups"));
  EXPECT_THAT(ErrorOf([] { TukeyHsd({{1, 2}, {3, 4}, {5}}); }), HasSubstr("group 2 has 1 value"));
  EXPECT_THAT(ErrorOf([] {
                TukeyHsd({{1, 2}, {std::nan(""), 4}});
              }),
              HasSubstr("value 0 of group 1 is not finite"));
  EXPECT_THAT(ErrorOf([] { TukeyHsd({{3, 3}, {3, 3}}); }), HasSubstr("0/0"));
}

}  // namespace
}  // namespace evacsim::engine
