#include "engine/pictures/video.h"

#include <algorithm>
#include <cmath>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

namespace evacsim::engine {

namespace fs = std::filesystem;

namespace {

bool HasFfmpegWriter() {
  const auto backends = cv::videoio_registry::getWriterBackends();
  return std::find(backends.begin(), backends.end(), cv::CAP_FFMPEG) != backends.end();
}

}  // namespace

Mp4Writer::Mp4Writer(const fs::path& file, cv::Size frame_size, double fps)
    : file_(file),
      // FFmpeg picks the container by the name's extension: MP4.
      partial_(file.parent_path() / ("." + file.filename().string() + ".partial.mp4")),
      size_(frame_size) {
  if (size_.width <= 0 || size_.height <= 0 || size_.width % 2 != 0 || size_.height % 2 != 0) {
    throw std::invalid_argument(file_.string() + ": H.264 frames need even sides (got " +
                                std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                                ")");
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument(file_.string() + ": the frame rate must be > 0 (got " +
                                std::to_string(fps) + ")");
  }
  if (!HasFfmpegWriter()) {
    throw std::runtime_error(file_.string() +
                             ": cannot write H.264 MP4 video: this OpenCV build has no FFmpeg "
                             "video writer");
  }
  writer_ = std::make_unique<cv::VideoWriter>();
  try {
    writer_->open(partial_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                  fps, size_);
  } catch (const cv::Exception&) {  // reported as not opened, below
  }
  if (!writer_->isOpened()) {
    std::error_code ec;
    fs::remove(partial_, ec);
    throw std::runtime_error(file_.string() +
                             ": cannot write H.264 MP4 video: OpenCV's FFmpeg writer did not open "
                             "(no H.264 encoder in this build, or the folder is not writable)");
  }
}

Mp4Writer::~Mp4Writer() {
  if (finished_) return;
  writer_->release();
  std::error_code ec;
  fs::remove(partial_, ec);
}

void Mp4Writer::Write(const cv::Mat& frame) {
  if (frame.type() != CV_8UC3 || frame.size() != size_) {
    throw std::invalid_argument(file_.string() + ": a video frame must be 8-bit BGR of " +
                                std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  writer_->write(frame);
}

void Mp4Writer::Finish() {
  writer_->release();
  std::error_code ec;
  const auto size = fs::file_size(partial_, ec);
  if (ec || size == 0) {
    fs::remove(partial_, ec);
    throw std::runtime_error(file_.string() + ": cannot write the video (nothing was written)");
  }
  fs::rename(partial_, file_, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(partial_, ec);
    throw std::runtime_error(file_.string() + ": cannot write (" + why + ")");
  }
  finished_ = true;
}

}  // namespace evacsim::engine
