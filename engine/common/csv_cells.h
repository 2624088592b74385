// The cells of one line of a plain CSV file (no quoting), as results.csv and
// the trajectory logs `analyze` reads are written.
#pragma once

#include <string>
#include <vector>

namespace evacsim::engine {

// Split at commas; a trailing comma ends an empty cell. Cells are as written
// (no trimming).
std::vector<std::string> CsvCells(const std::string& line);

}  // namespace evacsim::engine
