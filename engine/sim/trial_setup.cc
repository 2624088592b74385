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

}  // namespace evacsim::engine
