#include "engine/batch/sweep.h"

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "engine/batch/results_csv.h"
#include "engine/batch/run_folder.h"
#include "engine/batch/validate_option.h"
#include "engine/common/worker_pool.h"
#include "engine/humans/key_script.h"
#include "engine/recording/rendered_sight.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/trial_human.h"

namespace evacsim::engine {

void SweepOptions::Validate() const {
  if (repeat == 0) sampling.Validate();
  CheckOption("repeat", repeat, repeat >= 0);
  if (methods.empty()) throw std::invalid_argument("no method to run");
  CheckOption("jobs", jobs, jobs >= 1);
  CheckOption("shards", shards, shards >= 1);
  if (shard < 0 || shard >= shards) {
    throw std::invalid_argument("shard must be in 0.." + std::to_string(shards - 1) + " (got " +
                                std::to_string(shard) + ")");
  }
}

Scene CellScene(const Scene& scene, Messiness level, int repeat) {
  Scene s = scene;
  s.messiness = level;
  if (repeat >= 0) s.sim.seed = TrialSeed(scene, repeat);
  return s;
}

namespace {

// A world a sweep flies in: a scene at a level, with the furniture of a seed
// (0 where no furniture is placed).
using WorldKey = std::tuple<int, Messiness, std::uint64_t>;

// One trial: its row's identity, and its cell: the scene at its level (and,
// repeating, with its repeat's seed), as its world was built.
struct Job {
  TrialRow row;  // without the summary
  int cell = 0;  // in Plan::cells
  WorldKey world;
};

struct Plan {
  std::vector<Scene> cells;
  std::vector<Job> jobs;  // the shard's, in trial order
};

std::vector<Messiness> Levels(const Scene& scene, const SweepOptions& options) {
  return options.messiness.empty() ? std::vector<Messiness>{scene.messiness} : options.messiness;
}

WorldKey KeyOf(int scene_index, const Scene& level) {
  const bool furnished = level.world.furniture_line != 0 && level.messiness != Messiness::kZero;
  return {scene_index, level.messiness, furnished ? level.sim.seed : 0};
}

// Trials per scene, checked against kMaxSweepTrials before any is made.
std::vector<int> TrialsPerScene(const std::vector<Scene>& scenes, const SweepOptions& options) {
  std::vector<int> counts;
  long long total = 0;
  for (const Scene& scene : scenes) {
    const long long n = static_cast<long long>(Levels(scene, options).size()) *
                        options.StartsPerLevel() * static_cast<long long>(options.methods.size());
    total += n;
    if (total > kMaxSweepTrials) {
      throw std::invalid_argument("the sweep has more than " + std::to_string(kMaxSweepTrials) +
                                  " trials (the limit kMaxSweepTrials)");
    }
    counts.push_back(int(n));
  }
  return counts;
}

// Trial t of scene s, its k-th: levels, then starts, then methods.
TrialRow RowOf(const Scene& base, const SweepOptions& options, int trial, int k) {
  const int methods = int(options.methods.size());
  const int starts = options.StartsPerLevel();
  TrialRow row;
  row.trial = trial;
  row.scene = base.file;
  row.messiness = Levels(base, options)[k / methods / starts];
  row.method = options.methods[k % methods];
  row.solver = base.guidance.solver;
  row.start = k / methods % starts;
  row.seed = TrialSeed(base, row.start);
  return row;
}

// The shard's jobs, each cell's scene made once.
Plan ShardPlan(const std::vector<Scene>& scenes, const SweepOptions& options) {
  const std::vector<int> per_scene = TrialsPerScene(scenes, options);
  Plan plan;
  std::map<std::tuple<int, Messiness, int>, int> cells;
  int first = 0;
  for (int s = 0; s < int(scenes.size()); ++s) {
    for (int t = first; t < first + per_scene[s]; ++t) {
      if (t % options.shards != options.shard) continue;
      Job job;
      job.row = RowOf(scenes[s], options, t, t - first);
      const int repeat = options.repeat > 0 ? job.row.start : -1;
      const auto [it, fresh] =
          cells.emplace(std::make_tuple(s, job.row.messiness, repeat), int(plan.cells.size()));
      if (fresh) plan.cells.push_back(CellScene(scenes[s], job.row.messiness, repeat));
      job.cell = it->second;
      job.world = KeyOf(s, plan.cells[job.cell]);
      plan.jobs.push_back(std::move(job));
    }
    first += per_scene[s];
  }
  return plan;
}

// Every world the jobs fly in, the scenes' own (`models`) reused.
std::map<WorldKey, WorldModel> BuildWorlds(const std::vector<Scene>& scenes, const Plan& plan,
                                           std::vector<WorldModel> models) {
  std::map<WorldKey, WorldModel> worlds;
  for (int s = 0; s < int(models.size()); ++s) worlds[KeyOf(s, scenes[s])] = std::move(models[s]);
  std::set<WorldKey> used;
  for (const Job& job : plan.jobs) {
    used.insert(job.world);
    if (!worlds.count(job.world)) worlds[job.world] = BuildWorldModel(plan.cells[job.cell]);
  }
  for (auto it = worlds.begin(); it != worlds.end();) {
    it = used.count(it->first) ? std::next(it) : worlds.erase(it);
  }
  return worlds;
}

// Each (world, start) once, before any trial runs: its methods are
// consecutive jobs and share it, and a start that cannot be placed fails
// the sweep at once.
void PlaceStarts(const SweepOptions& options, const std::map<WorldKey, WorldModel>& worlds,
                 Plan* plan) {
  std::vector<Job>& jobs = plan->jobs;
  for (size_t i = 0; i < jobs.size(); ++i) {
    Job& job = jobs[i];
    const Scene& cell = plan->cells[job.cell];
    const Job* previous = i > 0 ? &jobs[i - 1] : nullptr;
    if (previous && previous->world == job.world && previous->row.start == job.row.start) {
      job.row.pose = previous->row.pose;
    } else {
      const WorldModel& model = worlds.at(job.world);
      job.row.pose = options.repeat > 0 ? JitterStart(cell, model, job.row.start)
                                        : SampleStart(cell, model, options.sampling, job.row.start);
    }
    job.row.exit_distance_m = (job.row.pose.human.position - cell.goal).norm();
  }
}

bool SamePose(const Pose2& a, const Pose2& b) {
  return a.position == b.position && a.yaw == b.yaw;
}

// The same trial, posed the same way (results.csv keeps numbers exactly).
bool SameTrial(const TrialRow& a, const TrialRow& b) {
  return a.trial == b.trial && a.scene == b.scene && a.messiness == b.messiness &&
         a.start == b.start && a.seed == b.seed && a.method == b.method && a.solver == b.solver &&
         SamePose(a.pose.human, b.pose.human) && SamePose(a.pose.uav, b.pose.uav);
}

std::string Describe(const TrialRow& r) {
  return r.scene + " " + ToString(r.messiness) + " start " + std::to_string(r.start) + " " +
         ToString(r.method) + " seed " + std::to_string(r.seed);
}

// The finished rows by job index; throws where one is not this shard's.
std::map<size_t, TrialRow> MatchFinished(const std::vector<Job>& jobs,
                                         const std::vector<TrialRow>& finished,
                                         const std::string& source) {
  std::map<int, size_t> index;
  for (size_t i = 0; i < jobs.size(); ++i) index[jobs[i].row.trial] = i;
  std::map<size_t, TrialRow> matched;
  for (const TrialRow& r : finished) {
    const auto it = index.find(r.trial);
    if (it == index.end() || !SameTrial(r, jobs[it->second].row)) {
      const std::string here = it == index.end() ? "no such trial in this shard"
                               : Describe(r) == Describe(jobs[it->second].row)
                                   ? "here its start poses or solver differ"
                                   : "here it is " + Describe(jobs[it->second].row);
      throw std::runtime_error((source.empty() ? "" : source + ": ") + "trial " +
                               std::to_string(r.trial) + " (" + Describe(r) +
                               ") is not this sweep's (" + here +
                               "); resume with the same scenes and options, or use another --out");
    }
    matched[it->second] = r;
  }
  return matched;
}

// Each key file the trials to run replay, read before any trial runs.
void CheckKeyFiles(const SweepOptions& options, const std::vector<Job>& jobs,
                   const std::vector<TrialRow>& finished) {
  if (options.keys_dir.empty()) return;
  std::set<int> done;
  for (const TrialRow& r : finished) done.insert(r.trial);
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (done.count(jobs[i].row.trial)) continue;
    const std::filesystem::path file = options.keys_dir / KeyFile(jobs[i].row);
    if (!std::filesystem::is_regular_file(file)) {
      throw SceneError(file.string() + ": no key file for trial " +
                       std::to_string(jobs[i].row.trial) + " (" + Describe(jobs[i].row) + ")");
    }
    ReadKeyScript(file);
  }
}

void CheckRunFolderNames(const std::vector<Scene>& scenes) {
  std::map<std::string, std::string> stems;
  for (const Scene& s : scenes) {
    const std::string stem = std::filesystem::path(s.file).stem().string();
    const auto [it, fresh] = stems.emplace(stem, s.file);
    if (!fresh) {
      throw std::invalid_argument("scenes " + it->second + " and " + s.file + " share the name '" +
                                  stem + "': their run folders would clash");
    }
  }
}

// Runs the jobs' trials, each person who looks at images through a renderer
// of the job's world (one at a time: the jobs come world by world).
class JobRunner {
 public:
  JobRunner(const SweepOptions& options, const std::map<WorldKey, WorldModel>& worlds)
      : options_(options), worlds_(worlds) {}

