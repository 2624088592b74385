#include "engine/analysis/run_paths.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/common/csv_cells.h"
#include "engine/common/printable.h"
#include "engine/common/read_file.h"

namespace evacsim::engine {
namespace {

// The line's cells without the blanks around them (logs from outside are
// often written with ", ").
std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> cells = CsvCells(line);
  for (std::string& cell : cells) {
    const size_t first = cell.find_first_not_of(" \t\r");
    const size_t last = cell.find_last_not_of(" \t\r");
    cell = first == std::string::npos ? "" : cell.substr(first, last - first + 1);
  }
  return cells;
}

[[noreturn]] void Fail(const std::filesystem::path& file, const std::string& problem) {
  throw FileError(file.string() + ": " + problem);
}

// The columns read: t, then the human's and the robot's x and y.
using ColumnNames = std::array<const char*, 5>;
constexpr ColumnNames kOutsideLog = {"t", "human_x", "human_y", "robot_x", "robot_y"};
constexpr ColumnNames kRunFolder = {"t", "human_x", "human_y", "uav_x", "uav_y"};
// A tracked run (a scene with `tracking:`): the positions the pose source
// gave, which the planner saw, as the paper's LPS logs are.
constexpr ColumnNames kTrackedRunFolder = {"t", "tracked_human_x", "tracked_human_y",
                                           "tracked_uav_x", "tracked_uav_y"};

// The indices of the wanted columns in the header.
std::array<size_t, 5> Columns(const std::filesystem::path& file,
                              const std::vector<std::string>& names, const ColumnNames& wanted) {
  std::array<size_t, 5> at{};
  for (int i = 0; i < 5; ++i) {
    size_t j = 0;
    while (j < names.size() && names[j] != wanted[i]) ++j;
    if (j == names.size()) Fail(file, std::string("no column ") + wanted[i] + " in the header");
    at[i] = j;
  }
  return at;
}

double Number(const std::filesystem::path& file, int line, const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(x)) {
    Fail(file,
         "line " + std::to_string(line) + ": not a finite number ('" + Printable(text) + "')");
  }
  return x;
}

}  // namespace

RunPaths ReadRunPaths(const std::filesystem::path& path) {
  const bool folder = std::filesystem::is_directory(path);
  const std::filesystem::path file = folder ? path / "trajectory.csv" : path;
  if (folder && !std::filesystem::exists(file)) Fail(path, "a run folder without trajectory.csv");
  std::istringstream in(ReadFile(file, "trajectory"));
  std::string line;
  if (!std::getline(in, line)) Fail(file, "empty, no header row");
  const std::vector<std::string> names = SplitCommas(line);
  const bool tracked = std::find(names.begin(), names.end(), "tracked_human_x") != names.end();
  const ColumnNames& wanted = !folder ? kOutsideLog : tracked ? kTrackedRunFolder : kRunFolder;
  const auto at = Columns(file, names, wanted);
  RunPaths run;
  run.source = file.string();
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = SplitCommas(line);
    double v[5];
    for (int i = 0; i < 5; ++i) {
      if (at[i] >= cells.size()) Fail(file, "line " + std::to_string(number) + ": too few columns");
      v[i] = Number(file, number, cells[at[i]]);
    }
    if (!run.t.empty() && v[0] <= run.t.back()) {
      Fail(file, "line " + std::to_string(number) + ": t does not increase");
    }
    run.t.push_back(v[0]);
    run.human.push_back({v[1], v[2]});
    run.robot.push_back({v[3], v[4]});
  }
  if (run.t.size() < 2) Fail(file, "fewer than 2 rows");
  return run;
}

}  // namespace evacsim::engine
