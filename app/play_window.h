// play's window (OpenCV highgui): shows the frames and gathers the keys
// pressed. highgui reports presses only (a held key repeats), never releases.
#pragma once

#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace evacsim::app {

// DISPLAY or WAYLAND_DISPLAY is set and not empty.
bool DisplayExists();

class PlayWindow {
 public:
  // Opens the window. Qt wants XDG_RUNTIME_DIR: when it is unset, a private
  // folder is made for it (and removed with the window), so that stderr
  // stays free of Qt's warning.
  explicit PlayWindow(std::string title);
  ~PlayWindow();
  PlayWindow(const PlayWindow&) = delete;
  PlayWindow& operator=(const PlayWindow&) = delete;

  void Show(const cv::Mat& frame);
  // The codes of the keys pressed until `deadline` (cv::waitKeyEx's), waiting
  // for them; past the deadline it still looks once, so the window stays live.
  std::vector<int> KeysUntil(std::chrono::steady_clock::time_point deadline);
  // The person closed it (after the first Show).
  bool Closed() const;

 private:
  std::filesystem::path runtime_dir_;  // made here; empty when XDG_RUNTIME_DIR was set
  std::string title_;
};

}  // namespace evacsim::app
