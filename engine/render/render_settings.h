// The cameras of the rendered views and the image size: the scene's
// `render` block, every field with its default here.
#pragma once

#include <string>

namespace evacsim::engine {

enum class View { kFpv, kChase, kSide, kTop };
const char* ToString(View view);  // fpv, chase, side, top
bool ParseView(const std::string& text, View* view);

struct ViewCamera {
  double fov_deg;     // horizontal field of view
  double distance_m;  // chase: behind the UAV; side: beside the pair; fpv: unused
  double height_m;    // chase and side: above the UAV / the pair; top: above the pair
  double near_m;
  double far_m;
  double cut_m;  // above the person's floor by this, faces seen from behind are not drawn
};

struct RenderSettings {
  int width = 640;
  int height = 480;
  // The person's view as perception (the UAV detector) takes it, through the
  // fpv camera: smaller than the video's, for speed.
  int perception_width = 320;
  int perception_height = 240;
  // The person's eye: 70 degrees wide, as the paper's avatar (Sec. IV-C).
  ViewCamera fpv{70.0, 0.0, 0.0, 0.05, 150.0, 1000.0};
  ViewCamera chase{70.0, 3.5, 1.0, 0.05, 150.0, 1000.0};
  ViewCamera side{55.0, 7.0, 6.0, 0.1, 200.0, 2.4};  // looking in over the cut walls
  ViewCamera top{60.0, 0.0, 28.0, 0.5, 200.0, 2.4};
  double eye_height_m = 1.6;  // the scene's human.eye_height

  const ViewCamera& camera(View view) const;
  ViewCamera& camera(View view);
  void Validate() const;  // throws std::invalid_argument naming the field
};

}  // namespace evacsim::engine
