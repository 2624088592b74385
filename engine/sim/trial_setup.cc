#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

const char* ToString(GuidanceMethod method) {
  switch (method) {
    case GuidanceMethod::kContext: return "context";
    case GuidanceMethod::kNoContext: return "no-context";
    case GuidanceMethod::kHandoff: return "hand-off";
  }
  return "unknown";
}

bool ParseGuidanceMethod(const std::string& text, GuidanceMethod* method) {
  if (text == "context") {
    *method = GuidanceMethod::kContext;
  } else if (text == "no-context") {
    *method = GuidanceMethod::kNoContext;
  } else if (text == "hand-off") {
    *method = GuidanceMethod::kHandoff;
  } else {
    return false;
  }
  return true;
}

const char* ToString(HumanModel model) {
  switch (model) {
    case HumanModel::kCone: return "cone";
    case HumanModel::kVision: return "vision";
    case HumanModel::kKeys: return "keys";
  }
  return "unknown";
}

bool ParseHumanModel(const std::string& text, HumanModel* model) {
  for (HumanModel m : {HumanModel::kCone, HumanModel::kVision, HumanModel::kKeys}) {
    if (text == ToString(m)) {
      *model = m;
      return true;
    }
  }
  return false;
}

}  // namespace evacsim::engine
