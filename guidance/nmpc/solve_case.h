// One NMPC solve as a reproducible case: the problem's input and switch
// step, and the start it was solved from, as one line of text (every double
// in full), so that a solve the structured backend failed in a long sweep
// can be replayed on its own (tests, EVACSIM_RECORD_FAILED_SOLVES).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_result.h"

namespace evacsim::guidance {

struct SolveCase {
  std::string label;  // free text without spaces, e.g. the status it ended in
  NmpcInput input;
  int switch_step = 1;
  Iterate start;
};

// The problem's input as set, its switch step and `start`, one line.
void WriteSolveCase(std::ostream& out, const std::string& label, const NmpcProblem& problem,
                    const Iterate& start);
// Every case of `in`, for a problem of `params`' size; throws
// std::runtime_error on a malformed line.
std::vector<SolveCase> ReadSolveCases(std::istream& in, const NmpcParams& params);

}  // namespace evacsim::guidance
