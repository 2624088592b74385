#include "app/play_loop.h"

#include <cstdio>
#include <optional>
#include <string>

#include "app/play_frame.h"
#include "app/play_keys.h"
#include "engine/common/statistics.h"

namespace evacsim::app {

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point from) {
  return std::chrono::duration<double, std::milli>(Clock::now() - from).count();
}

// "t 3.4 s | forward turn_left | UAV seen": the keys held at t.
std::string Status(const engine::KeyScript& script, double t, bool seen) {
  std::string keys;
  for (const engine::KeyHold& hold : script.holds) {
    if (hold.press_s <= t && t < hold.release_s) keys += std::string(" ") + ToString(hold.key);
  }
  char time[32];
  std::snprintf(time, sizeof time, "t %.1f s |", t);
  return time + (keys.empty() ? std::string(" no keys") : keys) +
         (seen ? " | UAV seen" : " | UAV not seen") + " | Esc quits";
}

}  // namespace

PlayLoop::PlayLoop(PlayWindow& window, engine::TrialRenderer& renderer, engine::KeyScript& script,
                   const engine::Pose2& start, double dt_s, double hold_s)
    : window_(window),
      renderer_(renderer),
      script_(script),
      actors_(start, dt_s),
      dt_s_(dt_s),
      hold_s_(hold_s),
      clock_start_(Clock::now()) {}

void PlayLoop::OnStep(const engine::TrialStep& step) {
  ++steps_;
  // The next step starts here: step i + 1 covers [(i + 1) dt, (i + 2) dt),
  // counted as the person counts it (KeyHuman::Step), to the millisecond
  // the key file keeps.
  const double next_t = engine::KeyTime(static_cast<double>(steps_) * dt_s_);
  ShowStep(step, next_t);
  if (!TakeKeys(next_t) || window_.Closed()) throw engine::StopTrial();
}

void PlayLoop::ShowStep(const engine::TrialStep& step, double next_t) {
  const Clock::time_point begin = Clock::now();
  window_.Show(PlayFrame(renderer_, actors_.Next(step), Status(script_, next_t, step.visible)));
  frame_ms_.push_back(MsSince(begin));
}

bool PlayLoop::TakeKeys(double next_t) {
  const Clock::time_point deadline =
      clock_start_ + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(static_cast<double>(steps_) * dt_s_));
  if (Clock::now() > deadline) ++late_steps_;
  for (const int code : window_.KeysUntil(deadline)) {
    if (code == kEscapeCode) return false;
    if (const std::optional<engine::Key> key = SteeringKey(code)) {
      engine::Hold(&script_, *key, next_t, engine::KeyTime(next_t + hold_s_));
    }
  }
  return true;
}

std::string PlayLoop::TimingLine() const {
  char line[160];
  std::snprintf(line, sizeof line,
                "window frames: median %.1f ms, p95 %.1f ms to render and show; %d of %d steps "
                "behind real time",
                engine::Median(frame_ms_), engine::Percentile(frame_ms_, 0.95), late_steps_,
                steps_);
  return line;
}

}  // namespace evacsim::app
