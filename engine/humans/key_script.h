// Which keys a person steering an avatar held, and when (issue 14): recorded
// from a real person in a window or written by hand, the same file replays
// the same trajectory.
//
// A key file is text, one event a line: `TIME EVENT KEY`, e.g.
// `1.250 press forward`. TIME is in seconds from the start of the run
// (decimal, finite, >= 0) and never decreases through the file; EVENT is
// `press` or `release`; KEY is one of forward, back, turn_left, turn_right,
// strafe_left, strafe_right. Fields are separated by spaces or tabs; blank
// lines and lines starting with `#` are comments. Pressing a held key or
// releasing one not held is an error; a key still held at the end of the
// file is held until the end of the run. A release and a press of the same
// key at the same time join the two holds into one.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace evacsim::engine {

enum class Key { kForward, kBack, kTurnLeft, kTurnRight, kStrafeLeft, kStrafeRight };

inline constexpr int kKeyCount = 6;
inline constexpr Key kAllKeys[kKeyCount] = {Key::kForward,   Key::kBack,       Key::kTurnLeft,
                                            Key::kTurnRight, Key::kStrafeLeft, Key::kStrafeRight};

// The name in a key file, e.g. "turn_left".
const char* ToString(Key key);
// False, leaving *key alone, when `name` is not a key's name.
bool ParseKey(const std::string& name, Key* key);

// A key held over [press_s, release_s); release_s is +infinity when the key
// is held to the end of the run.
struct KeyHold {
  Key key;
  double press_s;
  double release_s;
};

inline bool operator==(const KeyHold& a, const KeyHold& b) {
  return a.key == b.key && a.press_s == b.press_s && a.release_s == b.release_s;
}

// The holds of one key never overlap and come in the order of their press.
struct KeyScript {
  std::vector<KeyHold> holds;
};

// "FILE:LINE: problem", one line.
class KeyScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A larger file is refused: each event costs every step of the replay.
inline constexpr std::size_t kMaxKeyEvents = 1'000'000;

// `file` names the text in errors. Throws KeyScriptError.
KeyScript ParseKeyScript(const std::string& text, const std::string& file);
// Throws FileError (engine/common/read_file.h) or KeyScriptError.
KeyScript ReadKeyScript(const std::filesystem::path& file);

// A header comment, then the events in time order, times printed with %.3f.
// Holds of a key that touch or overlap are written as one. A script whose
// times went through KeyTime parses back to the same holds, bit for bit.
std::string FormatKeyScript(const KeyScript& script);

// t to the millisecond: the value its %.3f text parses back to, exactly
// (IEEE division rounds correctly, and so does strtod). A live recorder stamps
// its times with it, so that the file replays the run it recorded bit-exactly.
double KeyTime(double t);

// Adds a hold of `key` over [from_s, until_s). One that starts at or before
// the release of the key's last hold extends that hold instead, as a key held
// down repeats. Throws std::invalid_argument unless 0 <= from_s <= until_s
// (until_s may be +infinity) and from_s is not before the last hold's press.
void Hold(KeyScript* script, Key key, double from_s, double until_s);

}  // namespace evacsim::engine
