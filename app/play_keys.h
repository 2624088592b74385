// What a key pressed in play's window does: the codes cv::waitKeyEx gives
// (X11 keysyms for the arrows, ASCII for letters and Esc).
#pragma once

#include <optional>

#include "engine/humans/key_script.h"

namespace evacsim::app {

inline constexpr int kEscapeCode = 27;

// Up/w forward, Down/s back, Left/a and Right/d turn, q and e strafe; none
// for any other key.
inline std::optional<engine::Key> SteeringKey(int code) {
  using engine::Key;
  switch (code) {
    case 65362:
    case 'w':
    case 'W': return Key::kForward;
    case 65364:
    case 's':
    case 'S': return Key::kBack;
    case 65361:
    case 'a':
    case 'A': return Key::kTurnLeft;
    case 65363:
    case 'd':
    case 'D': return Key::kTurnRight;
    case 'q':
    case 'Q': return Key::kStrafeLeft;
    case 'e':
    case 'E': return Key::kStrafeRight;
    default: return std::nullopt;
  }
}

}  // namespace evacsim::app
