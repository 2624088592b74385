#include "engine/common/csv_cells.h"

#include <sstream>

namespace evacsim::engine {

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream fields(line);
  for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace evacsim::engine
