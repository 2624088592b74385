// The rendering commands through the real binary, with DISPLAY unset: a
// still, frame sequences per view, and a video made of them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "tests/app/run_evacsim.h"

namespace {

namespace fs = std::filesystem;
using evacsim::testing::Lines;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::RunCommand;
using evacsim::testing::TempDir;
using ::testing::HasSubstr;

const std::string kCorridor = std::string(EVACSIM_SOURCE_DIR) + "/scenes/corridor_l.yaml";

// evacsim with no display at all: it must never touch X.
Output Headless(const std::string& args) {
  return RunCommand("env -u DISPLAY " + Quote(EVACSIM_BINARY) + " " + args);
}

TEST(RenderCli, TheBinaryRendersWithMesaAndNoDisplay) {
  const Output o = Headless("bench render --scene " + Quote(kCorridor) + " --frames 4");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(Lines(o.out).back());
  EXPECT_THAT(j.at("gl_version").get<std::string>(), HasSubstr("Mesa"));
  EXPECT_GT(j.at("fpv_fps").get<double>(), 0.0);
  EXPECT_GT(j.at("culled_ratio").get<double>(), 0.0);
}

TEST(RenderCli, RenderWritesAStillOfTheViewAtTheTime) {
  const TempDir dir;
  const Output o = Headless("render " + Quote(kCorridor) + " --view chase --time 5 --out " +
                            Quote((dir / "still.png").string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("chase at t = 5.0 s"));
  const cv::Mat still = cv::imread((dir / "still.png").string());
  ASSERT_FALSE(still.empty());
  EXPECT_EQ(still.size(), cv::Size(640, 480));
  // Drawn in its colours: the UAV's orange body (red over twice the green,
  // no blue) is in the chase view, which nothing else in the corridor has.
  int orange = 0;
  for (int y = 0; y < still.rows; ++y) {
    for (int x = 0; x < still.cols; ++x) {
      const cv::Vec3b p = still.at<cv::Vec3b>(y, x);
      orange += p[2] > 80 && p[2] > 2 * p[1] && p[0] < p[2] / 4 ? 1 : 0;
    }
  }
  EXPECT_GT(orange, 10);
}

TEST(RenderCli, FramesPerViewAndAVideoOfThem) {
  const TempDir dir;
  const fs::path frames = dir / "frames";
  const Output run = Headless("run " + Quote(kCorridor) + " --out " + Quote((dir / "o").string()) +
                              " --frames " + Quote(frames.string()) + " --views fpv,top");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto count = [](const fs::path& d) {
    return std::distance(fs::directory_iterator(d), fs::directory_iterator{});
  };
  const long steps =
      long(Lines(evacsim::testing::ReadText(dir / "o" / "trajectory.csv")).size()) - 1;
  EXPECT_EQ(count(frames / "fpv"), steps);
  EXPECT_EQ(count(frames / "top"), steps);
  EXPECT_TRUE(fs::exists(frames / "fpv" / "000000.png"));
  EXPECT_FALSE(fs::exists(frames.string() + ".partial"));
  const fs::path video = dir / "fpv.mp4";
  const Output v = Headless("video " + Quote((frames / "fpv").string()) + " --fps 10 --out " +
                            Quote(video.string()));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const Output probe = RunCommand(
      "ffprobe -v error -count_frames -select_streams v:0 "
      "-show_entries stream=codec_name,nb_read_frames -of csv=p=0 " +
      Quote(video.string()));
  EXPECT_EQ(Lines(probe.out).front(), "h264," + std::to_string(steps));
}

TEST(RenderCli, RenderingA2DSceneIsRefusedInOneLine) {
  const TempDir dir;
  const Output o =
      Headless("render " + Quote(std::string(EVACSIM_SOURCE_DIR) + "/scenes/simple.yaml") +
               " --out " + Quote((dir / "x.png").string()));
  EXPECT_NE(o.exit_code, 0);
  ASSERT_EQ(Lines(o.err).size(), 1u) << o.err;
  EXPECT_THAT(o.err, HasSubstr("needs a mesh world"));
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(RenderCli, BadFrameOptionsAreRefusedBeforeAnyOutput) {
  const TempDir dir;
  const std::string simple = std::string(EVACSIM_SOURCE_DIR) + "/scenes/simple.yaml";
  for (const std::string& args :
       {"run " + Quote(simple) + " --frames " + Quote((dir / "f").string()),
        "run " + Quote(kCorridor) + " --frames " + Quote((dir / "f").string()) +
            " --views fpv,sideways"}) {
    SCOPED_TRACE(args);
    const Output o = Headless(args + " --out " + Quote((dir / "out").string()));
    EXPECT_NE(o.exit_code, 0);
    ASSERT_EQ(Lines(o.err).size(), 1u) << o.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "f"));
  }
}

}  // namespace
