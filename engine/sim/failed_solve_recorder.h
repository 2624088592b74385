// A solver that records the solves its inner solver fails, as SolveCase
// lines appended to a file, so that a sweep's failures can be replayed
// (MakeSimulationSolver wraps the structured backend in one when
// EVACSIM_RECORD_FAILED_SOLVES names a file).
#pragma once

#include <memory>
#include <string>

#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::engine {

// The environment variable that turns the recording on.
inline constexpr const char* kRecordFailedSolvesVariable = "EVACSIM_RECORD_FAILED_SOLVES";

// Wraps `inner`; each unusable solve appends "<status>/<iterations>" and its
// case to `path`, one line in one write, so that a sweep's worker processes
// (and threads, under a lock) can share the file.
std::unique_ptr<guidance::NmpcSolver> RecordFailedSolves(
    std::unique_ptr<guidance::NmpcSolver> inner, std::string path);

}  // namespace evacsim::engine
