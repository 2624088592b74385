// The studentized range distribution against Harter's tables, Student's t for
// two groups and the range of normals, its quantile, and its bad arguments.
#include "engine/analysis/studentized_range.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tests/engine/analysis/textbook_data.h"

namespace evacsim::engine {
namespace {

using test_data::ErrorOf;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TablePoint {
  double p;  // P(Q <= q)
  int k;
  double df;
  double q;  // the tabulated point, rounded to 4 significant figures
};

// Upper 5% and 1% points q(p; k, df) of the studentized range from H. L. Harter,
// "Tables of range and studentized range", Ann. Math. Statist. 31 (1960), as
// reproduced in Montgomery, "Design and Analysis of Experiments", Appendix
// Table VII, and Kutner et al., "Applied Linear Statistical Models" (5th ed.),
// Table B.9 (the 10% point is from the latter).
constexpr TablePoint kTable[] = {
    {0.95, 2, kInf, 2.772}, {0.95, 3, 10, 3.877}, {0.95, 4, 20, 3.958},   {0.95, 10, 60, 4.646},
    {0.95, 3, kInf, 3.314}, {0.95, 2, 1, 17.97},  {0.95, 3, 1, 26.98},    {0.95, 4, 15, 4.076},
    {0.95, 4, 16, 4.046},   {0.95, 5, 5, 5.673},  {0.95, 3, 120, 3.356},  {0.95, 10, kInf, 4.474},
    {0.99, 5, 30, 5.048},   {0.99, 3, 10, 5.270}, {0.99, 4, kInf, 4.403}, {0.90, 4, 15, 3.54},
};

TEST(StudentizedRangeCdf, MatchesHartersTablesAtTheTabulatedPoints) {
  for (const TablePoint& t : kTable) {
    // The rounding of q moves the CDF by under 1e-4; 1e-3 leaves room.
    EXPECT_NEAR(StudentizedRangeCdf(t.q, t.k, t.df), t.p, 1e-3)
        << "k=" << t.k << " df=" << t.df << " q=" << t.q;
  }
}

TEST(StudentizedRangeQuantile, RoundsToHartersTabulatedPoints) {
  // A few of the table's points, within half a unit in the last tabulated digit.
  for (const TablePoint& t : {kTable[1], kTable[2], kTable[6], kTable[12]}) {
    const double half_unit = t.q < 10 ? 5e-4 : 5e-3;
    EXPECT_NEAR(StudentizedRangeQuantile(t.p, t.k, t.df), t.q, half_unit)
        << "k=" << t.k << " df=" << t.df;
  }
}

TEST(StudentizedRangeCdf, ForTwoGroupsIsTheDistributionOfStudentsAbsoluteTTimesRootTwo) {
  // Q for k = 2 is |Z1 - Z2| / s = sqrt(2) |T| with T ~ t(df): an exact identity.
  for (double df : {1.0, 2.5, 7.0, 30.0, 1000.0}) {
    const boost::math::students_t t(df);
    for (double q : {0.2, 1.0, 2.5, 4.0, 9.0, 40.0}) {
      const double sf = 2 * boost::math::cdf(boost::math::complement(t, q / std::sqrt(2.0)));
      EXPECT_NEAR(StudentizedRangeCdf(q, 2, df), 1 - sf, 1e-9) << "df=" << df << " q=" << q;
      EXPECT_NEAR(StudentizedRangeSf(q, 2, df) / sf, 1, 1e-8) << "df=" << df << " q=" << q;
    }
  }
}

TEST(StudentizedRangeCdf, WithInfiniteDfIsTheRangeOfNormals) {
  // For k = 2 the range |Z1 - Z2| is sqrt(2) |Z|: P(R <= w) = 2 Phi(w / sqrt 2) - 1.
  const boost::math::normal z;
  for (double w : {0.1, 1.0, 2.772, 5.0}) {
    EXPECT_NEAR(StudentizedRangeCdf(w, 2, kInf), 2 * boost::math::cdf(z, w / std::sqrt(2.0)) - 1,
                1e-12);
  }
  // A huge df is as good as an infinite one (the difference is O(1/df)).
  for (double q : {1.0, 3.5, 6.0}) {
    EXPECT_NEAR(StudentizedRangeCdf(q, 6, 1e12), StudentizedRangeCdf(q, 6, kInf), 1e-10);
  }
}

TEST(StudentizedRangeCdf, RisesFromZeroToOneAndTheSfIsItsComplement) {
  EXPECT_EQ(StudentizedRangeCdf(0, 4, 10), 0);
  EXPECT_EQ(StudentizedRangeCdf(-1, 4, 10), 0);
  EXPECT_EQ(StudentizedRangeSf(0, 4, 10), 1);
  EXPECT_EQ(StudentizedRangeCdf(kInf, 4, 10), 1);
  double previous = 0;
  for (double q = 0.25; q <= 12; q += 0.25) {
    const double cdf = StudentizedRangeCdf(q, 4, 10);
    EXPECT_GT(cdf, previous) << "q=" << q;
    EXPECT_NEAR(cdf + StudentizedRangeSf(q, 4, 10), 1, 1e-12) << "q=" << q;
    previous = cdf;
  }
  EXPECT_NEAR(StudentizedRangeCdf(60, 4, 10), 1, 1e-9);
  // More groups, a wider range: the CDF falls with k at a fixed q.
  EXPECT_GT(StudentizedRangeCdf(3.5, 3, 20), StudentizedRangeCdf(3.5, 8, 20));
}

TEST(StudentizedRangeSf, KeepsSmallPValuesPositiveAndOrdered) {
  const double p1 = StudentizedRangeSf(12, 5, 20);
  const double p2 = StudentizedRangeSf(16, 5, 20);
  EXPECT_GT(p1, 0);
  EXPECT_LT(p1, 1e-6);
  EXPECT_GT(p2, 0);
  EXPECT_LT(p2, p1);
}

TEST(StudentizedRangeQuantile, InvertsTheCdfInBothTails) {
  for (double p : {0.05, 0.5, 0.95, 0.999}) {
    const double q = StudentizedRangeQuantile(p, 5, 12);
    EXPECT_NEAR(StudentizedRangeCdf(q, 5, 12), p, 1e-9) << "p=" << p;
  }
  EXPECT_EQ(StudentizedRangeQuantile(0, 5, 12), 0);
  EXPECT_EQ(StudentizedRangeQuantile(1, 5, 12), kInf);
}

TEST(StudentizedRange, BadArgumentsThrowNamingTheProblem) {
  EXPECT_THAT(ErrorOf([] { StudentizedRangeCdf(3, 1, 10); }),
              HasSubstr("k (the number of groups)"));
  EXPECT_THAT(ErrorOf([] { StudentizedRangeSf(3, 3, 0.5); }), HasSubstr("df must be at least 1"));
  EXPECT_THAT(ErrorOf([] { StudentizedRangeCdf(3, 3, std::nan("")); }),
              HasSubstr("df must be at least 1"));
  EXPECT_THAT(ErrorOf([] { StudentizedRangeSf(std::nan(""), 3, 10); }), HasSubstr("q is NaN"));
  EXPECT_THAT(ErrorOf([] { StudentizedRangeQuantile(1.5, 3, 10); }),
              HasSubstr("p must be in [0, 1]"));
  EXPECT_THAT(ErrorOf([] { StudentizedRangeQuantile(std::nan(""), 3, 10); }),
              HasSubstr("p must be in [0, 1]"));
}

}  // namespace
}  // namespace evacsim::engine
