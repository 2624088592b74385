// The solver interface: any backend that solves an NmpcProblem.
#pragma once

#include <memory>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_result.h"

namespace evacsim::guidance {

class NmpcSolver {
 public:
  virtual ~NmpcSolver() = default;
  virtual const char* name() const = 0;
  // Solves `problem` as it stands (its input set) from `start`, primal and,
  // when start.has_duals, dual. Writes every field of *result, which must be
  // sized for the problem. Reports failure in result->status; never throws
  // for numerical trouble.
  virtual void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) = 0;
};

}  // namespace evacsim::guidance
