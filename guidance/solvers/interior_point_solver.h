// The structured backend: our primal-dual interior-point method.
#pragma once

#include <memory>

#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::guidance {

// Settings of the structured backend: a primal-dual interior-point method
// whose Newton steps factor the KKT matrix stage by stage. The tolerances
// mean what Ipopt's do, so that the two backends stop at the same accuracy.
struct StructuredSettings {
  double tol = 1e-5;              // overall (scaled) NLP error
  double acceptable_tol = 1e-4;   // reported as kAcceptable when tol is not reached
  double constr_viol_tol = 1e-6;  // unscaled constraint violation for success
  int max_iter = 150;             // a cold start
  int warm_max_iter = 60;         // a warm start
  double max_wall_s = 0.5;        // a solve that takes longer is kTimeLimit; inf: none
  double warm_mu_init = 1e-4;     // barrier parameter of a warm start
  double warm_bound_push = 1e-5;  // how far a warm start is pushed off bounds
};

std::unique_ptr<NmpcSolver> MakeStructuredSolver(const StructuredSettings& settings = {});

}  // namespace evacsim::guidance
