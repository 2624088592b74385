// evacsim trials: a sweep (scenes x messiness levels x starts x methods, the
// paper's Tables I and II) in J worker processes, optionally one shard of it,
// resumable; evacsim merge: joins shards into one sweep.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "app/human_option.h"
#include "app/solver_option.h"
#include "engine/batch/results_csv.h"
#include "engine/batch/row_journal.h"
#include "engine/batch/run_folder.h"
#include "engine/batch/sweep.h"
#include "engine/batch/sweep_summary.h"
#include "engine/common/atomic_file.h"
#include "engine/common/printable.h"
#include "engine/common/read_file.h"
#include "engine/scene/trial_builder.h"

namespace evacsim::app {

namespace {

namespace fs = std::filesystem;

struct TrialsOptions {
  std::vector<std::string> scenes;
  std::string methods = "context,no-context,hand-off";
  std::optional<engine::SolverKind> solver;  // default: each scene's
  engine::StartSampling sampling;
  int jobs = 0;  // 0: one per core
  std::string shard = "0/1";
  std::string out = "out/trials";
  std::string messiness;  // comma-separated levels; empty: each scene's
  int repeat = 0;
  bool resume = false;
  std::string human;  // cone, vision or keys; empty: each scene's
  std::string keys;
  std::string keys_dir;
};

// A comma-separated list for `flag`: each name once, at least one.
template <typename T>
std::vector<T> ParseNames(const std::string& text, const std::string& flag, const std::string& noun,
                          const char* choices, bool (*parse)(const std::string&, T*)) {
  std::vector<T> values;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    T value;
    if (!parse(name, &value)) {
      throw std::runtime_error(flag + ": unknown " + noun + " '" + engine::Printable(name) + "' (" +
                               choices + ")");
    }
    if (std::find(values.begin(), values.end(), value) != values.end()) {
      throw std::runtime_error(flag + ": '" + engine::Printable(name) + "' is given twice");
    }
    values.push_back(value);
  }
  if (values.empty()) throw std::runtime_error(flag + ": no " + noun + " given");
  return values;
}

std::vector<engine::GuidanceMethod> ParseMethods(const std::string& text) {
  return ParseNames(text, "--methods", "method", "context, no-context or hand-off",
                    &engine::ParseGuidanceMethod);
}

// Empty: each scene at its own level.
std::vector<engine::Messiness> ParseLevels(const std::string& text) {
  if (text.empty()) return {};
  return ParseNames(text, "--messiness", "level", "zero, medium or high", &engine::ParseMessiness);
}

void ParseShard(const std::string& text, engine::SweepOptions* options) {
  int index = 0, count = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &index, &slash, &count, &extra) != 3 || slash != '/' ||
      count < 1 || index < 0 || index >= count) {
    throw std::runtime_error("--shard must be I/N with 0 <= I < N (got '" +
                             engine::Printable(text) + "')");
  }
  options->shard = index;
  options->shards = count;
}

// Furniture needs a scene that says where it may stand.
void CheckLevels(const engine::Scene& scene, const std::vector<engine::Messiness>& levels) {
  for (const engine::Messiness level : levels) {
    if (level != engine::Messiness::kZero && scene.world.furniture_line == 0) {
      throw std::runtime_error(scene.file + ": --messiness " + engine::ToString(level) +
                               " needs world.furniture (where its furniture may stand)");
    }
  }
}

const char* const kJournal = "results.partial.csv";

// What a sweep stopped part-way in `out` left, and what --resume keeps.
struct Partials {
  std::vector<engine::TrialRow> finished;
  std::string source;         // the file they come from
  bool from_results = false;  // a finished sweep's: journalled with the first new row
};

// Without --resume, a stopped sweep's journal is kept and the sweep refused,
// so that nothing is lost by a forgotten flag. With it, the journal holds the
// finished rows, or else a finished sweep's results.csv does.
Partials ReadPartials(const fs::path& out, bool resume) {
  const fs::path results = out / "results.csv", journal = out / kJournal;
  Partials p;
  if (!resume) {
    if (fs::exists(journal)) {
      throw std::runtime_error(journal.string() +
                               ": a sweep was stopped here; --resume continues it (or remove the "
                               "file to start again)");
    }
    fs::remove_all(out / engine::kPartialRunsFolder);  // folders of no journalled row
    return p;
  }
  if (fs::exists(journal)) {
    p.source = journal.string();
    std::set<int> seen;
    for (engine::TrialRow& r : engine::ReadRowJournal(journal)) {
      if (seen.insert(r.trial).second) p.finished.push_back(std::move(r));
    }
  } else if (fs::exists(results)) {
    p.source = results.string();
    p.finished = engine::ParseResultsCsv(engine::ReadFile(results, "results"), p.source);
    p.from_results = true;
    fs::remove_all(out / engine::kPartialRunsFolder);
    engine::CopyRunFolders(out / engine::kRunsFolder, out / engine::kPartialRunsFolder, p.finished);
  }
  return p;
}

