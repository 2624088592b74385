// The real-time loop of evacsim play (DESIGN.md, "Playing it yourself"):
// after each step the window shows the person's view, then gathers keys
// until the step's end in wall time. Each press becomes a hold of its key
// from the start of the next step, for a fixed time: highgui reports no
// releases, and a hold that starts on a step boundary is read by the next
// step exactly as the key file's replay reads it.
#pragma once

#include <chrono>
#include <vector>

#include "app/play_window.h"
#include "engine/common/pose2.h"
#include "engine/humans/key_script.h"
#include "engine/recording/trial_actors.h"
#include "engine/recording/trial_renderer.h"
#include "engine/sim/trial.h"

namespace evacsim::app {

class PlayLoop {
 public:
  // `script` is the live person's (KeyHuman::script()); all must outlive the
  // loop. The wall clock starts here: make the loop just before the trial.
  PlayLoop(PlayWindow& window, engine::TrialRenderer& renderer, engine::KeyScript& script,
           const engine::Pose2& start, double dt_s, double hold_s);

  // The trial's StepObserver. Throws engine::StopTrial on Esc or when the
  // window was closed.
  void OnStep(const engine::TrialStep& step);

  // One line on the window's frames: how long each took to render and show,
  // and how many steps could not keep to real time.
  std::string TimingLine() const;

 private:
  void ShowStep(const engine::TrialStep& step, double next_t);
  // False on Esc.
  bool TakeKeys(double next_t);

  PlayWindow& window_;
  engine::TrialRenderer& renderer_;
  engine::KeyScript& script_;
  engine::ActorsTrack actors_;
  double dt_s_;
  double hold_s_;
  std::chrono::steady_clock::time_point clock_start_;
  int steps_ = 0;  // shown so far
  std::vector<double> frame_ms_;
  int late_steps_ = 0;
};

}  // namespace evacsim::app
