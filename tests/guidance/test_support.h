// Set-up shared by the guidance tests.
#pragma once

#include <memory>

#include "guidance/ellipse.h"
#include "guidance/nmpc_problem.h"
#include "guidance/nmpc_solver.h"

namespace evacsim::guidance::test_support {

// Solves must not fail for the time they take on a loaded machine: the tests
// assert what is solved, not how fast (speed is in the benchmarks).
inline std::unique_ptr<NmpcSolver> MakeTestSolver() {
  IpoptSettings settings;
  settings.max_wall_s = 60.0;
  return MakeIpoptSolver(settings);
}

// Human at the origin facing +x: the viewpoint is (2, 0). The agent starts
// at the viewpoint, at rest, facing the goal 3 m ahead in a wide corridor.
inline NmpcInput LeadInput() {
  NmpcInput in;
  in.initial << 2.0, 0.0, 0.0, 0.0, 0.0;
  in.human = {0.0, 0.0};
  in.human_yaw = 0.0;
  in.goal = {5.0, 0.0};
  in.current = EllipseFromAxes({10.0, 0.0}, 15.0, 3.0);
  in.next = in.current;
  return in;
}

}  // namespace evacsim::guidance::test_support
