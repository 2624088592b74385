#include "engine/recording/frame_sequence.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "engine/common/atomic_file.h"
#include "engine/pictures/canvas.h"
#include "engine/pictures/video.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;

std::string FrameName(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.png", i);
  return name;
}

void Progress(std::ostream* out, const char* what, std::size_t done, std::size_t total) {
  if (!out || total == 0) return;
  const std::size_t tenth = std::max<std::size_t>(1, total / 10);
  if (done % tenth == 0 || done == total) {
    *out << what << ": " << done << " / " << total << " frames\n" << std::flush;
  }
}

// Moves `built` to `target`, replacing what was there.
void ReplaceDirectory(const fs::path& built, const fs::path& target) {
  const fs::path old = target.string() + ".old";
  std::error_code ec;
  fs::remove_all(old, ec);
  if (fs::exists(target)) fs::rename(target, old);
  fs::rename(built, target);
  fs::remove_all(old, ec);
}

}  // namespace

void WriteFrameSequences(TrialRenderer& renderer, const std::vector<Actors>& actors,
                         const std::vector<double>& times, const std::vector<FrameView>& views,
                         const fs::path& target, std::ostream* progress) {
  // "frames/" names the folder "frames": its siblings are frames.partial and frames.old.
  fs::path dir = target.lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();
  const fs::path built = dir.string() + ".partial";
  std::error_code ec;
  fs::remove_all(built, ec);
  for (const FrameView& v : views) fs::create_directories(built / v.Name());
  try {
    for (std::size_t i = 0; i < actors.size(); ++i) {
      for (const FrameView& v : views) {
        WriteFileAtomically(built / v.Name() / FrameName(i),
                            EncodePng(renderer.Render(v, actors[i], times[i])));
      }
      Progress(progress, "frames", i + 1, actors.size());
    }
    ReplaceDirectory(built, dir);
  } catch (...) {
    fs::remove_all(built, ec);
    throw;
  }
}

void WriteCompositeVideo(TrialRenderer& renderer, const std::vector<Actors>& actors,
                         const std::vector<double>& times, const fs::path& file, double fps,
                         std::ostream* progress) {
  FrameView composite;
  composite.composite = true;
  std::unique_ptr<Mp4Writer> writer;
  for (std::size_t i = 0; i < actors.size(); ++i) {
    const cv::Mat frame = renderer.Render(composite, actors[i], times[i]);
    if (!writer) writer = std::make_unique<Mp4Writer>(file, frame.size(), fps);
    writer->Write(frame);
    Progress(progress, "video", i + 1, actors.size());
  }
  if (!writer) throw std::runtime_error(file.string() + ": no frames to write");
  writer->Finish();
}

void EncodeFrames(const fs::path& dir, double fps, const fs::path& file) {
  std::vector<fs::path> frames;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".png") frames.push_back(entry.path());
  }
  if (ec) throw std::runtime_error(dir.string() + ": cannot read the folder: " + ec.message());
  if (frames.empty()) throw std::runtime_error(dir.string() + ": no PNG frames in the folder");
  std::sort(frames.begin(), frames.end());
  std::unique_ptr<Mp4Writer> writer;
  for (const fs::path& f : frames) {
    const cv::Mat frame = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (frame.empty()) throw std::runtime_error(f.string() + ": not a readable PNG frame");
    if (!writer) writer = std::make_unique<Mp4Writer>(file, frame.size(), fps);
    try {
      writer->Write(frame);
    } catch (const std::invalid_argument&) {
      throw std::runtime_error(f.string() + ": frame size differs from the first frame's");
    }
  }
  writer->Finish();
}

}  // namespace evacsim::engine
