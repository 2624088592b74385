#include "engine/render/render_settings.h"

#include <stdexcept>
#include <utility>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

const char* ToString(View view) {
  switch (view) {
    case View::kFpv: return "fpv";
    case View::kChase: return "chase";
    case View::kSide: return "side";
    case View::kTop: return "top";
  }
  return "?";
}

bool ParseView(const std::string& text, View* view) {
  for (View v : {View::kFpv, View::kChase, View::kSide, View::kTop}) {
    if (text == ToString(v)) {
      *view = v;
      return true;
    }
  }
  return false;
}

const ViewCamera& RenderSettings::camera(View view) const {
  switch (view) {
    case View::kFpv: return fpv;
    case View::kChase: return chase;
    case View::kSide: return side;
    case View::kTop: return top;
  }
  return fpv;
}

ViewCamera& RenderSettings::camera(View view) {
  return const_cast<ViewCamera&>(std::as_const(*this).camera(view));
}

void RenderSettings::Validate() const {
  // Even: H.264 in yuv420p needs both sides so.
  CheckParameter("render.width", width, width >= 16 && width <= 8192 && width % 2 == 0);
  CheckParameter("render.height", height, height >= 16 && height <= 8192 && height % 2 == 0);
  CheckParameter("render.perception.width", perception_width,
                 perception_width >= 16 && perception_width <= 8192 && perception_width % 2 == 0);
  CheckParameter(
      "render.perception.height", perception_height,
      perception_height >= 16 && perception_height <= 8192 && perception_height % 2 == 0);
  for (View v : {View::kFpv, View::kChase, View::kSide, View::kTop}) {
    const ViewCamera& c = camera(v);
    const std::string name = std::string("render.") + ToString(v);
    CheckParameter(name + ".fov_deg", c.fov_deg, c.fov_deg > 1.0 && c.fov_deg < 170.0);
    CheckParameter(name + ".near", c.near_m, c.near_m > 0.0);
    CheckParameter(name + ".far", c.far_m, c.far_m > c.near_m && c.far_m <= 10000.0);
    CheckParameter(name + ".distance", c.distance_m, c.distance_m >= 0.0 && c.distance_m < 1000.0);
    CheckParameter(name + ".height", c.height_m, c.height_m > -100.0 && c.height_m < 1000.0);
    CheckParameter(name + ".cut", c.cut_m, c.cut_m > 0.0);
  }
  // A camera on its target, or looking straight down its up vector, has no view.
  CheckParameter("render.chase.distance", chase.distance_m, chase.distance_m > 0.0);
  CheckParameter("render.side.distance", side.distance_m, side.distance_m > 0.0);
  CheckParameter("render.top.height", top.height_m, top.height_m > 0.0);
}

}  // namespace evacsim::engine
