// One-way ANOVA against textbook examples with published tables, a case by
// hand, and its bad input.
#include "engine/analysis/one_way_anova.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/engine/analysis/textbook_data.h"

namespace evacsim::engine {
namespace {

using test_data::ErrorOf;
using test_data::kKentonFood;
using test_data::kPlasmaEtching;
using ::testing::HasSubstr;

TEST(OneWayAnova, ReproducesMontgomerysPlasmaEtchingTable) {
  // Montgomery Example 3.1, its ANOVA table: SS 66,870.55 and 5,339.20 on 3 and 16 df,
  // MS 22,290.18 and 333.70, F0 = 66.80, P < 0.01.
  const AnovaResult r = OneWayAnova(kPlasmaEtching);
  EXPECT_EQ(r.df_between, 3);
  EXPECT_EQ(r.df_within, 16);
  EXPECT_NEAR(r.ss_between, 66870.55, 0.005);
  EXPECT_NEAR(r.ss_within, 5339.20, 0.005);
  EXPECT_NEAR(r.ms_between, 22290.18, 0.005);
  EXPECT_NEAR(r.ms_within, 333.70, 0.005);
  EXPECT_NEAR(r.f, 66.80, 0.005);
  EXPECT_GT(r.p, 0);
  EXPECT_LT(r.p, 0.01);
}

TEST(OneWayAnova, ReproducesKutnersKentonFoodTableWithUnequalGroups) {
  // Kutner et al. Ch. 16, the Kenton Food Company ANOVA table: SSTR = 588.22, SSE = 158.20 on
  // 3 and 15 df, MSTR = 196.07, MSE = 10.55, F* = 18.59.
  const AnovaResult r = OneWayAnova(kKentonFood);
  EXPECT_EQ(r.df_between, 3);
  EXPECT_EQ(r.df_within, 15);
  EXPECT_NEAR(r.ss_between, 588.22, 0.005);
  EXPECT_NEAR(r.ss_within, 158.20, 0.005);
  EXPECT_NEAR(r.ms_between, 196.07, 0.005);
  EXPECT_NEAR(r.ms_within, 10.55, 0.005);
  EXPECT_NEAR(r.f, 18.59, 0.005);
  EXPECT_LT(r.p, 0.001);
}

TEST(OneWayAnova, ComputesTheSumsOfSquaresOfASmallCaseByHand) {
  // Means 2 and 5, grand mean 3.5: SS_between = 3 (1.5^2) + 3 (1.5^2) = 13.5,
  // SS_within = (1 + 0 + 1) + (1 + 0 + 1) = 4; df 1 and 4, F = 13.5 / 1.
  const AnovaResult r = OneWayAnova({{1, 2, 3}, {4, 5, 6}});
  EXPECT_DOUBLE_EQ(r.ss_between, 13.5);
  EXPECT_DOUBLE_EQ(r.ss_within, 4);
  EXPECT_EQ(r.df_between, 1);
  EXPECT_EQ(r.df_within, 4);
  EXPECT_DOUBLE_EQ(r.ms_within, 1);
  EXPECT_DOUBLE_EQ(r.f, 13.5);
  // With two groups F = t^2 for the pooled two-sample t on 4 df.
  const double t = std::sqrt(13.5);
  const double p = 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(4), t));
  EXPECT_NEAR(r.p, p, 1e-12);
}

TEST(OneWayAnova, ConstantGroupsWithDifferentMeansGiveInfiniteF) {
  const AnovaResult r = OneWayAnova({{0.1, 0.1, 0.1}, {0.3, 0.3}});
  EXPECT_EQ(r.ss_within, 0);
  EXPECT_EQ(r.f, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.p, 0);
}

TEST(OneWayAnova, BadGroupsThrowNamingTheProblem) {
  EXPECT_THAT(ErrorOf([] { OneWayAnova({{1, 2, 3}}); }), HasSubstr("at least 2 groups (got 1)"));
  EXPECT_THAT(ErrorOf([] { OneWayAnova({{1, 2}, {3}}); }), HasSubstr("group 1 has 1 value"));
  EXPECT_THAT(ErrorOf([] { OneWayAnova({{1, 2}, {}, {3, 4}}); }), HasSubstr("group 1 has 0 value"));
  EXPECT_THAT(ErrorOf([] {
                OneWayAnova({{1, 2}, {3, std::nan("")}});
              }),
              HasSubstr("value 1 of group 1 is not finite"));
  EXPECT_THAT(ErrorOf([] {
                OneWayAnova({{1, std::numeric_limits<double>::infinity()}, {3, 4}});
              }),
              HasSubstr("value 1 of group 0 is not finite"));
  EXPECT_THAT(ErrorOf([] { OneWayAnova({{0.1, 0.1}, {0.1, 0.1, 0.1}}); }), HasSubstr("0/0"));
  const std::string error = ErrorOf([] { OneWayAnova({{1, 2}, {3}}); });
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

}  // namespace
}  // namespace evacsim::engine
