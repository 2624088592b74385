#include "engine/perception/uav_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {
namespace {

// The marker colours as OpenCV's 8-bit HSV sees them (hue 0..179). The
// shading scales a colour's RGB, which keeps its hue and saturation; the
// buildings' own colours stay below saturation 160 (of 255), the furniture's
// brown at 153 (0.6).
struct HueBand {
  int lo, hi;
};
constexpr HueBand kOrange{4, 20};      // the body and top plate (255, 100, 0): hue 12
constexpr HueBand kCyan{86, 102};      // the front rotor guards (0, 220, 255): hue 94
constexpr HueBand kMagenta{152, 170};  // the back ones (255, 0, 170): hue 160
constexpr int kMinSaturation = 180;
constexpr int kMinValue = 60;  // the darkest shading is 0.45 of the colour

// The horizontal apparent width of the UAV is its span seen from straight
// ahead, up to sqrt(2) * (span - rotor) + rotor seen along a diagonal; the
// range is taken at their mean.
constexpr double kMeanWidthPerSpan = 1.15;

// Marker pixels of each kind: 1 orange, 2 cyan, 4 magenta, 0 none.
cv::Mat MarkerKinds(const cv::Mat& bgr) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat kinds(bgr.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* in = hsv.ptr<cv::Vec3b>(y);
    unsigned char* out = kinds.ptr<unsigned char>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      const int h = in[x][0], s = in[x][1], v = in[x][2];
      if (s < kMinSaturation || v < kMinValue) continue;
      if (h >= kOrange.lo && h <= kOrange.hi)
        out[x] = 1;
      else if (h >= kCyan.lo && h <= kCyan.hi)
        out[x] = 2;
      else if (h >= kMagenta.lo && h <= kMagenta.hi)
        out[x] = 4;
    }
  }
  return kinds;
}

struct Blob {
  cv::Rect box;
  int pixels = 0;
};

// Gap between two boxes (0 if they touch or overlap), the larger of x and y.
int Gap(const cv::Rect& a, const cv::Rect& b) {
  const int gx = std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
  const int gy = std::max({0, b.y - (a.y + a.height), a.y - (b.y + b.height)});
  return std::max(gx, gy);
}

// The UAV's parts are apart in the image (dark arms between coloured rotors
// and body): from the largest blob, blobs nearer than the group's own size
// join it until none does.
Blob GroupAroundLargest(std::vector<Blob> blobs) {
  std::sort(blobs.begin(), blobs.end(),
            [](const Blob& a, const Blob& b) { return a.pixels > b.pixels; });
  Blob group = blobs.front();
  std::vector<bool> used(blobs.size(), false);
  used[0] = true;
  for (bool grew = true; grew;) {
    grew = false;
    const int reach = std::max(3, std::max(group.box.width, group.box.height));
    for (size_t i = 1; i < blobs.size(); ++i) {
      if (used[i] || Gap(group.box, blobs[i].box) > reach) continue;
      used[i] = true;
      group.box |= blobs[i].box;
      group.pixels += blobs[i].pixels;
      grew = true;
    }
  }
  return group;
}

// The marker kinds in a group's box, and the box of its body's orange
// within it (empty if none).
struct GroupColours {
  int kinds = 0;
  cv::Rect body;
};

GroupColours ColoursIn(const cv::Mat& roi) {
  GroupColours c;
  int x0 = roi.cols, y0 = roi.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < roi.rows; ++y) {
    const unsigned char* row = roi.ptr<unsigned char>(y);
    for (int x = 0; x < roi.cols; ++x) {
      c.kinds |= row[x];
      if (row[x] != 1) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 >= 0) c.body = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  return c;
}

}  // namespace

double ImageCamera::FocalPx() const {
  return 0.5 * width / std::tan(0.5 * fov_x_deg * M_PI / 180.0);
}

void UavDetectorParams::Validate() const {
  CheckParameter("detector.span", span_m, span_m > 0.0);
  CheckParameter("detector.body", body_m, body_m > 0.0 && body_m <= span_m);
  CheckParameter("detector.min_pixels", min_pixels, min_pixels >= 1);
}

UavDetector::UavDetector(const UavDetectorParams& params) : params_(params) {
  params_.Validate();
}

UavDetection UavDetector::Detect(const cv::Mat& bgr, const ImageCamera& camera) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != camera.width || bgr.rows != camera.height) {
    throw std::invalid_argument("UavDetector: the image is not " + std::to_string(camera.width) +
                                "x" + std::to_string(camera.height) + " BGR");
  }
  UavDetection d;
  const cv::Mat kinds = MarkerKinds(bgr);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(kinds > 0, labels, stats, centroids, 8, CV_32S);
  std::vector<Blob> blobs;
  for (int i = 1; i < n; ++i) {
    blobs.push_back(
        {cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                  stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)),
         stats.at<int>(i, cv::CC_STAT_AREA)});
  }
  if (blobs.empty()) return d;
  const Blob uav = GroupAroundLargest(std::move(blobs));
  if (uav.pixels < params_.min_pixels) return d;

  const GroupColours colours = ColoursIn(kinds(uav.box));
  const double f = camera.FocalPx();
  d.seen = true;
  // The body is at the UAV's centre, where the rotors around it need not be
  // (perspective, a rotor hidden): its box, where it shows, gives the bearing.
  const cv::Rect centre = colours.body.area() > 0 ? colours.body + uav.box.tl() : uav.box;
  // Pixel centres: the box covers [x, x + width) so its middle is at x + width / 2.
  d.center_px = cv::Point2d(centre.x + 0.5 * centre.width, centre.y + 0.5 * centre.height);
  d.bearing_rad = std::atan((0.5 * camera.width - d.center_px.x) / f);
  d.elevation_rad = std::atan((0.5 * camera.height - d.center_px.y) / f);
  d.size_px = uav.box.width;
  // The range from the span when rotors widen the group beyond the body,
  // else (rotors too thin to show, or hidden) from the body's own width.
  const bool rotors = (colours.kinds & 6) != 0 && uav.box.width > 2 * colours.body.width;
  d.range_m = rotors ? f * kMeanWidthPerSpan * params_.span_m / uav.box.width
                     : f * params_.body_m / std::max(1, colours.body.width);
  const int kinds_seen =
      (colours.kinds & 1) + ((colours.kinds >> 1) & 1) + ((colours.kinds >> 2) & 1);
  d.confidence = std::min(1.0, uav.pixels / 12.0) * (kinds_seen + 1) / 4.0;
  return d;
}

}  // namespace evacsim::engine
