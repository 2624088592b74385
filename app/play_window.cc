#include "app/play_window.h"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <opencv2/highgui.hpp>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace evacsim::app {

namespace {

bool IsSet(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0';
}

// A folder only this user may enter (mkdtemp makes it 0700), as
// XDG_RUNTIME_DIR must be; empty when the variable is set already.
std::filesystem::path MakeRuntimeDir() {
  if (IsSet("XDG_RUNTIME_DIR")) return {};
  std::string dir = (std::filesystem::temp_directory_path() / "evacsim-play-XXXXXX").string();
  if (mkdtemp(dir.data()) == nullptr) {
    throw std::runtime_error("cannot make a folder for XDG_RUNTIME_DIR in " + dir + ": " +
                             std::strerror(errno));
  }
  setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
  return dir;
}

}  // namespace

bool DisplayExists() {
  return IsSet("DISPLAY") || IsSet("WAYLAND_DISPLAY");
}

PlayWindow::PlayWindow(std::string title)
    : runtime_dir_(MakeRuntimeDir()), title_(std::move(title)) {
  // GUI_NORMAL: no toolbar or status bar (Qt), only the frame.
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
}

PlayWindow::~PlayWindow() {
  cv::destroyAllWindows();
  cv::waitKey(1);  // lets the toolkit take the window down
  if (runtime_dir_.empty()) return;
  std::error_code ignored;  // a folder left in /tmp is no reason to fail the run
  std::filesystem::remove_all(runtime_dir_, ignored);
  unsetenv("XDG_RUNTIME_DIR");
}

void PlayWindow::Show(const cv::Mat& frame) {
  cv::imshow(title_, frame);
}

std::vector<int> PlayWindow::KeysUntil(std::chrono::steady_clock::time_point deadline) {
  using std::chrono::milliseconds;
  std::vector<int> keys;
  do {
    const auto left =
        std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
    const int code = cv::waitKeyEx(static_cast<int>(std::max<milliseconds::rep>(1, left.count())));
    if (code != -1) keys.push_back(code);
  } while (std::chrono::steady_clock::now() < deadline);
  return keys;
}

bool PlayWindow::Closed() const {
  return cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1.0;
}

}  // namespace evacsim::app
