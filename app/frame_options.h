// What run and render share about rendered frames: parsing --views, and the
// trial's actors and times.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/recording/trial_actors.h"
#include "engine/recording/trial_renderer.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::app {

// "fpv,chase,..." as views; throws std::runtime_error naming a bad one.
inline std::vector<engine::FrameView> ParseViews(const std::string& list) {
  std::vector<engine::FrameView> views;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    engine::FrameView v;
    if (!engine::ParseFrameView(name, &v)) {
      throw std::runtime_error("--views: '" + name.substr(0, 20) +
                               "' is not fpv, chase, side, top or composite");
    }
    views.push_back(v);
  }
  if (views.empty()) throw std::runtime_error("--views names no view");
  return views;
}

// Each step's end time, as trajectory.csv gives it.
inline std::vector<double> StepTimes(const std::vector<engine::TrialStep>& steps, double dt_s) {
  std::vector<double> times;
  for (const engine::TrialStep& s : steps) times.push_back(s.t + dt_s);
  return times;
}

inline void RequireMeshWorld(const engine::WorldModel& model, const std::string& scene,
                             const char* what) {
  if (!model.mesh) {
    throw std::runtime_error(scene + ": " + what + " needs a mesh world (world.mesh)");
  }
}

}  // namespace evacsim::app
