// What a sweep's rows come to per scene, messiness level and method:
// summary.json and table.md, the latter beside the paper's Table I and, for
// the campus, its Table II.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/batch/sweep.h"

namespace evacsim::engine {

// Per scene, level and method: the solver, trials, success rate, attention (mean,
// median), TMT and tmt_ratio (mean, median, of the trials that reached the
// exit), collisions, fallbacks, solver fallbacks, and the mean start distance
// to the exit.
nlohmann::ordered_json SweepSummary(const std::vector<TrialRow>& rows);
// Table I's layout, ours beside the paper's (for the scenes simple, maze and
// forest); for a scene named campus, also Table II's.
std::string SweepTable(const std::vector<TrialRow>& rows);

}  // namespace evacsim::engine
