#include "engine/humans/key_script.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <system_error>

#include "engine/common/printable.h"
#include "engine/common/read_file.h"

namespace evacsim::engine {

namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  return buf;
}

bool IsBlank(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\r';
}

std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

KeyHold* LastHold(KeyScript* script, Key key) {
  for (auto it = script->holds.rbegin(); it != script->holds.rend(); ++it) {
    if (it->key == key) return &*it;
  }
  return nullptr;
}

// Reads the file line by line into holds, checking each event against the
// keys held so far.
class Parser {
 public:
  explicit Parser(const std::string& file) : file_(file) {}

  void Line(std::string_view line);
  KeyScript Finish() { return std::move(script_); }

 private:
  [[noreturn]] void Fail(const std::string& problem) const {
    throw KeyScriptError(file_ + ":" + std::to_string(line_) + ": " + problem);
  }
  double Time(std::string_view text) const;
  Key KeyNamed(std::string_view text) const;
  void Press(Key key, double t);
  void Release(Key key, double t);

  const std::string& file_;
  int line_ = 0;
  size_t events_ = 0;
  double previous_s_ = 0.0;  // the last event's time, and its line
  int previous_line_ = 0;
  KeyScript script_;
};

void Parser::Line(std::string_view line) {
  ++line_;
  const std::vector<std::string_view> fields = Fields(line);
  if (fields.empty() || fields[0][0] == '#') return;
  if (fields.size() != 3) {
    Fail("expected TIME EVENT KEY, got " + std::to_string(fields.size()) + " fields");
  }
  if (++events_ > kMaxKeyEvents) Fail("more than " + std::to_string(kMaxKeyEvents) + " events");
  const double t = Time(fields[0]);
  const Key key = KeyNamed(fields[2]);
  if (fields[1] == "press") {
    Press(key, t);
  } else if (fields[1] == "release") {
    Release(key, t);
  } else {
    Fail("unknown event '" + Printable(fields[1]) + "' (press or release)");
  }
  previous_s_ = t;
  previous_line_ = line_;
}

double Parser::Time(std::string_view text) const {
  double t = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), t);
  if (ec == std::errc::invalid_argument || end != text.data() + text.size()) {
    Fail("time '" + Printable(text) + "' is not a number");
  }
  if (ec != std::errc()) Fail("time '" + Printable(text) + "' is out of range");
  if (!std::isfinite(t)) Fail("time '" + Printable(text) + "' is not finite");
  if (t < 0.0) Fail("time '" + Printable(text) + "' is negative");
  if (t < previous_s_) {
    Fail("time '" + Printable(text) + "' is before that of line " + std::to_string(previous_line_));
  }
  return t + 0.0;  // -0 is 0
}

Key Parser::KeyNamed(std::string_view text) const {
  Key key = Key::kForward;
  if (!ParseKey(std::string(text), &key)) Fail("unknown key '" + Printable(text) + "'");
  return key;
}

void Parser::Press(Key key, double t) {
  const KeyHold* last = LastHold(&script_, key);
  if (last != nullptr && last->release_s == kForever) {
    Fail(std::string("press of ") + ToString(key) + ", which is already held");
  }
  Hold(&script_, key, t, kForever);
}

void Parser::Release(Key key, double t) {
  KeyHold* last = LastHold(&script_, key);
  if (last == nullptr || last->release_s != kForever) {
    Fail(std::string("release of ") + ToString(key) + ", which is not held");
  }
  last->release_s = t;
}

// The holds of `key` in the order of their press, those that touch or
// overlap joined.
std::vector<KeyHold> JoinedHolds(const KeyScript& script, Key key) {
  std::vector<KeyHold> holds;
  for (const KeyHold& hold : script.holds) {
    if (hold.key == key) holds.push_back(hold);
  }
  std::stable_sort(holds.begin(), holds.end(),
                   [](const KeyHold& a, const KeyHold& b) { return a.press_s < b.press_s; });
  std::vector<KeyHold> joined;
  for (const KeyHold& hold : holds) {
    if (!joined.empty() && hold.press_s <= joined.back().release_s) {
      joined.back().release_s = std::max(joined.back().release_s, hold.release_s);
    } else {
      joined.push_back(hold);
    }
  }
  return joined;
}

}  // namespace

const char* ToString(Key key) {
  switch (key) {
    case Key::kForward: return "forward";
    case Key::kBack: return "back";
    case Key::kTurnLeft: return "turn_left";
    case Key::kTurnRight: return "turn_right";
    case Key::kStrafeLeft: return "strafe_left";
    case Key::kStrafeRight: return "strafe_right";
  }
  return "?";
}

bool ParseKey(const std::string& name, Key* key) {
  for (Key k : kAllKeys) {
    if (name == ToString(k)) {
      *key = k;
      return true;
    }
  }
  return false;
}

KeyScript ParseKeyScript(const std::string& text, const std::string& file) {
  Parser parser(file);
  const std::string_view all(text);
  for (size_t start = 0; start < all.size();) {
    const size_t end = std::min(all.find('\n', start), all.size());
    parser.Line(all.substr(start, end - start));
    start = end + 1;
  }
  return parser.Finish();
}

KeyScript ReadKeyScript(const std::filesystem::path& file) {
  return ParseKeyScript(ReadFile(file, "key file"), file.string());
}

std::string FormatKeyScript(const KeyScript& script) {
  struct Event {
    double t;
    bool release;  // presses first at the same time
    Key key;
  };
  std::vector<Event> events;
  for (Key key : kAllKeys) {
    for (const KeyHold& hold : JoinedHolds(script, key)) {
      events.push_back({hold.press_s, false, key});
      if (hold.release_s != kForever) events.push_back({hold.release_s, true, key});
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t < b.t || (a.t == b.t && !a.release && b.release);
  });
  std::string out = "# evacsim key file: TIME press|release KEY, KEY one of";
  for (Key key : kAllKeys) out += std::string(" ") + ToString(key);
  out += "\n";
  for (const Event& e : events) {
    out += Seconds(e.t) + (e.release ? " release " : " press ") + ToString(e.key) + "\n";
  }
  return out;
}

double KeyTime(double t) {
  return std::round(t * 1000.0) / 1000.0;
}

void Hold(KeyScript* script, Key key, double from_s, double until_s) {
  if (!std::isfinite(from_s) || from_s < 0.0 || !(until_s >= from_s)) {
    throw std::invalid_argument(std::string("hold of ") + ToString(key) + " from " +
                                std::to_string(from_s) + " until " + std::to_string(until_s) +
                                " s: need 0 <= from <= until");
  }
  KeyHold* last = LastHold(script, key);
  if (last != nullptr && from_s < last->press_s) {
    throw std::invalid_argument(std::string("hold of ") + ToString(key) + " from " +
                                std::to_string(from_s) + " s starts before the key's last hold");
  }
  if (last != nullptr && from_s <= last->release_s) {
    last->release_s = std::max(last->release_s, until_s);
  } else {
    script->holds.push_back({key, from_s, until_s});
  }
}

}  // namespace evacsim::engine
