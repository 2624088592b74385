// evacsim play: a scripted session in a window under Xvfb (keys sent by
// xdotool) records a key file whose headless replay walks the same
// trajectory; without a display, play says so and makes nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "engine/humans/key_script.h"
#include "tests/app/run_evacsim.h"
#include "tests/engine/world/mesh_files.h"

namespace {

namespace fs = std::filesystem;
using evacsim::engine::Key;
using evacsim::engine::KeyHold;
using evacsim::engine::KeyScript;
using evacsim::testing::Evacsim;
using evacsim::testing::Lines;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::RunCommand;
using evacsim::testing::TempDir;
using evacsim::testing::WriteText;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kSource = EVACSIM_SOURCE_DIR;

bool HaveCommand(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

void Replace(const std::string& from, const std::string& to, std::string* text) {
  const std::size_t at = text->find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text->replace(at, from.size(), to);
}

// The L corridor, 8 s long, its mesh named absolutely (the scene is
// written elsewhere), never stalled: both runs end at max_time.
fs::path WriteShortCorridor(const TempDir& dir) {
  std::string yaml = ReadText(kSource + "/scenes/corridor_l.yaml");
  Replace("file: ../assets/", "file: " + kSource + "/assets/", &yaml);
  Replace("sim: {dt: 0.1, max_time: 600.0, seed: 1}",
          "sim: {dt: 0.1, max_time: 8.0, stall_time: 0, seed: 1}", &yaml);
  // Exact poses: with the LPS-like source the guide falls back to Ipopt, and
  // under heavy load a live session's Ipopt iteration counts have differed
  // from its replay's by a few in one step (the poses the same).
  Replace("tracking: {rate: 10, noise: 0.1}", "", &yaml);
  const fs::path scene = dir / "corridor.yaml";
  WriteText(scene, yaml);
  return scene;
}

// Under its own Xvfb: play in the background, its window found by name, the
// keys sent 0.4 s apart, the exit code play's. Every part has a time limit.
Output PlayScripted(const TempDir& dir, const fs::path& scene,
                    const std::vector<std::string>& keys) {
  std::string send;
  for (const std::string& key : keys) {
    send += "xdotool key --window \"$w\" " + key + " 2>/dev/null; sleep 0.4; ";
  }
  const std::string session =
      "timeout 60 " + Quote(EVACSIM_BINARY) + " play " + Quote(scene.string()) + " --record-keys " +
      Quote((dir / "k.keys").string()) + " --out " + Quote((dir / "o").string()) + " >" +
      Quote((dir / "play.out").string()) + " 2>" + Quote((dir / "play.err").string()) +
      " & pid=$!; " +
      "w=$(timeout 30 xdotool search --sync --name 'evacsim play' 2>/dev/null | head -1); " + send +
      "wait $pid";
  return RunCommand("timeout -k 5 100 xvfb-run -a sh -c " + Quote(session));
}

bool Holds(const KeyScript& script, Key key) {
  for (const KeyHold& hold : script.holds) {
    if (hold.key == key) return true;
  }
  return false;
}

// The rows without solve_ms, the one column that is the machine's (found by
// its name: a tracked run has columns after it).
std::vector<std::string> RowsWithoutSolveMs(const fs::path& csv) {
  std::vector<std::string> rows;
  int solve_ms = -1;
  for (const std::string& line : Lines(ReadText(csv))) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (solve_ms < 0)
      solve_ms = int(std::find(cells.begin(), cells.end(), "solve_ms") - cells.begin());
    if (solve_ms < int(cells.size())) cells.erase(cells.begin() + solve_ms);
    std::string row;
    for (const std::string& c : cells) row += c + ",";
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json SummaryWithoutTimes(const fs::path& file) {
  nlohmann::json summary = nlohmann::json::parse(ReadText(file));
  summary.erase("mpc_median_ms");
  summary.erase("mpc_p95_ms");
  return summary;
}

TEST(RenderPlayCli, AScriptedSessionRecordsKeysWhoseReplayWalksTheSameTrajectory) {
  if (!HaveCommand("xvfb-run") || !HaveCommand("xdotool")) {
    GTEST_SKIP() << "needs xvfb-run and xdotool (setup.sh test installs them)";
  }
  const TempDir dir;
  const fs::path scene = WriteShortCorridor(dir);
  const Output session = PlayScripted(dir, scene, {"Up", "Up", "Up", "Left", "w", "a", "Right"});
  ASSERT_EQ(session.exit_code, 0) << session.err << ReadText(dir / "play.err");
  // Nothing but play's own lines on stderr: Qt found its XDG_RUNTIME_DIR.
  for (const std::string& line : Lines(ReadText(dir / "play.err"))) {
    EXPECT_THAT(line, StartsWith("evacsim play: "));
  }
  const KeyScript played = evacsim::engine::ReadKeyScript(dir / "k.keys");
  EXPECT_TRUE(Holds(played, Key::kForward));
  EXPECT_TRUE(Holds(played, Key::kTurnLeft));
  EXPECT_TRUE(Holds(played, Key::kTurnRight));
  EXPECT_FALSE(Holds(played, Key::kBack));

  const Output replay =
      Evacsim("run " + Quote(scene.string()) + " --human keys --keys " +
              Quote((dir / "k.keys").string()) + " --out " + Quote((dir / "r").string()));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const std::vector<std::string> live = RowsWithoutSolveMs(dir / "o" / "trajectory.csv");
  ASSERT_EQ(live.size(), 81u);  // the header and 8 s of 0.1 s steps
  EXPECT_EQ(RowsWithoutSolveMs(dir / "r" / "trajectory.csv"), live);
  EXPECT_EQ(SummaryWithoutTimes(dir / "r" / "summary.json"),
            SummaryWithoutTimes(dir / "o" / "summary.json"));
  EXPECT_NE(live.back().substr(live.back().find(',')), live[1].substr(live[1].find(',')))
      << "the person never moved";
}

TEST(PlayCli, WithoutADisplayItSaysSoInOneLineAndMakesNothing) {
  const TempDir dir;
  const Output o =
      RunCommand("env -u DISPLAY -u WAYLAND_DISPLAY " + Quote(EVACSIM_BINARY) +
                 " play scenes/corridor_l.yaml --record-keys " + Quote((dir / "k.keys").string()) +
                 " --out " + Quote((dir / "o").string()));
  EXPECT_NE(o.exit_code, 0);
  ASSERT_EQ(Lines(o.err).size(), 1u) << o.err;
  EXPECT_THAT(o.err, StartsWith("evacsim: play: no display (DISPLAY is not set)"));
  EXPECT_THAT(o.err, HasSubstr("evacsim run SCENE --human keys --keys FILE"));
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_FALSE(fs::exists(dir / "k.keys"));
}

// A display that is named (even one that is not there) gets to the scene: a
// 2D world has no view to walk in.
TEST(PlayCli, A2dSceneIsRefusedInOneLine) {
  const TempDir dir;
  const Output o = RunCommand("env DISPLAY=:9999 " + Quote(EVACSIM_BINARY) +
                              " play scenes/simple.yaml --out " + Quote((dir / "o").string()));
  EXPECT_NE(o.exit_code, 0);
  ASSERT_EQ(Lines(o.err).size(), 1u) << o.err;
  EXPECT_THAT(o.err, HasSubstr("play needs a mesh world"));
  EXPECT_FALSE(fs::exists(dir / "o"));
}

}  // namespace
