#include "guidance/nmpc/solve_result.h"

#include "guidance/nmpc/nmpc_problem.h"

namespace evacsim::guidance {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
    case SolveStatus::kInvalidInput: return "invalid_input";
    case SolveStatus::kSolverError: return "solver_error";
  }
  return "unknown";
}

void Iterate::Resize(const NmpcProblem& problem) {
  z.setZero(problem.num_variables());
  lambda.setZero(problem.num_constraints());
  z_lower.setZero(problem.num_variables());
  z_upper.setZero(problem.num_variables());
  has_duals = false;
}

void SolveResult::Resize(const NmpcProblem& problem) {
  iterate.Resize(problem);
  states.setZero(unicycle::kNx, problem.steps() + 1);
  controls.setZero(unicycle::kNu, problem.steps() + 1);
}

void SolveResult::ExtractTrajectory(const NmpcProblem& problem) {
  for (int k = 0; k <= problem.steps(); ++k) {
    states.col(k) = problem.StateAt(iterate.z.data(), k);
    controls.col(k) = problem.ControlAt(iterate.z.data(), k);
  }
  first_control = controls.col(0);
}

}  // namespace evacsim::guidance
