// The paper's Table I (Sec. IV-B): mean and median attention (%), mean and
// median TMT (s), per environment and method.
#pragma once

#include <limits>
#include <string>

#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

constexpr double kPaperNone = std::numeric_limits<double>::quiet_NaN();  // not given

struct PaperTable1Row {
  const char* scene;  // simple, maze or forest
  GuidanceMethod method;
  double attention_mean, attention_median, tmt_mean, tmt_median;  // kPaperNone: not given
};

// The row of the scene file named like the paper's environment (its stem:
// "scenes/maze.yaml" is maze); null for any other scene.
const PaperTable1Row* PaperTable1(const std::string& scene, GuidanceMethod method);

}  // namespace evacsim::engine
