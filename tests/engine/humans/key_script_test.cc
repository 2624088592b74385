#include "engine/humans/key_script.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/common/read_file.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using testing::TempDir;

constexpr double kForever = std::numeric_limits<double>::infinity();

// The message of the KeyScriptError that parsing `text` throws, or "".
std::string ParseError(const std::string& text) {
  try {
    ParseKeyScript(text, "keys.txt");
  } catch (const KeyScriptError& e) {
    return e.what();
  }
  return "";
}

TEST(KeyScript, KeyNamesRoundTrip) {
  for (Key key : kAllKeys) {
    Key parsed = key == Key::kBack ? Key::kForward : Key::kBack;
    ASSERT_TRUE(ParseKey(ToString(key), &parsed)) << ToString(key);
    EXPECT_EQ(parsed, key);
  }
  Key untouched = Key::kStrafeLeft;
  EXPECT_FALSE(ParseKey("Forward", &untouched));
  EXPECT_FALSE(ParseKey("", &untouched));
  EXPECT_EQ(untouched, Key::kStrafeLeft);
}

TEST(KeyScript, ParsesEventsIntoHolds) {
  const KeyScript script = ParseKeyScript(
      "# a comment\n"
      "\n"
      "0.5 press forward\n"
      "   # an indented comment\n"
      "0.750\tpress turn_left\r\n"
      "  1.25 release forward  \n"
      "2 release turn_left\n"
      "3.5 press strafe_right",  // no final newline: held to the end
      "keys.txt");
  const std::vector<KeyHold> expected = {
      {Key::kForward, 0.5, 1.25}, {Key::kTurnLeft, 0.75, 2.0}, {Key::kStrafeRight, 3.5, kForever}};
  EXPECT_EQ(script.holds, expected);
}

TEST(KeyScript, EmptyTextHasNoHolds) {
  EXPECT_TRUE(ParseKeyScript("", "keys.txt").holds.empty());
  EXPECT_TRUE(ParseKeyScript("# nothing\n\n", "keys.txt").holds.empty());
}

TEST(KeyScript, ReleaseAndPressOfAKeyAtOneTimeJoinTheHolds) {
  const KeyScript script = ParseKeyScript(
      "0 press back\n1 release back\n1 press back\n2 release back\n3 press back\n", "keys.txt");
  const std::vector<KeyHold> expected = {{Key::kBack, 0.0, 2.0}, {Key::kBack, 3.0, kForever}};
  EXPECT_EQ(script.holds, expected);
}

TEST(KeyScript, MalformedLinesNameTheFileAndLine) {
  struct Case {
    std::string text;
    int line;
    std::string problem;
  };
  const std::vector<Case> cases = {
      {"# header\n1.0 press jump\n", 2, "unknown key 'jump'"},
      {"1.0 hold forward\n", 1, "unknown event 'hold' (press or release)"},
      {"\n\nsoon press forward\n", 3, "time 'soon' is not a number"},
      {"1.0s press forward\n", 1, "time '1.0s' is not a number"},
      {"nan press forward\n", 1, "time 'nan' is not finite"},
      {"inf press forward\n", 1, "time 'inf' is not finite"},
      {"1e999 press forward\n", 1, "time '1e999' is out of range"},
      {"1e-999 press forward\n", 1, "time '1e-999' is out of range"},
      {"1e999s press forward\n", 1, "time '1e999s' is not a number"},
      {"-0.5 press forward\n", 1, "time '-0.5' is negative"},
      {"2 press forward\n# c\n1 release forward\n", 3, "time '1' is before that of line 1"},
      {"0 press forward\n1 press forward\n", 2, "press of forward, which is already held"},
      {"0 press back\n1 release forward\n", 2, "release of forward, which is not held"},
      {"0 press back\n1 release back\n2 release back\n", 3, "release of back, which is not held"},
      {"0 press\n", 1, "expected TIME EVENT KEY, got 2 fields"},
      {"0 press forward now\n", 1, "expected TIME EVENT KEY, got 4 fields"},
  };
  for (const Case& c : cases) {
    const std::string error = ParseError(c.text);
    EXPECT_EQ(error, "keys.txt:" + std::to_string(c.line) + ": " + c.problem) << c.text;
  }
}

TEST(KeyScript, MessagesQuoteAtMostFortyCharactersOnOneLine) {
  const std::string error = ParseError("0 press " + std::string(5000, 'x') + "\x01\n");
  EXPECT_EQ(error, "keys.txt:1: unknown key '" + std::string(40, 'x') + "...'");
  const std::string control = ParseError("0 press a\x1b[2J\n");
  EXPECT_EQ(control, "keys.txt:1: unknown key 'a\\x1b[2J'");
}

TEST(KeyScript, RefusesMoreThanTheMaximumNumberOfEvents) {
  std::string text;
  for (size_t i = 0; i < kMaxKeyEvents / 2; ++i) text += "0 press forward\n0 release forward\n";
  EXPECT_NO_THROW(ParseKeyScript(text, "keys.txt"));
  text += "0 press back\n";
  EXPECT_EQ(ParseError(text), "keys.txt:" + std::to_string(kMaxKeyEvents + 1) + ": more than " +
                                  std::to_string(kMaxKeyEvents) + " events");
}

TEST(KeyScript, FormatsEventsInTimeOrderUnderAHeader) {
  KeyScript script;
  script.holds = {{Key::kTurnLeft, 1.5, 2.0},
                  {Key::kForward, 0.25, 1.5},
                  {Key::kBack, 3.0, kForever},
                  {Key::kForward, 2.0, 2.5}};
  EXPECT_EQ(FormatKeyScript(script),
            "# evacsim key file: TIME press|release KEY, KEY one of forward back turn_left "
            "turn_right strafe_left strafe_right\n"
            "0.250 press forward\n"
            "1.500 press turn_left\n"
            "1.500 release forward\n"
            "2.000 press forward\n"
            "2.000 release turn_left\n"
            "2.500 release forward\n"
            "3.000 press back\n");
}