void WriteSweep(const fs::path& dir, const std::vector<engine::TrialRow>& rows) {
  engine::WriteFileAtomically(dir / "results.csv", engine::ResultsCsv(rows));
  engine::WriteFileAtomically(dir / "summary.json", engine::SweepSummary(rows).dump(2) + "\n");
  engine::WriteFileAtomically(dir / "table.md", engine::SweepTable(rows));
  engine::CommitRunFolders(dir, rows);
}

std::string Clock(double seconds) {
  char text[32];
  const int s = int(seconds + 0.5);
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

std::vector<engine::Scene> LoadScenes(const TrialsOptions& o, const engine::SweepOptions& options,
                                      std::vector<engine::WorldModel>* models) {
  std::vector<engine::Scene> scenes;
  models->resize(o.scenes.size());
  for (size_t i = 0; i < o.scenes.size(); ++i) {
    scenes.push_back(engine::LoadScene(o.scenes[i], &(*models)[i]));
    engine::Scene& scene = scenes.back();
    CheckLevels(scene, options.messiness);
    if (o.solver) scene.guidance.solver = *o.solver;
    ApplyHumanOptions(o.human, o.keys, &scene);
    if (!o.keys_dir.empty() && scene.human.model != engine::HumanModel::kKeys) {
      throw std::runtime_error("--keys-dir needs the key-file person (--human keys)");
    }
    // The person's checks, before the sweep (each trial's key file: RunSweep).
    if (o.keys_dir.empty()) engine::MakeTrialSetup(scene, (*models)[i]);
  }
  return scenes;
}

engine::SweepOptions SweepOptionsOf(const TrialsOptions& o) {
  engine::SweepOptions options;
  options.methods = ParseMethods(o.methods);
  options.messiness = ParseLevels(o.messiness);
  options.sampling = o.sampling;
  options.repeat = o.repeat;
  options.jobs = o.jobs > 0 ? o.jobs : std::max(1, int(std::thread::hardware_concurrency()));
  ParseShard(o.shard, &options);
  options.Validate();
  if (!o.keys_dir.empty()) options.keys_dir = fs::absolute(o.keys_dir);
  options.runs_dir = fs::path(o.out) / engine::kPartialRunsFolder;
  return options;
}

void PrintSettings(const TrialsOptions& o, const engine::SweepOptions& options,
                   const std::vector<engine::Scene>& scenes) {
  std::string seeds;
  for (const engine::Scene& s : scenes) {
    seeds += (seeds.empty() ? "" : ", ") + s.file + " seed " + std::to_string(s.sim.seed) +
             " solver " + engine::ToString(s.guidance.solver) + " human " +
             engine::ToString(s.human.model);
  }
  const std::string resuming =
      o.resume ? ", resuming after " + std::to_string(options.finished.size()) + " finished trials"
               : "";
  std::fprintf(
      stderr, "evacsim trials: %s; methods %s, messiness %s, %d %s, %d jobs, shard %s, out %s%s\n",
      seeds.c_str(), o.methods.c_str(), o.messiness.empty() ? "the scenes'" : o.messiness.c_str(),
      options.StartsPerLevel(), o.repeat > 0 ? "repeats" : "starts", options.jobs, o.shard.c_str(),
      o.out.c_str(), resuming.c_str());
}

void PrintProgress(const engine::TrialRow& row, int done, int total, int failed, double t) {
  std::fprintf(stderr,
               "trials: %d/%d (%d not reached) %s %s start %d %s: %s in %.1f s; elapsed %s, "
               "eta %s\n",
               done, total, failed, row.scene.c_str(), engine::ToString(row.messiness), row.start,
               engine::ToString(row.method),
               row.summary.reached   ? "reached"
               : row.summary.stalled ? "stalled, not reached"
                                     : "not reached",
               row.summary.tmt_s, Clock(t).c_str(), Clock(t / done * (total - done)).c_str());
}

void Trials(const TrialsOptions& o) {
  engine::SweepOptions options = SweepOptionsOf(o);
  std::vector<engine::WorldModel> models;
  const std::vector<engine::Scene> scenes = LoadScenes(o, options, &models);
  const fs::path out(o.out);
  engine::EnsureWritableDirectory(out);  // before the sweep, not after it
  const Partials partials = ReadPartials(out, o.resume);
  options.finished = partials.finished;
  options.finished_source = partials.source;
  PrintSettings(o, options, scenes);

  engine::RowJournal journal(out / kJournal, /*keep=*/!partials.from_results);
  bool journalled = !partials.from_results;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  int ran = 0, failed = 0;
  const auto progress = [&](const engine::TrialRow& row, int done, int total) {
    if (!journalled) {  // a finished sweep resumed: its rows first
      for (const engine::TrialRow& r : partials.finished) journal.Append(r);
      journalled = true;
    }
    journal.Append(row);
    ++ran;
    failed += row.summary.reached ? 0 : 1;
    PrintProgress(row, done, total, failed, elapsed());
  };
  const std::vector<engine::TrialRow> rows =
      engine::RunSweep(scenes, options, progress, std::move(models));
  WriteSweep(out, rows);
  fs::remove(out / kJournal);
  const double wall = elapsed();
  std::printf("%s", engine::SweepTable(rows).c_str());
  std::printf("wrote results.csv, summary.json, table.md and runs/ to %s\n", out.string().c_str());
  nlohmann::ordered_json j;
  j["trials"] = rows.size();
  j["ran"] = ran;
  j["jobs"] = options.jobs;
  j["shard"] = o.shard;
  j["wall_s"] = wall;
  j["trials_per_minute"] = wall > 0.0 ? 60.0 * double(ran) / wall : 0.0;
  j["not_reached"] = std::count_if(rows.begin(), rows.end(),
                                   [](const engine::TrialRow& r) { return !r.summary.reached; });
  std::printf("%s\n", j.dump().c_str());
}

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

void Merge(const MergeOptions& o) {
  std::vector<engine::TrialRow> rows;
  for (const std::string& dir : o.dirs) {
    const fs::path file = fs::path(dir) / "results.csv";
    for (engine::TrialRow& r :
         engine::ParseResultsCsv(engine::ReadFile(file, "results"), file.string())) {
      rows.push_back(std::move(r));
    }
  }
  std::sort(rows.begin(), rows.end(),
            [](const engine::TrialRow& a, const engine::TrialRow& b) { return a.trial < b.trial; });
  // The trials of a whole sweep are numbered 0..T-1: a gap is a missing
  // shard (or shards of different sweeps).
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i].trial == rows[i - 1].trial) {
      throw std::runtime_error("trial " + std::to_string(rows[i].trial) +
                               " is in more than one shard");
    }
    if (rows[i].trial != int(i)) {
      throw std::runtime_error("trial " + std::to_string(i) +
                               " is in no shard given (is a shard missing?)");
    }
  }
  const fs::path out(o.out);
  engine::EnsureWritableDirectory(out);
  fs::remove_all(out / engine::kPartialRunsFolder);
  for (const std::string& dir : o.dirs) {
    engine::CopyRunFolders(fs::path(dir) / engine::kRunsFolder, out / engine::kPartialRunsFolder,
                           rows);
  }
  WriteSweep(out, rows);
  std::printf("%s", engine::SweepTable(rows).c_str());
  std::printf("merged %zu trials from %zu folders into %s\n", rows.size(), o.dirs.size(),
              out.string().c_str());
}

}  // namespace

