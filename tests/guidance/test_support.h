// Set-up shared by the guidance tests.
#pragma once

#include <memory>

#include "guidance/mapping/ellipse.h"
#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/solvers/ipopt_solver.h"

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

// A generic input: moving, turned, between two distinct rotated ellipses,
// with context on, so that every cost and constraint term is active.
inline NmpcInput GenericInput() {
  NmpcInput in;
  in.initial << 0.5, 0.2, 0.4, 0.8, 0.1;
  in.human = {-1.0, 0.0};
  in.human_yaw = 0.2;
  in.goal = {4.0, 2.0};
  in.current = EllipseFromAxes({0.0, 0.0}, 5.0, 2.0, 0.3);
  in.next = EllipseFromAxes({5.0, 3.0}, 2.0, 6.0, -0.4);
  in.context_sum = 0.35;
  return in;
}

}  // namespace evacsim::guidance::test_support
