// Finds the guiding UAV in a first-person image, from its pixels alone: the
// saturated orange of its body and the cyan and magenta of its rotor guards,
// colours the buildings it flies in do not have (DESIGN.md, "Seeing the UAV").
#pragma once

#include <opencv2/core.hpp>

namespace evacsim::engine {

// The pinhole camera the image was taken with: its size and horizontal field
// of view (square pixels, principal point at the centre).
struct ImageCamera {
  int width = 320;
  int height = 240;
  double fov_x_deg = 70.0;
  double FocalPx() const;  // (width / 2) / tan(fov_x / 2)
};

struct UavDetection {
  bool seen = false;
  double bearing_rad = 0.0;    // horizontal, positive to the left of the view's centre
  double elevation_rad = 0.0;  // vertical, positive above it
  cv::Point2d center_px;       // where it is in the image (x right, y down)
  double size_px = 0.0;        // apparent width: rotor rim to rotor rim
  double range_m = 0.0;        // from size_px and the UAV's span
  double confidence = 0.0;     // 0..1: how much marker colour, of how many kinds
};

struct UavDetectorParams {
  double span_m = 0.5;    // the UAV's rotor-rim-to-rim extent (UavModelParams::span_m)
  double body_m = 0.2;    // its orange body's width (UavModel: 0.4 of the span)
  int min_pixels = 2;     // marker pixels, at least, in a detection
  void Validate() const;  // throws std::invalid_argument naming the field
};

class UavDetector {
 public:
  explicit UavDetector(const UavDetectorParams& params = {});
  // The UAV in a BGR image taken with `camera` (the image's size must be the
  // camera's); seen = false when there is none.
  UavDetection Detect(const cv::Mat& bgr, const ImageCamera& camera) const;

 private:
  UavDetectorParams params_;
};

}  // namespace evacsim::engine
