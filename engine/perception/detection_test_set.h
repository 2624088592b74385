// A seeded test set for the UAV detector: the person's first-person views of
// a mesh scene (the campus) at every messiness level, the UAV placed by pose,
// rendered off-screen, with the truth taken from the poses and the pixels
// (DESIGN.md, "Seeing the UAV").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "engine/perception/uav_detector.h"
#include "engine/render/actors.h"
#include "engine/render/camera.h"

namespace evacsim::engine {

enum class DetectionCaseKind {
  kOpen,  // the UAV anywhere in view, at 0.8 to 20 m, mostly in the eye's line of sight
  kEdge,  // the UAV just beyond an edge that hides part of it: a door frame, a wall's end
};
const char* ToString(DetectionCaseKind kind);  // open, edge

struct DetectionCase {
  DetectionCaseKind kind = DetectionCaseKind::kOpen;
  int world = 0;  // the messiness level's index: zero, medium, high
  Actors actors;  // the person's feet and yaw, the UAV's pose
};

// What the image of a case shows of the UAV.
struct DetectionTruth {
  double bearing_rad = 0.0;       // the UAV's centre projected; left positive
  double elevation_rad = 0.0;     // up positive
  double range_m = 0.0;           // eye to the UAV's centre
  cv::Rect2d box;                 // the model's vertices projected
  int full_pixels = 0;            // the UAV's pixels with nothing in front of it
  double visible_fraction = 0.0;  // of those, the ones the render shows
};

struct DetectionSample {
  DetectionCase c;
  DetectionTruth truth;
  cv::Mat with_uav;     // BGR, the camera's size
  cv::Mat without_uav;  // the same view with no UAV drawn: a negative
};

struct DetectionTestSetParams {
  ImageCamera camera;       // the person's view (its eye height is the scene's)
  double edge_share = 0.3;  // of the cases, the ones placed at an edge
};

class DetectionTestSet {
 public:
  // Loads the scene's world at the three messiness levels (furniture drawn
  // from `seed`) and makes the off-screen context; throws SceneError or
  // RenderError. One lives per process at a time (it owns the GL context).
  DetectionTestSet(const std::filesystem::path& scene, std::uint64_t seed,
                   const DetectionTestSetParams& params = {});
  ~DetectionTestSet();

  // `count` cases from `seed`, cycling through the worlds: poses only.
  std::vector<DetectionCase> Draw(int count, std::uint64_t seed) const;
  // The case rendered with and without the UAV, and its truth.
  DetectionSample Render(const DetectionCase& c);
  Camera CameraOf(const DetectionCase& c) const;
  const ImageCamera& camera() const { return params_.camera; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  DetectionTestSetParams params_;
};

}  // namespace evacsim::engine
