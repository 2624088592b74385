#include "engine/humans/key_human.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void KeyHumanParams::Validate() const {
  CheckParameter("human.speed", speed_mps, speed_mps >= 0.0);
  CheckParameter("human.turn_rate", turn_rate_rps, turn_rate_rps >= 0.0);
}

namespace {

const KeyHumanParams& Validated(const KeyHumanParams& params) {
  params.Validate();
  return params;
}

// Seconds each key is held within [from, to).
std::array<double, kKeyCount> HeldWithin(const KeyScript& script, double from, double to) {
  std::array<double, kKeyCount> held{};
  for (const KeyHold& hold : script.holds) {
    const double overlap = std::min(hold.release_s, to) - std::max(hold.press_s, from);
    if (overlap > 0.0) held[static_cast<int>(hold.key)] += overlap;
  }
  return held;
}

double Held(const std::array<double, kKeyCount>& held, Key key) {
  return held[static_cast<int>(key)];
}

}  // namespace

KeyHuman::KeyHuman(const KeyHumanParams& params, KeyScript script, const Pose2& start,
                   const World& world, UavSight* sight)
    : params_(Validated(params)),
      script_(std::move(script)),
      world_(world),
      sight_(sight),
      pose_(start) {}

void KeyHuman::Step(const Pose2& uav, double dt) {
  const double from = static_cast<double>(steps_) * dt;
  const double to = static_cast<double>(steps_ + 1) * dt;
  ++steps_;
  const std::array<double, kKeyCount> held = HeldWithin(script_, from, to);
  pose_.yaw = WrapAngle(pose_.yaw + params_.turn_rate_rps *
                                        (Held(held, Key::kTurnLeft) - Held(held, Key::kTurnRight)));
  const double ahead = params_.speed_mps * (Held(held, Key::kForward) - Held(held, Key::kBack));
  const double left =
      params_.speed_mps * (Held(held, Key::kStrafeLeft) - Held(held, Key::kStrafeRight));
  const Eigen::Vector2d forward(std::cos(pose_.yaw), std::sin(pose_.yaw));
  const Eigen::Vector2d leftward(-forward.y(), forward.x());
  pose_.position = world_.Walk(pose_.position, pose_.position + ahead * forward + left * leftward);
  saw_ = sight_ != nullptr && sight_->Look(pose_, uav).seen;
}

}  // namespace evacsim::engine
