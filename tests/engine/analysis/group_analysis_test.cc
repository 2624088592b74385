// Groups of runs measured and compared: three groups of logged walks whose
// robots keep 0.3, 0.6 and 1.2 m to the side, stats.json's layout, the
// report, and the groups that cannot be compared.
#include "engine/analysis/group_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using evacsim::testing::TempDir;
using evacsim::testing::WriteText;
using ::testing::HasSubstr;

// A 20 s walk at 1 m/s with the robot `offset` to the side, each tracked at
// 10 Hz with +-10 cm of uniform noise.
std::filesystem::path WriteWalk(const TempDir& dir, const std::string& name, double offset,
                                unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  std::ostringstream csv;
  csv << "t,human_x,human_y,robot_x,robot_y\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    csv << t << ',' << t + noise(rng) << ',' << noise(rng) << ',' << t + noise(rng) << ','
        << offset + noise(rng) << '\n';
  }
  const std::filesystem::path file = dir.path() / (name + ".csv");
  WriteText(file, csv.str());
  return file;
}

std::vector<RunGroup> ThreeGroups(const TempDir& dir) {
  std::vector<RunGroup> groups = {{"near", {}}, {"mid", {}}, {"far", {}}};
  const double offsets[] = {0.3, 0.6, 1.2};
  for (int g = 0; g < 3; ++g) {
    for (int r = 0; r < 4; ++r) {
      groups[g].paths.push_back(
          WriteWalk(dir, groups[g].name + std::to_string(r), offsets[g], unsigned(10 * g + r)));
    }
  }
  return groups;
}

TEST(GroupAnalysis, OffsetsShowAsFrechetDistancesThatDifferSignificantly) {
  const TempDir dir;
  const GroupAnalysis a = AnalyzeGroups(ThreeGroups(dir));
  const double offsets[] = {0.3, 0.6, 1.2};
  for (int g = 0; g < 3; ++g) {
    ASSERT_EQ(a.frechet.values[g].size(), 4u);
    for (const double f : a.frechet.values[g]) EXPECT_NEAR(f, offsets[g], 0.05) << g;
    for (const double v : a.max_speed.values[g]) EXPECT_NEAR(v, 1.0, 0.05) << g;
  }
  ASSERT_TRUE(a.frechet.anova.has_value());
  EXPECT_EQ(a.frechet.anova->df_between, 2);
  EXPECT_EQ(a.frechet.anova->df_within, 9);
  EXPECT_LT(a.frechet.anova->p, 1e-6);
  ASSERT_EQ(a.frechet.tukey.size(), 3u);
  for (const TukeyPair& t : a.frechet.tukey) EXPECT_LT(t.p, 1e-4) << t.a << " " << t.b;
  // The walks share one speed: no difference to find.
  ASSERT_TRUE(a.max_speed.anova.has_value());
  EXPECT_GT(a.max_speed.anova->p, 0.001);
}

TEST(GroupAnalysis, StatsJsonAndTheReportHoldEveryGroupAndComparison) {
  const TempDir dir;
  const GroupAnalysis a = AnalyzeGroups(ThreeGroups(dir));
  const nlohmann::ordered_json j = StatsJson(a);
  for (const char* g : {"near", "mid", "far"}) {
    for (const char* m : {"frechet_m", "max_speed_mps"}) {
      EXPECT_EQ(j["groups"][g][m]["values"].size(), 4u) << g << m;
      EXPECT_TRUE(j["groups"][g][m]["mean"].is_number()) << g << m;
      EXPECT_TRUE(j["groups"][g][m]["median"].is_number()) << g << m;
    }
    EXPECT_EQ(j["groups"][g]["runs"].size(), 4u);
  }
  EXPECT_EQ(j["anova"]["frechet_m"]["F"], a.frechet.anova->f);
  EXPECT_EQ(j["anova"]["max_speed_mps"]["p"], a.max_speed.anova->p);
  ASSERT_EQ(j["tukey"].size(), 6u);  // 3 pairs x 2 metrics
  EXPECT_EQ(j["tukey"][0]["a"], "near");
  EXPECT_EQ(j["tukey"][0]["b"], "mid");
  EXPECT_EQ(j["tukey"][0]["metric"], "frechet_m");
  const std::string report = ReportMarkdown(a);
  EXPECT_THAT(report, HasSubstr("| far | 4 |"));
  EXPECT_THAT(report, HasSubstr("One-way ANOVA: F(2, 9) = "));
  // One group: measured, not compared.
  const GroupAnalysis one = AnalyzeGroups({ThreeGroups(dir)[0]});
  EXPECT_FALSE(one.frechet.anova.has_value());
  EXPECT_TRUE(StatsJson(one)["anova"]["frechet_m"].is_null());
}

TEST(GroupAnalysis, GroupsThatCannotBeComparedAreRefusedByName) {
  const TempDir dir;
  const auto walk = WriteWalk(dir, "w", 0.5, 1);
  const auto message = [&](const std::vector<RunGroup>& groups) -> std::string {
    try {
      AnalyzeGroups(groups);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(message({{"solo", {walk}}}), HasSubstr("group solo needs at least 2 runs, got 1"));
  EXPECT_THAT(message({{"a", {walk, walk}}, {"a", {walk, walk}}}), HasSubstr("a is given twice"));
  EXPECT_THAT(message({}), HasSubstr("no group"));
  EXPECT_THAT(message({{"a", {walk, dir.path() / "nope.csv"}}}), HasSubstr("nope.csv"));
}

}  // namespace
}  // namespace evacsim::engine
