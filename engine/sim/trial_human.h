// The person a guided trial's setup describes, made for one run.
#pragma once

#include <memory>

#include "engine/humans/cone_sight.h"
#include "engine/humans/human.h"
#include "engine/humans/uav_sight.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

// The person and what they look with. A vision person sees with `sight`
// alone (a rendered one, engine/recording/rendered_sight.h); a key-file
// person uses it for the attention metric, or the cone's geometry where
// there is no sight (2D worlds). Throws std::invalid_argument when a vision
// person has no sight.
struct TrialHuman {
  std::unique_ptr<ConeSight> cone_sight;  // a key-file person's, without a sight
  std::unique_ptr<Human> human;
};
TrialHuman MakeTrialHuman(const TrialSetup& setup, UavSight* sight);

// The setup's person looks at rendered images: a guided trial in a mesh
// world with a vision or key-file person.
bool LooksAtImages(const TrialSetup& setup);

}  // namespace evacsim::engine
