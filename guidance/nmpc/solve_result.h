// What one NMPC solve returns: a value, never an exception.
#pragma once

#include <Eigen/Core>

#include "guidance/nmpc/unicycle.h"

namespace evacsim::guidance {

class NmpcProblem;

enum class SolveStatus {
  kSuccess,     // converged to the requested tolerance
  kAcceptable,  // converged to the acceptable tolerance only
  kMaxIterations,
  kTimeLimit,
  kInfeasible,        // the solver concluded the constraints cannot hold
  kNumericalFailure,  // restoration failed, too small steps, NaN in evaluation
  kInvalidInput,      // the input failed CheckInput; nothing was solved
  kSolverError,       // any other failure of the backend
};

const char* ToString(SolveStatus status);
// A plan with this status may be flown.
inline bool IsUsable(SolveStatus s) {
  return s == SolveStatus::kSuccess || s == SolveStatus::kAcceptable;
}

// A primal-dual point of the NLP, in NmpcProblem's variable and row order.
struct Iterate {
  Eigen::VectorXd z;        // primal
  Eigen::VectorXd lambda;   // constraint multipliers
  Eigen::VectorXd z_lower;  // lower-bound multipliers
  Eigen::VectorXd z_upper;  // upper-bound multipliers
  bool has_duals = false;

  void Resize(const NmpcProblem& problem);  // allocates; call before the loop
};

struct SolveResult {
  SolveStatus status = SolveStatus::kSolverError;
  int iterations = 0;
  double solve_ms = 0.0;
  double objective = 0.0;
  Iterate iterate;  // the returned point (the last iterate on failure)
  // The predicted trajectory (knots 0..N, one per column) and its controls.
  Eigen::Matrix<double, unicycle::kNx, Eigen::Dynamic> states;
  Eigen::Matrix<double, unicycle::kNu, Eigen::Dynamic> controls;
  unicycle::Control first_control = unicycle::Control::Zero();

  void Resize(const NmpcProblem& problem);
  // Fills states, controls and first_control from iterate.z.
  void ExtractTrajectory(const NmpcProblem& problem);
};

}  // namespace evacsim::guidance
