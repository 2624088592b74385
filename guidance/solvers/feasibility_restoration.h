// The feasibility restoration phase of the structured backend, in the
// manner of Ipopt's (Wachter and Biegler 2006, Sec. 3.3): where the filter
// line search fails, minimise the constraint violation
//   rho sum(p + n) + zeta/2 |D_R (z - z_R)|^2,  r(z, s) - p + n = 0,
// from the point where it failed, r = [c_E(z); g_I(z) + s - 1] the rows
// of the main problem, until the main filter accepts a point. The slack
// pairs (p, n) of each row are eliminated at their barrier-optimal values
// (Ipopt's formula for their start), which turns each row's share into a
// smooth convex penalty psi(r) ~ rho |r|; what is left is a barrier problem
// in (z, s) alone, solved by Newton steps on the same stage-structured KKT
// matrix as the main iterations (the rows get the diagonal -1/psi''),
// inertia control and an Armijo backtracking.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/solvers/stage_kkt.h"

namespace evacsim::guidance {

enum class RestorationOutcome {
  kRestored,    // a point the main algorithm accepts
  kInfeasible,  // converged to a minimiser of the violation that is not feasible
  kFailed,      // out of iterations, or no descent (Ipopt's "restoration failed")
};

class FeasibilityRestoration {
 public:
  // The main solver's problem, its KKT matrix (reused: the main iterate is
  // refactored after restoration anyway) and its variable bounds.
  FeasibilityRestoration(const NmpcProblem& problem, StageKkt* kkt, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, const std::vector<int>& lower,
                         const std::vector<int>& upper);

  // Whether the main algorithm takes (z, s), whose constraint values are g.
  using Accepts = std::function<bool(const Eigen::VectorXd& z, const Eigen::VectorXd& s,
                                     const Eigen::VectorXd& g)>;
  // From (*z, *s), strictly inside the bounds, with the main barrier
  // parameter mu; at most max_iter iterations, counted in *iterations. On
  // kRestored, (*z, *s) is the accepted point.
  RestorationOutcome Restore(double mu, int max_iter, const Accepts& accepts, Eigen::VectorXd* z,
                             Eigen::VectorXd* s, int* iterations);

 private:
  // F, the restoration barrier function at (z, s) with constraint values g;
  // also fills the rows' psi' (multipliers) and psi'' when asked.
  double Merit(const Eigen::VectorXd& z, const Eigen::VectorXd& s, const Eigen::VectorXd& g,
               bool derivatives);
  void Gradient(const Eigen::VectorXd& z, const Eigen::VectorXd& s);
  bool Factor(const Eigen::VectorXd& z, const Eigen::VectorXd& s);
  double StepBound(const Eigen::VectorXd& z, const Eigen::VectorXd& s) const;

  const NmpcProblem& problem_;
  StageKkt* kkt_;
  const Eigen::VectorXd &lo_, &hi_;
  const std::vector<int>&lower_, &upper_;
  int n_, m_, m_eq_, m_in_;
  double mu_ = 0.0, zeta_ = 0.0, last_delta_w_ = 0.0;
  Eigen::VectorXd z_ref_, d_ref_;  // z_R and D_R^2
  Eigen::VectorXd g_, r_, dpsi_, ddpsi_, grad_z_, grad_s_, jac_, hess_, primal_, row_;
  Eigen::VectorXd step_, ds_, z_trial_, s_trial_, g_trial_;
};

}  // namespace evacsim::guidance
