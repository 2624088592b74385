#include "engine/pictures/trial_picture.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "engine/pictures/offline_map_picture.h"

namespace evacsim::engine {

namespace fs = std::filesystem;

namespace {

// What every picture of the trial shows: the ellipses, the turning points,
// the UAV's route, the start and the exit. `inflated` receives the map's
// inflated grid, which the content points to.
MapPictureContent Background(const TrialSetup& setup, guidance::OccupancyGrid* inflated) {
  MapPictureContent c;
  c.ellipses = setup.ellipses;
  if (setup.map) {
    *inflated = InflatedGrid(*setup.map);
    c.inflated = inflated;
    for (const guidance::TurningPoint& t : setup.map->turns()) {
      c.turns.push_back({t.position, guidance::ToString(t.type)});
    }
  }
  c.route.push_back(setup.config.uav_start.head<2>());
  c.route.insert(c.route.end(), setup.route.waypoints.begin(), setup.route.waypoints.end());
  c.start = setup.config.human_start.position;
  c.goal = setup.config.exit;
  return c;
}

bool HasUav(const TrialResult& result) {
  for (const TrialStep& s : result.steps) {
    if (!s.uav.isZero()) return true;
  }
  return false;
}

}  // namespace

cv::Mat DrawTrialPicture(const TrialSetup& setup, const TrialResult& result, int max_pixels) {
  guidance::OccupancyGrid inflated;
  MapPictureContent c = Background(setup, &inflated);
  c.human_path.push_back(setup.config.human_start.position);
  for (const TrialStep& s : result.steps) c.human_path.push_back(s.human.position);
  if (HasUav(result)) {
    c.uav_path.push_back(setup.config.uav_start.head<2>());
    for (const TrialStep& s : result.steps) c.uav_path.push_back(s.uav.head<2>());
  }
  return DrawMapPicture(*setup.grid, c, max_pixels);
}

void VideoOptions::Validate() const {
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("video speed must be > 0 (got " + std::to_string(speed) + ")");
  }
  if (max_pixels < 16) {
    throw std::invalid_argument("video size must be at least 16 pixels (got " +
                                std::to_string(max_pixels) + ")");
  }
}

namespace {

// An ffmpeg process reading raw RGB frames on its standard input. Started
// without a shell, so that no file name needs quoting.
class FfmpegPipe {
 public:
  FfmpegPipe(int width, int height, double fps, const fs::path& out) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    const std::string rate = std::to_string(fps);
    const std::string path = out.string();
    std::vector<const char*> argv = {
        "ffmpeg",     "-nostdin",   "-loglevel", "error",     "-y",         "-f",
        "rawvideo",   "-pix_fmt",   "bgr24",     "-s",        size.c_str(), "-r",
        rate.c_str(), "-i",         "pipe:0",    "-c:v",      "libx264",    "-preset",
        "veryfast",   "-pix_fmt",   "yuv420p",   "-movflags", "+faststart", "-f",
        "mp4",        path.c_str(), nullptr};
    pid_ = fork();
    if (pid_ < 0) {
      close(fds[0]);
      close(fds[1]);
      throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    }
    if (pid_ == 0) {
      dup2(fds[0], STDIN_FILENO);
      close(fds[0]);
      close(fds[1]);
      execvp("ffmpeg", const_cast<char* const*>(argv.data()));
      _exit(127);  // not found
    }
    close(fds[0]);
    fd_ = fds[1];
  }
  ~FfmpegPipe() {
    if (fd_ >= 0 || pid_ > 0) Finish();
  }

