#include "engine/pictures/trial_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "engine/pictures/offline_map_picture.h"
#include "engine/pictures/video.h"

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

  Mp4Writer video(file, trails.size(), options.speed / setup.config.dt_s);
  const bool uav = HasUav(result);
  const double uav_radius = std::max(3.0, 0.25 / frame.metres_per_pixel);
  Pose2 human = setup.config.human_start;
  Eigen::Vector2d drone = setup.config.uav_start.head<2>();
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
    video.Write(image);
  }
  video.Finish();
}

}  // namespace evacsim::engine