  TrialRow Run(const Job& job, const Scene& cell) {
    TrialRow row = job.row;
    Scene scene = TrialScene(cell, row.pose, row.method, row.seed);
    if (!options_.keys_dir.empty()) {
      scene.human.keys_file = std::filesystem::absolute(options_.keys_dir / KeyFile(row)).string();
    }
    const WorldModel& model = worlds_.at(job.world);
    const TrialSetup setup = MakeTrialSetup(scene, model);
    if (LooksAtImages(setup) && (!renderer_ || renderer_world_ != job.world)) {
      renderer_.reset();
      renderer_ = std::make_unique<TrialRenderer>(model, scene.render);
      renderer_world_ = job.world;
    }
    const std::unique_ptr<RenderedSight> sight = SightFor(setup, renderer_.get());
    const TrialResult result = RunSetupTrial(setup, sight.get());
    row.summary = Summarize(setup, result);
    if (!options_.runs_dir.empty()) {
      WriteRunFolder(options_.runs_dir, row, result.steps, setup.config.dt_s, model);
    }
    return row;
  }

 private:
  const SweepOptions& options_;
  const std::map<WorldKey, WorldModel>& worlds_;
  std::unique_ptr<TrialRenderer> renderer_;
  WorldKey renderer_world_;
};

}  // namespace

