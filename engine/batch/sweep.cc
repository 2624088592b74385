#include "engine/batch/sweep.h"

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/batch/results_csv.h"
#include "engine/batch/validate_option.h"
#include "engine/common/worker_pool.h"
#include "engine/recording/rendered_sight.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/trial_human.h"

namespace evacsim::engine {

void SweepOptions::Validate() const {
  sampling.Validate();
  if (methods.empty()) throw std::invalid_argument("no method to run");
  CheckOption("jobs", jobs, jobs >= 1);
  CheckOption("shards", shards, shards >= 1);
  if (shard < 0 || shard >= shards) {
    throw std::invalid_argument("shard must be in 0.." + std::to_string(shards - 1) + " (got " +
                                std::to_string(shard) + ")");
  }
}

std::vector<TrialRow> RunSweep(const std::vector<Scene>& scenes, const SweepOptions& options,
                               const SweepProgress& progress, std::vector<WorldModel> models) {
  options.Validate();
  if (!models.empty() && models.size() != scenes.size()) {
    throw std::invalid_argument("RunSweep: one world model per scene");
  }
  const int per_scene = options.sampling.count * int(options.methods.size());
  // The shard's trials, their scenes' worlds built once.
  struct Job {
    int trial, scene, start;
    GuidanceMethod method;
  };
  std::vector<Job> jobs;
  const bool build = models.empty();
  if (build) models.resize(scenes.size());
  for (int s = 0; s < int(scenes.size()); ++s) {
    for (int k = 0; k < per_scene; ++k) {
      const int trial = s * per_scene + k;
      if (trial % options.shards != options.shard) continue;
      jobs.push_back(
          {trial, s, k / int(options.methods.size()), options.methods[k % options.methods.size()]});
    }
    if (build && !jobs.empty() && jobs.back().scene == s) models[s] = BuildWorldModel(scenes[s]);
  }
  // Each start once, before any trial runs: its methods are consecutive jobs
  // and share it, and a start that cannot be placed fails the sweep at once.
  std::vector<StartPose> poses(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    const bool same = i > 0 && jobs[i - 1].scene == job.scene && jobs[i - 1].start == job.start;
    poses[i] = same
                   ? poses[i - 1]
                   : SampleStart(scenes[job.scene], models[job.scene], options.sampling, job.start);
  }

  // Workers are processes, not threads: Debian's sequential MUMPS keeps its
  // state in Fortran module variables, and two Ipopt solves in one process
  // at once corrupt it ("Attempt to DEALLOCATE unallocated"). Each worker
  // claims the next trial from a counter in shared memory and sends each
  // finished row back as a results.csv line.
  std::vector<TrialRow> rows(jobs.size());
  // A person who looks at images needs a GL context: each process makes its
  // own (a worker after its fork), one renderer per scene.
  std::map<int, std::unique_ptr<TrialRenderer>> renderers;
  const auto run_job = [&](size_t i) {
    const Job& job = jobs[i];
    const Scene& base = scenes[job.scene];
    TrialRow row;
    row.trial = job.trial;
    row.scene = base.file;
    row.method = job.method;
    row.solver = base.guidance.solver;
    row.start = job.start;
    row.seed = TrialSeed(base, job.start);
    row.pose = poses[i];
    row.exit_distance_m = (row.pose.human.position - base.goal).norm();
    const Scene scene = TrialScene(base, row.pose, job.method, row.seed);
    const TrialSetup setup = MakeTrialSetup(scene, models[job.scene]);
    std::unique_ptr<TrialRenderer>& renderer = renderers[job.scene];
    if (LooksAtImages(setup) && !renderer) {
      renderer = std::make_unique<TrialRenderer>(setup, scene.render);
    }
    const std::unique_ptr<RenderedSight> sight = SightFor(setup, renderer.get());
    row.summary = Summarize(setup, RunSetupTrial(setup, sight.get()));
    return row;
  };
  const int workers = std::min<int>(options.jobs, int(jobs.size()));
  if (workers <= 1) {
    for (size_t i = 0; i < jobs.size(); ++i) {
      rows[i] = run_job(i);
      if (progress) progress(rows[i], int(i) + 1, int(jobs.size()));
    }
    return rows;
  }
  WorkerPool pool(workers, jobs.size(), [&](size_t i) {
    std::string csv = ResultsCsv({run_job(i)});
    csv.pop_back();                                                   // its newline
    return std::to_string(i) + " " + csv.substr(csv.find('\n') + 1);  // the row, no header
  });
  int done = 0;
  for (std::string line; pool.Next(&line);) {
    const size_t space = line.find(' ');
    const size_t i = std::stoul(line.substr(0, space));
    rows[i] = ParseResultsCsv(ResultsCsv({}) + line.substr(space + 1), "worker")[0];
    if (progress) progress(rows[i], ++done, int(jobs.size()));
  }
  return rows;
}

}  // namespace evacsim::engine
