// evacsim analyze on real run folders (open_area runs) and outside logs,
// and its bad input: a one-line error naming the file, and no output folder
// left.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/app/run_evacsim.h"

namespace evacsim::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const char kLog[] =
    "t,human_x,human_y,robot_x,robot_y\n"
    "0,0,0,1,0\n0.5,0.5,0,1.5,0\n1,1,0,2,0\n1.5,1.5,0,2.5,0\n";

// open_area.yaml with the person and the UAV `dy` further north, and the
// viewpoint `r` ahead of the person.
fs::path OpenAreaVariant(const TempDir& dir, double dy, double r) {
  std::string text = ReadText(fs::path(EVACSIM_SOURCE_DIR) / "scenes/open_area.yaml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  const std::string y = std::to_string(8.0 + dy);
  replace("human: [5.0, 8.0, 0.0]", "human: [5.0, " + y + ", 0.0]");
  replace("uav: [6.5, 8.0, 0.0]", "uav: [6.5, " + y + ", 0.0]");
  replace("viewpoint_distance: 2.0", "viewpoint_distance: " + std::to_string(r));
  const fs::path scene = dir / ("open_" + std::to_string(dy) + "_" + std::to_string(r) + ".yaml");
  WriteText(scene, text);
  return scene;
}

// Real run folders: two groups of two runs from different starts, the
// viewpoint 2 m and 3.5 m ahead. The farther viewpoint keeps the UAV's path
// farther from the person's.
TEST(AnalyzeCli, RunFoldersGiveStatsAReportAndBoxPlots) {
  const TempDir dir;
  std::string groups;
  for (const double r : {2.0, 3.5}) {
    for (const double dy : {0.0, 2.0}) {
      const fs::path run = dir / ("run_" + std::to_string(r) + "_" + std::to_string(dy));
      const Output o =
          Evacsim("run " + Quote(OpenAreaVariant(dir, dy, r)) + " --out " + Quote(run));
      ASSERT_EQ(o.exit_code, 0) << o.err;
      groups += " --group r" + std::to_string(int(r * 10)) + "=" + Quote(run);
    }
  }
  const fs::path out = dir / "analysis";
  const Output o = Evacsim("analyze" + groups + " --out " + Quote(out));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("wrote report.md, stats.json"));
  const nlohmann::json stats = nlohmann::json::parse(ReadText(out / "stats.json"));
  for (const char* g : {"r20", "r35"}) {
    const auto& f = stats["groups"][g]["frechet_m"];
    ASSERT_EQ(f["values"].size(), 2u) << g;
    // The UAV leads 1 to 4 m from the person in the open area.
    for (const auto& v : f["values"]) EXPECT_GT(v.get<double>(), 0.5);
    for (const auto& v : f["values"]) EXPECT_LT(v.get<double>(), 5.0);
    const auto& speed = stats["groups"][g]["max_speed_mps"]["values"];
    for (const auto& v : speed) EXPECT_LE(v.get<double>(), 1.05);  // the person walks at 1 m/s
    EXPECT_THAT(stats["groups"][g]["runs"][0].get<std::string>(), HasSubstr("trajectory.csv"));
  }
  EXPECT_GT(stats["groups"]["r35"]["frechet_m"]["mean"].get<double>(),
            stats["groups"]["r20"]["frechet_m"]["mean"].get<double>() + 0.3);
  EXPECT_TRUE(stats["anova"]["frechet_m"]["F"].is_number());
  EXPECT_EQ(stats["tukey"].size(), 2u);
  EXPECT_THAT(ReadText(out / "report.md"), HasSubstr("## Fréchet distance"));
  for (const char* png : {"frechet_m.png", "max_speed_mps.png"}) {
    EXPECT_EQ(cv::imread((out / png).string()).cols, 640) << png;
  }
}

TEST(AnalyzeCli, BadInputIsOneLineNamingTheFileAndLeavesNoOutput) {
  const TempDir dir;
  WriteText(dir / "good.csv", kLog);
  WriteText(dir / "nan.csv", std::string(kLog) + "2,nan,0,3,0\n");
  WriteText(dir / "short.csv", "t,human_x,human_y,robot_x,robot_y\n0,0,0,1,0\n");
  WriteText(dir / "nocolumn.csv", "t,human_x,human_y,robot_x\n0,0,0,1\n1,1,0,2\n");
  fs::create_directories(dir / "emptyrun");
  const fs::path out = dir / "analysis";
  const auto expect = [&](const std::string& groups, const std::string& needle) {
    const Output o = Evacsim("analyze " + groups + " --out " + Quote(out));
    EXPECT_EQ(o.exit_code, 1) << groups;
    const std::vector<std::string> lines = Lines(o.err);
    ASSERT_EQ(lines.size(), 1u) << o.err;
    EXPECT_THAT(lines[0], StartsWith("evacsim: "));
    EXPECT_THAT(lines[0], HasSubstr(needle)) << groups;
    EXPECT_FALSE(fs::exists(out)) << groups;
  };
  const std::string good = Quote(dir / "good.csv");
  expect("--group a=" + good + " --group a=" + Quote(dir / "nan.csv"), "nan.csv: line 6");
  expect("--group a=" + good + " --group a=" + Quote(dir / "short.csv"),
         "short.csv: fewer than 2 rows");
  expect("--group a=" + good + " --group a=" + Quote(dir / "nocolumn.csv"), "no column robot_y");
  expect("--group a=" + good + " --group a=" + Quote(dir / "none.csv"), "none.csv: cannot read");
  expect("--group a=" + good + " --group a=" + Quote(dir / "emptyrun"),
         "a run folder without trajectory.csv");
  expect("--group a=" + good + " --group b=" + good + " --group b=" + good,
         "group a needs at least 2 runs, got 1");
  expect("--group " + good, "expected NAME=PATH");
}

}  // namespace
}  // namespace evacsim::testing
