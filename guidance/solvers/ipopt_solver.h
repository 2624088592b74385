// The Ipopt backend (Debian's Ipopt with MUMPS). No Ipopt header is seen here:
// the TNLP adapter is internal to ipopt_solver.cc.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::guidance {

// Settings of the Ipopt backend. The defaults are the measured best for
// receding-horizon use (see README, "The NMPC solvers and their benchmark").
struct IpoptSettings {
  double tol = 1e-5;             // overall NLP error
  double acceptable_tol = 1e-4;  // accepted after acceptable_iter iterations
  int acceptable_iter = 5;
  double constr_viol_tol = 1e-6;  // metres / level units: far below any margin
  int max_iter = 150;             // a cold start
  int warm_max_iter = 60;         // a warm start that needs more is retried cold
  double max_wall_s = 0.5;        // a solve that takes longer is a failure (wall clock); inf: none
  double warm_mu_init = 1e-4;     // barrier parameter of a warm start
  double warm_bound_push = 1e-5;  // how far a warm start is pushed off bounds
  // MUMPS on our tiny fronts: AMD ordering and a small workspace margin
  // halve the time per iteration against the defaults (README).
  int mumps_pivot_order = 0;  // ICNTL(7): 0 = AMD
  int mumps_mem_percent = 5;  // workspace margin, %; Ipopt grows it on demand
  int print_level = 0;
  std::string output_file;       // Ipopt's own log, at file_print_level 5
  bool derivative_test = false;  // run Ipopt's second-order derivative checker
  // Any further Ipopt option as name and value, applied last; a value that
  // parses as an integer or a number is passed as one. HSL solvers are
  // refused: Debian's Ipopt has only MUMPS.
  std::vector<std::pair<std::string, std::string>> options;
};

std::unique_ptr<NmpcSolver> MakeIpoptSolver(const IpoptSettings& settings = {});

}  // namespace evacsim::guidance
