#include "engine/sim/trial_human.h"

#include <stdexcept>

#include "engine/humans/cone_human.h"
#include "engine/humans/key_human.h"
#include "engine/humans/vision_human.h"

namespace evacsim::engine {

TrialHuman MakeTrialHuman(const TrialSetup& setup, UavSight* sight) {
  const TrialConfig& config = setup.config;
  const PersonSetup& person = setup.person;
  TrialHuman out;
  switch (person.model) {
    case HumanModel::kCone:
      out.human = std::make_unique<ConeHuman>(config.human, config.human_start, *setup.world);
      break;
    case HumanModel::kVision:
      if (!sight) throw std::invalid_argument("the vision human needs a rendered sight");
      out.human =
          std::make_unique<VisionHuman>(person.vision, config.human_start, *setup.world, *sight);
      break;
    case HumanModel::kKeys:
      if (!sight) {
        out.cone_sight =
            std::make_unique<ConeSight>(config.human.fov_deg, config.human.range_m, *setup.world);
        sight = out.cone_sight.get();
      }
      out.human = std::make_unique<KeyHuman>(person.keys, person.key_script, config.human_start,
                                             *setup.world, sight);
      break;
  }
  return out;
}

bool LooksAtImages(const TrialSetup& setup) {
  return setup.mesh && setup.method != GuidanceMethod::kHandoff &&
         setup.person.model != HumanModel::kCone;
}

}  // namespace evacsim::engine
