#include "engine/scene/render_scene_reader.h"

#include <stdexcept>
#include <string>

namespace evacsim::engine {
namespace {

void ReadCamera(const YamlReader& r, const Field& f, const std::string& where, ViewCamera* c) {
  r.CheckMap(f, where, {"fov_deg", "distance", "height", "near", "far", "cut"});
  const auto number = [&](const char* key, const char* rule, auto ok, double* out) {
    if (const Field v = YamlReader::Get(f, key)) *out = r.Number(v, where + "." + key, rule, ok);
  };
  number(
      "fov_deg", "in (1, 170)", [](double v) { return v > 1.0 && v < 170.0; }, &c->fov_deg);
  number(
      "distance", "in [0, 1000)", [](double v) { return v >= 0.0 && v < 1000.0; }, &c->distance_m);
  number(
      "height", "in (-100, 1000)", [](double v) { return v > -100.0 && v < 1000.0; }, &c->height_m);
  number(
      "near", "in (0, 100)", [](double v) { return v > 0.0 && v < 100.0; }, &c->near_m);
  number(
      "far", "in (0, 10000]", [](double v) { return v > 0.0 && v <= 10000.0; }, &c->far_m);
  number(
      "cut", "> 0", [](double v) { return v > 0.0; }, &c->cut_m);
  if (!(c->far_m > c->near_m)) r.Fail(f.line, "'" + where + ".far' must be beyond its near");
}

}  // namespace

void ReadRenderSettings(const YamlReader& r, const Field& render, RenderSettings* out) {
  r.CheckMap(render, "render", {"width", "height", "perception", "fpv", "chase", "side", "top"});
  const auto size = [&](const Field& map, const std::string& where, const char* key, int* value) {
    if (const Field f = YamlReader::Get(map, key)) {
      *value = r.Integer(f, where + key);
      if (*value < 16 || *value > 8192 || *value % 2 != 0) {
        r.Fail(f.line, "'" + where + key + "' must be an even number of pixels in [16, 8192]");
      }
    }
  };
  size(render, "render.", "width", &out->width);
  size(render, "render.", "height", &out->height);
  if (const Field f = YamlReader::Get(render, "perception")) {
    r.CheckMap(f, "render.perception", {"width", "height"});
    size(f, "render.perception.", "width", &out->perception_width);
    size(f, "render.perception.", "height", &out->perception_height);
  }
  for (View v : {View::kFpv, View::kChase, View::kSide, View::kTop}) {
    if (const Field f = YamlReader::Get(render, ToString(v))) {
      ReadCamera(r, f, std::string("render.") + ToString(v), &out->camera(v));
    }
  }
  try {
    out->Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail(render.line, e.what());
  }
}

}  // namespace evacsim::engine
