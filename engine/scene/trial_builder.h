// The trial a scene describes: its world (built once per scene) and, from the
// starts, the route, the person's path and the configuration.
#pragma once

#include "engine/scene/scene.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

// Builds the world of a scene. Throws SceneError naming the scene file when
// the map cannot be read or an ellipse is malformed.
WorldModel BuildWorldModel(const Scene& scene);

// The route from the UAV start to the goal, the person's path, the geodesic
// and the trial configuration, in `model` (BuildWorldModel of this scene's
// world). An ellipse world routes with BuildEllipseRoute; a map world routes
// over the offline map, and with the context method sums P_context within R
// of the UAV each step. Throws SceneError naming the scene file when a start
// or the goal is outside the free space or in an obstacle, the goal cannot be
// reached, or a parameter is invalid.
TrialSetup MakeTrialSetup(const Scene& scene, const WorldModel& model);
// Both steps.
TrialSetup MakeTrialSetup(const Scene& scene);

}  // namespace evacsim::engine