std::vector<TrialRow> RunSweep(const std::vector<Scene>& scenes, const SweepOptions& options,
                               const SweepProgress& progress, std::vector<WorldModel> models) {
  options.Validate();
  if (!models.empty() && models.size() != scenes.size()) {
    throw std::invalid_argument("RunSweep: one world model per scene");
  }
  if (!options.runs_dir.empty()) CheckRunFolderNames(scenes);
  Plan plan = ShardPlan(scenes, options);
  const std::vector<Job>& jobs = plan.jobs;
  CheckKeyFiles(options, jobs, options.finished);
  const std::map<WorldKey, WorldModel> worlds = BuildWorlds(scenes, plan, std::move(models));
  PlaceStarts(options, worlds, &plan);
  const std::map<size_t, TrialRow> finished =
      MatchFinished(jobs, options.finished, options.finished_source);

  std::vector<TrialRow> rows(jobs.size());
  std::vector<size_t> to_run;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const auto it = finished.find(i);
    if (it != finished.end()) {
      rows[i] = it->second;
    } else {
      to_run.push_back(i);
    }
  }
  // Workers are processes, not threads: Debian's sequential MUMPS keeps its
  // state in Fortran module variables, and two Ipopt solves in one process
  // at once corrupt it ("Attempt to DEALLOCATE unallocated"). Each worker
  // claims the next trial from a counter in shared memory and sends each
  // finished row back as a results.csv line. A person who looks at images
  // needs a GL context: each process makes its own (a worker after its fork).
  JobRunner runner(options, worlds);
  const int total = int(to_run.size());
  const int workers = std::min<int>(options.jobs, total);
  if (workers <= 1) {
    for (int n = 0; n < total; ++n) {
      const Job& job = jobs[to_run[n]];
      rows[to_run[n]] = runner.Run(job, plan.cells[job.cell]);
      if (progress) progress(rows[to_run[n]], n + 1, total);
    }
    return rows;
  }
  WorkerPool pool(workers, to_run.size(), [&](size_t n) {
    const Job& job = jobs[to_run[n]];
    return std::to_string(n) + " " + ResultsCsvLine(runner.Run(job, plan.cells[job.cell]));
  });
  int done = 0;
  for (std::string line; pool.Next(&line);) {
    const size_t space = line.find(' ');
    const size_t i = to_run[std::stoul(line.substr(0, space))];
    rows[i] = ParseResultsCsv(ResultsCsv({}) + line.substr(space + 1) + "\n", "worker")[0];
    if (progress) progress(rows[i], ++done, total);
  }
  return rows;
}

}  // namespace evacsim::engine
