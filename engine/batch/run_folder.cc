#include "engine/batch/run_folder.h"

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include "engine/common/atomic_file.h"
#include "engine/sim/trajectory_log.h"

namespace evacsim::engine {

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json RunJson(const TrialRow& row, const WorldModel& world) {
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
  if (world.mesh) {
    json["furniture"] = world.furniture.size();
    json["blocked_pathways"] = world.blocked_pathways;
  }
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

// `target` replaced by `fresh` (a folder beside it), the old one moved to
// `old` and removed; on failure the old one is put back.
void Replace(const fs::path& fresh, const fs::path& target, const fs::path& old) {
  std::error_code ec;
  fs::remove_all(old, ec);
  const bool had = fs::exists(target);
  if (had) fs::rename(target, old, ec);
  if (!ec) fs::rename(fresh, target, ec);
  if (ec) {
    std::error_code ignored;
    if (had && !fs::exists(target)) fs::rename(old, target, ignored);
    fs::remove_all(fresh, ignored);
    throw std::runtime_error(target.string() + ": cannot put the folder in place: " + ec.message());
  }
  fs::remove_all(old, ec);
}

void WriteRunFolder(const fs::path& runs_dir, const TrialRow& row,
                    const std::vector<TrialStep>& steps, double dt_s, const WorldModel& world) {
  const fs::path target = runs_dir / RunFolder(row);
  const std::string hidden = "." + target.filename().string() + "." + std::to_string(::getpid());
  const fs::path aside = target.parent_path() / (hidden + ".new");
  std::error_code ec;
  fs::create_directories(aside, ec);
  if (ec) throw std::runtime_error(aside.string() + ": cannot create the folder: " + ec.message());
  try {
    WriteFileAtomically(aside / "trajectory.csv", FormatTrajectoryCsv(steps, dt_s));
    WriteFileAtomically(aside / "summary.json", RunJson(row, world).dump(2) + "\n");
  } catch (...) {
    fs::remove_all(aside, ec);
    throw;
  }
  Replace(aside, target, target.parent_path() / (hidden + ".old"));
}

void CopyRunFolders(const fs::path& from_runs, const fs::path& to_runs,
                    const std::vector<TrialRow>& rows) {
  for (const TrialRow& row : rows) {
    const fs::path from = from_runs / RunFolder(row), to = to_runs / RunFolder(row);
    if (!fs::is_directory(from) || fs::exists(to)) continue;
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    const fs::path aside = to.parent_path() / ("." + to.filename().string() + ".copy");
    if (!ec) fs::remove_all(aside, ec);
    if (!ec) fs::copy(from, aside, fs::copy_options::recursive, ec);
    if (!ec) fs::rename(aside, to, ec);
    if (ec) {
      throw std::runtime_error(to.string() + ": cannot copy the run folder from " + from.string() +
                               ": " + ec.message());
    }
  }
}

void CommitRunFolders(const fs::path& dir, const std::vector<TrialRow>& rows) {
  const fs::path partial = dir / kPartialRunsFolder;
  std::error_code ec;
  fs::create_directories(partial, ec);
  // Only the rows' folders: none of a sweep before, or one left half-built.
  std::set<fs::path> keep;
  for (const TrialRow& row : rows) keep.insert(RunFolder(row));
  std::vector<fs::path> stale;
  for (const fs::directory_entry& method : fs::directory_iterator(partial, ec)) {
    bool used = false;
    for (const fs::directory_entry& run : fs::directory_iterator(method.path(), ec)) {
      if (keep.count(fs::relative(run.path(), partial))) {
        used = true;
      } else {
        stale.push_back(run.path());
      }
    }
    if (!used) stale.push_back(method.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
  Replace(partial, dir / kRunsFolder, dir / (std::string(kRunsFolder) + ".old"));
}

}  // namespace evacsim::engine