void AddTrialsCommand(CLI::App& app) {
  auto o = std::make_shared<TrialsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "trials",
      "Run a sweep (the paper's Tables I and II): every method from K seeded starts of each "
      "scene at each messiness level");
  cmd->add_option("scenes", o->scenes, "Scene files (YAML)")->required();
  cmd->add_option("--methods", o->methods, "Comma-separated methods")->capture_default_str();
  AddSolverOption(cmd, &o->solver,
                  "NMPC backend, ipopt or structured (default: each scene's guidance.solver)");
  AddHumanOptions(cmd, &o->human, &o->keys);
  CLI::Option* starts =
      cmd->add_option("--starts", o->sampling.count,
                      "Start poses per scene and level, drawn over its free space")
          ->capture_default_str();
  CLI::Option* distance =
      cmd->add_option("--min-distance", o->sampling.min_exit_distance_m,
                      "Least straight-line distance (m) from a start to the exit")
          ->capture_default_str();
  cmd->add_option("--repeat", o->repeat,
                  "Instead of drawn starts: K seeded repeats of each scene's own start, each "
                  "jittered and with its own furniture")
      ->excludes(starts)
      ->excludes(distance);
  cmd->add_option("--messiness", o->messiness,
                  "Comma-separated levels (zero, medium, high) to run each scene at (default: "
                  "each scene's messiness)");
  cmd->add_flag("--resume", o->resume,
                "Keep the trials already in the output folder (finished, or in a sweep stopped "
                "part-way) and run only the others");
  cmd->add_option("--keys-dir", o->keys_dir,
                  "With --human keys: each trial replays DIR/METHOD/SCENE-LEVEL-START.keys");
  cmd->add_option("--jobs,-j", o->jobs, "Worker processes (default, or 0: one per core)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--shard", o->shard, "Run only trial numbers t with t % N == I")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->callback([o]() { Trials(*o); });

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Join the output folders of trial shards");
  merge->add_option("dirs", m->dirs, "Shard output folders")->required();
  merge->add_option("--out", m->out, "Output folder")->required();
  merge->callback([m]() { Merge(*m); });
}

}  // namespace evacsim::app
