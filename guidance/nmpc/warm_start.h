// Starting points for the NMPC: a cold start, and the previous solution moved
// forward in time (the receding-horizon warm start).
#pragma once

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_result.h"

namespace evacsim::guidance {

// Every knot at the initial position and heading, at rest, with zero
// controls; no duals.
void ColdStart(const NmpcProblem& problem, const unicycle::State& initial, Iterate* out);

// `from` advanced by dt seconds: knot k of *out is `from` at time k h + dt.
// States follow the collocation cubic, controls and multipliers are linear
// between knots, and the tail past the horizon holds the last control. Knot 0
// is then set to the measured `initial`. Does not allocate once *out is sized.
void ShiftIterate(const NmpcProblem& problem, const Iterate& from, double dt,
                  const unicycle::State& initial, Iterate* out);

}  // namespace evacsim::guidance
