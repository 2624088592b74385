// H.264 video in an MP4 file, written by OpenCV's FFmpeg backend (libavcodec
// in this process: no ffmpeg program is run).
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>

namespace cv {
class VideoWriter;
}

namespace evacsim::engine {

// Frames go to a temporary file beside the target, which Finish renames into
// place: a failed or abandoned video leaves no partial file.
class Mp4Writer {
 public:
  // Throws std::invalid_argument unless both sides are even (H.264 in
  // yuv420p needs them so) and positive and fps is finite and > 0; and
  // std::runtime_error naming `file` when the video cannot be opened, e.g.
  // when this OpenCV build cannot write H.264 MP4.
  Mp4Writer(const std::filesystem::path& file, cv::Size frame_size, double fps);
  // Removes the temporary file unless Finish succeeded.
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // One 8-bit BGR frame of the size given (else std::invalid_argument).
  void Write(const cv::Mat& frame);
  // Closes the video and renames it to the target; throws std::runtime_error
  // naming the file on failure (and then leaves no file).
  void Finish();

 private:
  std::filesystem::path file_;
  std::filesystem::path partial_;
  cv::Size size_;
  std::unique_ptr<cv::VideoWriter> writer_;
  bool finished_ = false;
};

}  // namespace evacsim::engine
