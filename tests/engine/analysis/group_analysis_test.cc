// Groups of runs measured and compared: three groups of logged walks whose
// robots keep 0.3, 0.6 and 1.2 m to the side, stats.json's layout, the
// report, the box plots' pixels, and the groups that cannot be compared.
#include "engine/analysis/group_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "engine/analysis/box_plot.h"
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

// The box of {1, 2, 3, 4, 5} on an axis to 5: the median line (red) at 3/5
// of the plot's height, the box's fill between the quartiles 2 and 4, white
// above the upper whisker's end.
TEST(BoxPlot, TheMedianAndTheBoxAreWhereTheValuesPutThem) {
  const std::vector<unsigned char> png = BoxPlotPng("t", "m", {"g"}, {{1, 2, 3, 4, 5}});
  const cv::Mat image = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  const int plot_top = 50, plot_h = 480 - 50 - 60, x = 80 + (640 - 80 - 20) / 2;
  const auto y = [&](double v) { return int(std::lround(plot_top + plot_h * (1.0 - v / 5.0))); };
  const cv::Vec3b median = image.at<cv::Vec3b>(y(3.0), x + 10);
  EXPECT_GT(median[2], 150);  // red
  EXPECT_LT(median[0], 100);
  EXPECT_EQ(image.at<cv::Vec3b>(y(3.5), x + 10), cv::Vec3b(230, 190, 150));  // box fill
  EXPECT_EQ(image.at<cv::Vec3b>(y(2.5), x + 10), cv::Vec3b(230, 190, 150));
  EXPECT_EQ(image.at<cv::Vec3b>(y(4.5), x + 10), cv::Vec3b(255, 255, 255));  // beside the whisker
  EXPECT_THROW(BoxPlotPng("t", "m", {"a", "b"}, {{1}}), std::invalid_argument);
  EXPECT_THROW(BoxPlotPng("t", "m", {"a"}, {{}}), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
