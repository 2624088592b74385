#include "engine/pictures/video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/pictures/canvas.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ListDir;
using testing::TempDir;

constexpr Rgb kRed{220, 0, 0};

// Frame i: white, with a red square 12 pixels a side whose left edge is at 4 i.
cv::Mat Frame(int i) {
  cv::Mat frame = MakeCanvas(64, 48);
  cv::rectangle(frame, cv::Rect(4 * i, 18, 12, 12), ToScalar(kRed), cv::FILLED);
  return frame;
}

// Whether H.264's losses kept the colour of pixel (x, y).
bool Near(const cv::Mat& frame, int x, int y, Rgb c) {
  const Rgb got = ColorAt(frame, x, y);
  return std::abs(got.r - c.r) < 40 && std::abs(got.g - c.g) < 40 && std::abs(got.b - c.b) < 40;
}

TEST(Mp4Writer, WritesH264FramesThatReadBack) {
  const TempDir dir;
  const fs::path file = dir / "v.mp4";
  {
    Mp4Writer video(file, {64, 48}, 10.0);
    for (int i = 0; i < 12; ++i) video.Write(Frame(i));
    EXPECT_FALSE(fs::exists(file));  // only the temporary file so far
    video.Finish();
  }
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("v.mp4"));

  cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 64);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 48);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_COUNT), 12);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 10.0, 1e-6);
  const int avc1 = cv::VideoWriter::fourcc('a', 'v', 'c', '1');
  const int h264 = cv::VideoWriter::fourcc('h', '2', '6', '4');
  const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  EXPECT_TRUE(fourcc == avc1 || fourcc == h264) << fourcc;
  std::vector<cv::Mat> frames;
  for (cv::Mat frame; capture.read(frame);) frames.push_back(frame.clone());
  ASSERT_EQ(frames.size(), 12u);
  // Frame 7's square covers x 28..39: red there, white either side.
  EXPECT_TRUE(Near(frames[7], 33, 23, kRed)) << ColorAt(frames[7], 33, 23);
  EXPECT_TRUE(Near(frames[7], 20, 23, {255, 255, 255})) << ColorAt(frames[7], 20, 23);
  EXPECT_TRUE(Near(frames[7], 48, 23, {255, 255, 255})) << ColorAt(frames[7], 48, 23);
  EXPECT_TRUE(Near(frames[0], 5, 23, kRed));
  EXPECT_TRUE(Near(frames[0], 33, 23, {255, 255, 255}));
}

TEST(Mp4Writer, AbandonedVideoLeavesNoFile) {
  const TempDir dir;
  {
    Mp4Writer video(dir / "v.mp4", {64, 48}, 10.0);
    video.Write(Frame(0));
    video.Write(Frame(1));
  }  // never finished: a failed run
  EXPECT_TRUE(ListDir(dir.path()).empty());
}

TEST(Mp4Writer, RefusesOddSizesBadRatesAndWrongFrames) {
  const TempDir dir;
  const fs::path file = dir / "v.mp4";
  EXPECT_THROW(Mp4Writer(file, {63, 48}, 10.0), std::invalid_argument);  // H.264 needs even sides
  EXPECT_THROW(Mp4Writer(file, {64, 47}, 10.0), std::invalid_argument);
  EXPECT_THROW(Mp4Writer(file, {0, 0}, 10.0), std::invalid_argument);
  EXPECT_THROW(Mp4Writer(file, {64, 48}, 0.0), std::invalid_argument);
  Mp4Writer video(file, {64, 48}, 10.0);
  EXPECT_THROW(video.Write(MakeCanvas(32, 48)), std::invalid_argument);
  EXPECT_THROW(video.Write(cv::Mat(48, 64, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST(Mp4Writer, UnwritableFolderFailsNamingTheFile) {
  const TempDir dir;
  const fs::path file = dir / "missing" / "v.mp4";
  try {
    Mp4Writer video(file, {64, 48}, 10.0);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ": cannot write H.264 MP4 video"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_TRUE(ListDir(dir.path()).empty());
}

}  // namespace
}  // namespace evacsim::engine
