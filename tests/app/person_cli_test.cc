// The person on the command line: --human and --keys on run and trials, the
// key-file person replayed exactly, and the errors of a bad person.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/app/run_evacsim.h"

namespace {

namespace fs = std::filesystem;
using evacsim::testing::Evacsim;
using evacsim::testing::Lines;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::TempDir;
using evacsim::testing::WriteText;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kCorridor = "scenes/corridor_l.yaml";

// The corridor with a short run: the key-file person stands once the keys end.
std::string ShortCorridor(const TempDir& dir) {
  std::string yaml = ReadText(fs::path(EVACSIM_SOURCE_DIR) / kCorridor);
  const std::string mesh = "../assets/corridor_l/corridor_l.ply";
  yaml.replace(yaml.find(mesh), mesh.size(),
               (fs::path(EVACSIM_SOURCE_DIR) / "assets/corridor_l/corridor_l.ply").string());
  yaml += "\nhuman: {model: keys, keys_file: walk.keys}\n";
  const std::string sim = "sim: {dt: 0.1, max_time: 600.0, seed: 1}";
  yaml.replace(yaml.find(sim), sim.size(), "sim: {dt: 0.1, max_time: 12.0, seed: 1}");
  WriteText(dir / "short.yaml", yaml);
  return (dir / "short.yaml").string();
}

// The trajectory without its one wall-clock column (solve_ms).
std::string WithoutTimings(const std::string& csv) {
  std::string out;
  int timing = -1;
  for (const std::string& line : Lines(csv)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (timing < 0) timing = int(std::find(cells.begin(), cells.end(), "solve_ms") - cells.begin());
    if (timing < int(cells.size())) cells.erase(cells.begin() + timing);
    for (const std::string& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

const char* const kWalk =
    "# walk east, turn a little left, walk on\n"
    "0.0 press forward\n"
    "3.0 press turn_left\n"
    "3.1 release turn_left\n"
    "8.0 release forward\n";

TEST(PersonCli, AKeyFileReplaysToTheSameTrajectoryTwice) {
  const TempDir dir;
  WriteText(dir / "walk.keys", kWalk);
  const std::string scene = ShortCorridor(dir);
  const Output a = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "a").string()));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const Output b = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "b").string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string csv = ReadText(dir / "a" / "trajectory.csv");
  EXPECT_EQ(WithoutTimings(csv), WithoutTimings(ReadText(dir / "b" / "trajectory.csv")));
  EXPECT_THAT(Lines(csv)[0], HasSubstr("solve_ms"));
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "a" / "summary.json"));
  EXPECT_EQ(summary.at("human"), "keys");
  // 3 m east, 0.12 rad to the left, 5 m on: the corridor (y 0-2.4) holds it.
  std::stringstream last(Lines(csv).back());
  std::vector<double> row;
  for (std::string cell; row.size() < 5 && std::getline(last, cell, ',');) {
    row.push_back(std::stod(cell));  // t, human_x, human_y, human_z, human_yaw
  }
  EXPECT_NEAR(row[1], 1.0 + 3.0 + 5.0 * std::cos(0.12), 0.05);
  EXPECT_NEAR(row[2], 1.2 + 5.0 * std::sin(0.12), 0.05);
  EXPECT_NEAR(row[4], 0.1 * 1.2, 1e-4);  // the yaw: 0.1 s of turning at 1.2 rad/s
}

TEST(PersonCli, AMalformedKeyFileIsOneLineNamingItsLineAndNothingIsWritten) {
  const TempDir dir;
  const std::string scene = ShortCorridor(dir);
  for (const auto& [text, problem] : std::vector<std::pair<std::string, std::string>>{
           {"0.0 press forward\n1.0 press jump\n", "walk.keys:2:"},
           {"2.0 press forward\n1.0 release forward\n", "walk.keys:2:"},
           {"nan press forward\n", "walk.keys:1:"}}) {
    WriteText(dir / "walk.keys", text);
    const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "o").string()));
    EXPECT_EQ(o.exit_code, 1) << text;
    EXPECT_EQ(Lines(o.err).size(), 1u) << o.err;
    EXPECT_THAT(o.err, HasSubstr(problem));
    EXPECT_FALSE(fs::exists(dir / "o"));
  }
}

TEST(PersonCli, TheHumanOptionOverridesTheScenesAndRefusesWhatCannotWork) {
  const TempDir dir;
  const Output vision_2d =
      Evacsim("run scenes/simple.yaml --human vision --out " + Quote((dir / "v").string()));
  EXPECT_EQ(vision_2d.exit_code, 1);
  EXPECT_THAT(vision_2d.err, HasSubstr("needs a mesh world"));
  const Output no_keys =
      Evacsim("run " + kCorridor + " --human keys --out " + Quote((dir / "k").string()));
  EXPECT_EQ(no_keys.exit_code, 1);
  EXPECT_THAT(no_keys.err, HasSubstr("human.keys_file"));
  const Output bad = Evacsim("run " + kCorridor + " --human robot");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "v"));
  EXPECT_FALSE(fs::exists(dir / "k"));
}

TEST(PersonCli, TheVisionPersonIsGuidedRoundTheCorridorInTwoWorkers) {
  const TempDir dir;
  const Output o =
      Evacsim("trials " + kCorridor +
              " --human vision --methods context --starts 2 --min-distance 10 --jobs 2 --out " +
              Quote((dir / "t").string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("human vision"));
  const std::vector<std::string> rows = Lines(ReadText(dir / "t" / "results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const nlohmann::json last = nlohmann::json::parse(Lines(o.out).back());
  EXPECT_EQ(last.at("not_reached"), 0);
}

}  // namespace
