// results.csv: one row per trial of a sweep, its columns defined once.
#pragma once

#include <string>
#include <vector>

#include "engine/batch/sweep.h"

namespace evacsim::engine {

// results.csv, with a header row; numbers in their shortest exact form, so
// that ParseResultsCsv(ResultsCsv(rows)) == rows.
std::string ResultsCsv(const std::vector<TrialRow>& rows);
// One row's line, without the header or the newline.
std::string ResultsCsvLine(const TrialRow& row);
// Throws std::runtime_error naming `file` and the line on malformed input.
std::vector<TrialRow> ParseResultsCsv(const std::string& text, const std::string& file);

}  // namespace evacsim::engine