  // False once ffmpeg has stopped reading (it failed). `frame` is continuous.
  bool Write(const cv::Mat& frame) {
    const size_t size = frame.total() * frame.elemSize();
    size_t done = 0;
    while (done < size) {
      const ssize_t n = write(fd_, frame.data + done, size - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += size_t(n);
    }
    return true;
  }
  // Closes the pipe and waits: ffmpeg's exit status (127: not installed).
  int Finish() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    int status = 0;
    while (pid_ > 0 && waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
};

// Ignores SIGPIPE while alive: a failing ffmpeg must give an error, not kill
// the run.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() { old_ = signal(SIGPIPE, SIG_IGN); }
  ~IgnoreSigpipe() { signal(SIGPIPE, old_); }

 private:
  void (*old_)(int);
};

// The font scale of the clock in the video's top-left corner.
constexpr double kClockScale = 0.6;

void DrawPerson(cv::Mat& image, const PixelFrame& frame, const Pose2& pose,
                const ConeHumanParams& params) {
  const Eigen::Vector2d at = frame.ToPixel(pose.position);
  // The cone of view, drawn 2 m long (its full range would cover the map).
  const double half = 0.5 * DegToRad(params.fov_deg);
  for (double side : {-1.0, 1.0}) {
    const double a = pose.yaw + side * half;
    const Eigen::Vector2d tip = pose.position + 2.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
    DrawLine(image, at, frame.ToPixel(tip), map_colors::kHumanPath);
  }
  FillCircle(image, at, std::max(3.0, 0.3 / frame.metres_per_pixel), map_colors::kHumanPath);
}

}  // namespace

void WriteTrialVideo(const TrialSetup& setup, const TrialResult& result, const fs::path& file,
                     const VideoOptions& options) {
  options.Validate();
  if (result.steps.empty()) throw std::runtime_error(file.string() + ": the trial has no step");
  guidance::OccupancyGrid inflated;
  MapPictureContent content = Background(setup, &inflated);
  content.legend = false;
  const cv::Mat background = DrawMapPicture(*setup.grid, content, options.max_pixels);
  const PixelFrame frame = MapPictureFrame(*setup.grid, options.max_pixels);
  // H.264 in yuv420p needs even sides: the frame is padded by a white pixel.
  cv::Mat trails;
  cv::copyMakeBorder(background, trails, 0, background.rows % 2, 0, background.cols % 2,
                     cv::BORDER_CONSTANT, ToScalar(map_colors::kFree));

  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".partial.mp4");
  IgnoreSigpipe ignore_sigpipe;
  FfmpegPipe ffmpeg(trails.cols, trails.rows, options.speed / setup.config.dt_s, tmp);
  const bool uav = HasUav(result);
  const double uav_radius = std::max(3.0, 0.25 / frame.metres_per_pixel);
  Pose2 human = setup.config.human_start;
  Eigen::Vector2d drone = setup.config.uav_start.head<2>();
  bool ok = true;
  cv::Mat image;
  for (const TrialStep& s : result.steps) {
    DrawLine(trails, frame.ToPixel(human.position), frame.ToPixel(s.human.position),
             map_colors::kHumanPath, 2);
    if (uav) {
      DrawLine(trails, frame.ToPixel(drone), frame.ToPixel(s.uav.head<2>()), map_colors::kUavPath,
               2);
    }
    human = s.human;
    drone = s.uav.head<2>();
    trails.copyTo(image);
    if (uav && s.visible) {
      DrawLine(image, frame.ToPixel(human.position), frame.ToPixel(drone), Rgb{0, 190, 0});
    }
    DrawPerson(image, frame, human, setup.config.human);
    if (uav) FillCircle(image, frame.ToPixel(drone), uav_radius, map_colors::kUavPath);
    char label[64];
    std::snprintf(label, sizeof label, "t = %.1f s", s.t + setup.config.dt_s);
    const cv::Size text = TextSize(label, kClockScale);
    cv::rectangle(image, cv::Rect(4, 4, text.width + 8, text.height + 8),
                  ToScalar(map_colors::kFree), cv::FILLED);
    DrawText(image, {8, 8}, label, map_colors::kOutline, kClockScale);
    if (!(ok = ffmpeg.Write(image))) break;
  }
  const int status = ffmpeg.Finish();
  std::error_code ec;
  if (!ok || status != 0) {
    fs::remove(tmp, ec);
    throw std::runtime_error(file.string() + ": " +
                             (status == 127
                                  ? std::string("cannot run ffmpeg (is it installed?)")
                                  : "ffmpeg failed (exit status " + std::to_string(status) + ")"));
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw std::runtime_error(file.string() + ": cannot write (" + why + ")");
  }
}

}  // namespace evacsim::engine
