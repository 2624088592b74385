// A sweep trial's own folder, ready for `evacsim analyze`: its
// trajectory.csv and summary.json, under the sweep's runs/ as
// METHOD/STEM-LEVEL-START (e.g. context/campus-high-2), so that a method's
// runs are one folder. A key-file person's keys for the trial are found by
// the same path under --keys-dir, with .keys.
#pragma once

#include <filesystem>
#include <vector>

#include "engine/batch/sweep.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

std::filesystem::path RunFolder(const TrialRow& row);
std::filesystem::path KeyFile(const TrialRow& row);

// Builds the folder beside its place and renames it there, replacing a
// folder of the same trial, so that runs_dir holds whole run folders only.
// summary.json also has the furniture and the closed pathways of `world`.
// Throws std::runtime_error naming the folder, leaving the one before.
void WriteRunFolder(const std::filesystem::path& runs_dir, const TrialRow& row,
                    const std::vector<TrialStep>& steps, double dt_s, const WorldModel& world);

// A sweep's output folder holds its finished run folders in runs/, and a
// sweep in progress writes into runs.partial/ beside it (kept for --resume).
inline const char* const kRunsFolder = "runs";
inline const char* const kPartialRunsFolder = "runs.partial";

// The rows' run folders under from_runs copied into to_runs (those present;
// a folder already in to_runs is kept).
void CopyRunFolders(const std::filesystem::path& from_runs, const std::filesystem::path& to_runs,
                    const std::vector<TrialRow>& rows);
// runs.partial/ of `dir`, with only the rows' run folders kept, becomes its
// runs/, replacing the one before.
void CommitRunFolders(const std::filesystem::path& dir, const std::vector<TrialRow>& rows);

}  // namespace evacsim::engine