TEST(KeyScript, FormatJoinsHoldsOfAKeyThatTouch) {
  KeyScript script;
  script.holds = {{Key::kForward, 0.0, 1.0}, {Key::kForward, 1.0, 2.0}};
  const std::string text = FormatKeyScript(script);
  EXPECT_EQ(text.substr(text.find('\n') + 1), "0.000 press forward\n2.000 release forward\n");
  const std::vector<KeyHold> joined = {{Key::kForward, 0.0, 2.0}};
  EXPECT_EQ(ParseKeyScript(text, "keys.txt").holds, joined);
}

TEST(KeyScript, FormatThenParseGivesTheSameHolds) {
  KeyScript script;
  for (int i = 0; i < 200; ++i) {
    const Key key = kAllKeys[(i * 7) % kKeyCount];
    const double from = KeyTime(0.1 * i + 0.0137 * (i % 5));
    Hold(&script, key, from, KeyTime(from + 0.013 * (1 + i % 11)));
  }
  Hold(&script, Key::kStrafeLeft, KeyTime(0.1 * 13 * 17), kForever);
  const KeyScript parsed = ParseKeyScript(FormatKeyScript(script), "keys.txt");
  EXPECT_EQ(parsed.holds.size(), script.holds.size());
  for (Key key : kAllKeys) {
    std::vector<KeyHold> ours;
    std::vector<KeyHold> theirs;
    for (const KeyHold& h : script.holds) {
      if (h.key == key) ours.push_back(h);
    }
    for (const KeyHold& h : parsed.holds) {
      if (h.key == key) theirs.push_back(h);
    }
    EXPECT_EQ(theirs, ours) << ToString(key);
  }
}

TEST(KeyScript, KeyTimeIsWhatItsPrintedTextParsesBackTo) {
  const double raw = 0.1 * 3;  // 0.30000000000000004, as a clock counting steps has it
  ASSERT_NE(raw, 0.3);
  EXPECT_EQ(KeyTime(raw), 0.3);
  EXPECT_EQ(KeyTime(0.1 * 13), 1.3);
  char buf[64];
  for (int i = 0; i < 20000; ++i) {
    const double t = i * 0.0173 + i * 1e-7;
    std::snprintf(buf, sizeof buf, "%.3f", KeyTime(t));
    ASSERT_EQ(std::strtod(buf, nullptr), KeyTime(t)) << buf;
  }
  KeyScript unrounded;
  Hold(&unrounded, Key::kForward, raw, kForever);
  EXPECT_NE(ParseKeyScript(FormatKeyScript(unrounded), "keys.txt").holds[0].press_s, raw);
  KeyScript rounded;
  Hold(&rounded, Key::kForward, KeyTime(raw), kForever);
  EXPECT_EQ(ParseKeyScript(FormatKeyScript(rounded), "keys.txt").holds[0].press_s, KeyTime(raw));
}

TEST(KeyScript, HoldExtendsTheKeysLastHoldWhenItStartsByItsRelease) {
  KeyScript script;
  Hold(&script, Key::kForward, 0.0, 1.0);
  Hold(&script, Key::kForward, 0.5, 1.5);  // repeat while held
  Hold(&script, Key::kForward, 1.5, 2.0);  // at the release
  Hold(&script, Key::kForward, 1.6, 1.8);  // inside: changes nothing
  Hold(&script, Key::kTurnLeft, 1.0, 3.0);
  Hold(&script, Key::kForward, 2.5, 3.0);  // after a gap
  const std::vector<KeyHold> expected = {
      {Key::kForward, 0.0, 2.0}, {Key::kTurnLeft, 1.0, 3.0}, {Key::kForward, 2.5, 3.0}};
  EXPECT_EQ(script.holds, expected);
  Hold(&script, Key::kForward, 3.0, kForever);
  EXPECT_EQ(script.holds.back().release_s, kForever);
}

TEST(KeyScript, HoldRefusesABadInterval) {
  KeyScript script;
  EXPECT_THROW(Hold(&script, Key::kBack, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Hold(&script, Key::kBack, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Hold(&script, Key::kBack, 0.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Hold(&script, Key::kBack, kForever, kForever), std::invalid_argument);
  Hold(&script, Key::kBack, 5.0, 6.0);
  EXPECT_THROW(Hold(&script, Key::kBack, 4.0, 7.0), std::invalid_argument);  // out of order
  const std::vector<KeyHold> expected = {{Key::kBack, 5.0, 6.0}};
  EXPECT_EQ(script.holds, expected);
}

TEST(KeyScript, ReadsAFile) {
  const TempDir dir;
  const std::vector<KeyHold> expected = {{Key::kTurnRight, 0.1, 0.2}};
  EXPECT_EQ(
      ReadKeyScript(dir.Write("k.txt", "0.1 press turn_right\n0.2 release turn_right\n")).holds,
      expected);
  try {
    ReadKeyScript(dir.Write("bad.txt", "0.1 press turn_right\n0.2 press turn_right\n"));
    ADD_FAILURE() << "no error";
  } catch (const KeyScriptError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "bad.txt").string() + ":2: press of turn_right, which is already held");
  }
  EXPECT_THROW(ReadKeyScript(dir / "missing.txt"), FileError);
}

}  // namespace
}  // namespace evacsim::engine
