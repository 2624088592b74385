#include "engine/batch/run_folder.h"

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "engine/common/atomic_file.h"
#include "engine/sim/trajectory_log.h"

namespace evacsim::engine {

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json RunJson(const TrialRow& row) {
  nlohmann::ordered_json json;
  json["trial"] = row.trial;
  json["scene"] = row.scene;
  json["messiness"] = ToString(row.messiness);
  json["method"] = ToString(row.method);
  json["solver"] = ToString(row.solver);
  json["start"] = row.start;
  json["seed"] = row.seed;
  json["human_start"] = {row.pose.human.position.x(), row.pose.human.position.y(),
                         row.pose.human.yaw};
  json["uav_start"] = {row.pose.uav.position.x(), row.pose.uav.position.y(), row.pose.uav.yaw};
  json.update(ToJson(row.summary));
  return json;
}

}  // namespace

fs::path RunFolder(const TrialRow& row) {
  return fs::path(ToString(row.method)) /
         (fs::path(row.scene).stem().string() + "-" + ToString(row.messiness) + "-" +
          std::to_string(row.start));
}

fs::path KeyFile(const TrialRow& row) {
  fs::path file = RunFolder(row);
  return file += ".keys";
}

void WriteRunFolder(const fs::path& runs_dir, const TrialRow& row,
                    const std::vector<TrialStep>& steps, double dt_s) {
  const fs::path target = runs_dir / RunFolder(row);
  const std::string pid = std::to_string(::getpid());
  const fs::path aside = target.parent_path() / ("." + target.filename().string() + ".new." + pid);
  const fs::path old = target.parent_path() / ("." + target.filename().string() + ".old." + pid);
  std::error_code ec;
  fs::create_directories(aside, ec);
  if (ec) throw std::runtime_error(aside.string() + ": cannot create the folder: " + ec.message());
  WriteFileAtomically(aside / "trajectory.csv", FormatTrajectoryCsv(steps, dt_s));
  WriteFileAtomically(aside / "summary.json", RunJson(row).dump(2) + "\n");
  if (fs::exists(target)) fs::rename(target, old, ec);
  if (!ec) fs::rename(aside, target, ec);
  if (ec) {
    fs::remove_all(aside);
    throw std::runtime_error(target.string() +
                             ": cannot put the run folder in place: " + ec.message());
  }
  fs::remove_all(old, ec);
}

void CopyRunFolders(const fs::path& from_runs, const fs::path& to_runs,
                    const std::vector<TrialRow>& rows) {
  for (const TrialRow& row : rows) {
    const fs::path from = from_runs / RunFolder(row), to = to_runs / RunFolder(row);
    if (!fs::is_directory(from) || fs::exists(to)) continue;
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    const fs::path aside = to.parent_path() / ("." + to.filename().string() + ".copy");
    fs::remove_all(aside, ec);
    fs::copy(from, aside, fs::copy_options::recursive, ec);
    if (!ec) fs::rename(aside, to, ec);
    if (ec) {
      throw std::runtime_error(to.string() + ": cannot copy the run folder from " + from.string() +
                               ": " + ec.message());
    }
  }
}

void CommitRunFolders(const fs::path& dir) {
  const fs::path partial = dir / kPartialRunsFolder, runs = dir / kRunsFolder;
  const fs::path old = dir / (std::string(kRunsFolder) + ".old");
  std::error_code ec;
  fs::create_directories(partial, ec);
  fs::remove_all(old, ec);
  if (fs::exists(runs)) fs::rename(runs, old, ec);
  if (!ec) fs::rename(partial, runs, ec);
  if (ec)
    throw std::runtime_error(runs.string() +
                             ": cannot put the run folders in place: " + ec.message());
  fs::remove_all(old, ec);
}

}  // namespace evacsim::engine
