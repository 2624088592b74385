// evacsim bench mpc: a fixed, seeded receding-horizon run along a bent
// corridor of ellipses, timing every warm-started solve, then the same
// problems solved cold, or (--compare) solved again by both backends from
// the same starts.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "app/seed_option.h"
#include "app/solver_option.h"
#include "engine/batch/sweep.h"
#include "engine/common/atomic_file.h"
#include "engine/common/printable.h"
#include "engine/common/statistics.h"
#include "engine/maps/map_generators.h"
#include "engine/maps/map_server.h"
#include "engine/scene/scene.h"
#include "engine/sim/trial.h"
#include "engine/world/ellipse_world.h"
#include "guidance/mapping/ellipse_overlap.h"
#include "guidance/mapping/offline_map.h"
#include "guidance/nmpc/warm_start.h"
#include "guidance/solvers/interior_point_solver.h"
#include "guidance/solvers/ipopt_solver.h"

namespace evacsim::app {
namespace {

namespace fs = std::filesystem;

using guidance::Ellipse;

// A 3 m wide corridor with three bends (about 66 m of walking): long thin
// ellipses along the straights and round ones in the corners, so that the
// guide switches ellipses eleven times.
struct Corridor {
  std::vector<Ellipse> ellipses;
  guidance::Route route;
  Eigen::Vector2d exit;
};

Corridor BentCorridor() {
  Corridor c;
  const double w = 1.5;  // half width
  auto straight = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const Eigen::Vector2d d = b - a;
    const int pieces = static_cast<int>(std::ceil(d.norm() / 8.0));
    for (int i = 0; i < pieces; ++i) {
      const Eigen::Vector2d m = a + d * ((i + 0.5) / pieces);
      c.ellipses.push_back(guidance::EllipseFromAxes(m, 0.5 * d.norm() / pieces + 1.6, w * 1.1,
                                                     std::atan2(d.y(), d.x())));
    }
  };
  auto corner = [&](Eigen::Vector2d p) {
    c.ellipses.push_back(guidance::EllipseFromAxes(p, 2.0, 2.0, 0.0));
  };
  straight({0, 0}, {20, 0});
  corner({21, 1});
  straight({22, 2}, {22, 20});
  corner({21, 21});
  straight({20, 22}, {6, 22});
  corner({5, 23});
  straight({4, 24}, {4, 34});
  c.exit = {4, 33};
  c.route.ellipses = c.ellipses;
  for (size_t i = 0; i + 1 < c.ellipses.size(); ++i) {
    c.route.waypoints.push_back(guidance::TestOverlap(c.ellipses[i], c.ellipses[i + 1]).point);
  }
  c.route.waypoints.push_back(c.exit);
  return c;
}

// What the guide's solver was given at one step: enough to solve it again.
struct Recorded {
  guidance::NmpcInput input;
  int switch_step;
  guidance::Iterate start;
};

// bench mpc's solver of `kind`: Ipopt with the command line's settings, or
// the structured backend with its defaults and Ipopt's wall-clock limit.
std::unique_ptr<guidance::NmpcSolver> MakeBenchSolver(engine::SolverKind kind,
                                                      const guidance::IpoptSettings& ipopt) {
  if (kind == engine::SolverKind::kIpopt) return guidance::MakeIpoptSolver(ipopt);
  guidance::StructuredSettings settings;
  settings.max_wall_s = ipopt.max_wall_s;
  return guidance::MakeStructuredSolver(settings);
}

// One backend's solves of the recorded problems, in their order.
struct Replay {
  std::vector<double> ms;  // wall clock around Solve, the same measure for every backend
  std::vector<guidance::SolveStatus> statuses;
  std::vector<guidance::unicycle::Control> first_controls;
  std::vector<double> objectives;
  int iterations = 0;
  int failures = 0;
};

// Solves every recorded problem again with each of `solvers`: from its
// recorded start, or from a cold start when `cold`. The solvers take turns
// problem by problem, so that a change in the machine's speed during the
// replay (a shared virtual machine) is the same for all of them.
std::vector<Replay> ReplayRecorded(const std::vector<guidance::NmpcSolver*>& solvers,
                                   const guidance::NmpcParams& params,
                                   const std::vector<Recorded>& recorded, bool cold) {
  guidance::NmpcProblem problem(params);
  guidance::Iterate start;
  start.Resize(problem);
  guidance::SolveResult result;
  result.Resize(problem);
  std::vector<Replay> replays(solvers.size());
  for (const Recorded& r : recorded) {
    if (cold) guidance::ColdStart(problem, r.input.initial, &start);
    problem.SetInput(r.input, r.switch_step);
    for (size_t i = 0; i < solvers.size(); ++i) {
      Replay& replay = replays[i];
      const auto t0 = std::chrono::steady_clock::now();
      solvers[i]->Solve(problem, cold ? start : r.start, &result);
      replay.ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      replay.statuses.push_back(result.status);
      replay.first_controls.push_back(result.first_control);
      replay.objectives.push_back(result.objective);
      replay.iterations += result.iterations;
      replay.failures += guidance::IsUsable(result.status) ? 0 : 1;
    }
  }
  return replays;
}

nlohmann::json ReplayFigures(const Replay& r) {
  std::map<std::string, int> statuses;
  for (guidance::SolveStatus s : r.statuses) ++statuses[guidance::ToString(s)];
  return {
      {"median_ms", engine::Median(r.ms)},
      {"p95_ms", engine::Percentile(r.ms, 0.95)},
      {"p99_ms", engine::Percentile(r.ms, 0.99)},
      {"max_ms", engine::Percentile(r.ms, 1.0)},
      {"mean_iterations", r.ms.empty() ? 0.0 : double(r.iterations) / r.ms.size()},
      {"failures", r.failures},
      {"statuses", statuses},
  };
}

struct MpcBenchOptions {
  std::uint64_t seed = 1;
  guidance::IpoptSettings ipopt;
  bool cold = true;
  std::optional<engine::SolverKind> solver;  // default: engine::kDefaultSolver
  bool compare = false;
  std::string trace;  // a CSV of every solve of the closed loop, when set
};

// The closed loop's configuration: the seeded start jitter and the corridor.
engine::TrialConfig LoopConfig(const Corridor& corridor, std::uint64_t seed,
                               engine::SolverKind kind) {
  engine::TrialConfig config;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  config.human_start = {{1.0 + jitter(rng), jitter(rng)}, 0.0};
  config.uav_start << 3.0 + jitter(rng), jitter(rng), 0.0, 0.0, 0.0;
  config.exit = corridor.exit;
  config.max_time_s = 120.0;
  config.seed = seed;
  config.solver = kind;
  return config;
}

// What the closed loop's solves came to, in their order.
struct LoopSolves {
  std::vector<double> ms;
  std::vector<Recorded> recorded;
  int iterations = 0, failures = 0, switches = 0;
  std::map<std::string, int> statuses;
  std::string trace;  // one CSV line per solve (MpcBenchOptions::trace)
};

// Appends the step to the trace: what was solved and where it left the pair,
// every double in full, so that two builds' solve sequences can be compared.
void TraceStep(const engine::TrialStep& step, std::string* trace) {
  char line[512];
  const auto& u = step.uav;
  std::snprintf(line, sizeof line,
                "%.17g,%d,%s,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", step.t,
                step.leg, guidance::ToString(step.status), step.iterations, u[0], u[1], u[2], u[3],
                u[4], step.human.position.x(), step.human.position.y(), step.human.yaw);
  *trace += line;
}

// The observer that records every solve of the loop into *solves.
engine::StepObserver RecordSolves(LoopSolves* solves) {
  solves->trace =
      "t,leg,status,iterations,uav_x,uav_y,uav_yaw,uav_v,uav_omega,human_x,human_y,human_yaw\n";
  return
      [solves, last_leg = 0](const guidance::Guide& guide, const engine::TrialStep& step) mutable {
        if (step.status == guidance::SolveStatus::kInvalidInput) return;
        solves->ms.push_back(step.solve_ms);
        solves->iterations += step.iterations;
        solves->failures += guidance::IsUsable(step.status) ? 0 : 1;
        ++solves->statuses[guidance::ToString(step.status)];
        solves->switches += step.leg != last_leg ? 1 : 0;
        last_leg = step.leg;
        solves->recorded.push_back(
            {guide.problem().input(), guide.problem().switch_step(), guide.last_start()});
        TraceStep(step, &solves->trace);
      };
}

// --compare: both backends on the closed loop's problems, each from the
// start the loop's solver got, so that they differ in the solver alone.
void CompareBackends(const MpcBenchOptions& o, const guidance::NmpcParams& params,
                     const std::vector<Recorded>& recorded, nlohmann::json* out) {
  std::fprintf(stderr, "bench mpc: replaying %zu solves with structured and ipopt in turn\n",
               recorded.size());
  const auto structured_solver = MakeBenchSolver(engine::SolverKind::kStructured, o.ipopt);
  const auto ipopt_solver = MakeBenchSolver(engine::SolverKind::kIpopt, o.ipopt);
  const std::vector<Replay> both =
      ReplayRecorded({structured_solver.get(), ipopt_solver.get()}, params, recorded, false);
  const Replay& structured = both[0];
  const Replay& ipopt = both[1];
  double max_control_diff = 0.0, max_objective_rel_diff = 0.0;
  int compared = 0;       // steps at which both are usable
  int disagreements = 0;  // of those, steps beyond the test's 1e-3 control or 1e-4 cost
  for (size_t i = 0; i < recorded.size(); ++i) {
    if (!guidance::IsUsable(structured.statuses[i]) || !guidance::IsUsable(ipopt.statuses[i])) {
      continue;
    }
    ++compared;
    // The cost relative to Ipopt's objective (which is positive in practice).
    const double f = ipopt.objectives[i];
    const double cost_diff = std::abs(structured.objectives[i] - f) / std::max(std::abs(f), 1e-12);
    const double control_diff =
        (structured.first_controls[i] - ipopt.first_controls[i]).lpNorm<Eigen::Infinity>();
    max_control_diff = std::max(max_control_diff, control_diff);
    max_objective_rel_diff = std::max(max_objective_rel_diff, cost_diff);
    if (control_diff > 1e-3 || cost_diff > 1e-4) {
      ++disagreements;
      std::fprintf(stderr,
                   "bench mpc: solve %zu (%s start) disagrees: cost %.6g vs ipopt %.6g, first "
                   "control differs by %.3g\n",
                   i, recorded[i].start.has_duals ? "warm" : "cold", structured.objectives[i], f,
                   control_diff);
    }
  }
  const double structured_median = engine::Median(structured.ms);
  (*out)["structured"] = ReplayFigures(structured);
  (*out)["ipopt"] = ReplayFigures(ipopt);
  (*out)["speedup"] = structured_median > 0.0
                          ? nlohmann::json(engine::Median(ipopt.ms) / structured_median)
                          : nlohmann::json();
  (*out)["compared"] = compared;
  (*out)["max_control_diff"] = max_control_diff;
  (*out)["max_objective_rel_diff"] = max_objective_rel_diff;
  (*out)["disagreements"] = disagreements;
}

void RunMpcBench(const MpcBenchOptions& o) {
  // --compare replays the structured backend's own closed loop.
  if (o.compare && o.solver && *o.solver != engine::SolverKind::kStructured) {
    throw std::invalid_argument(
        "--compare runs the closed loop with the structured solver (got "
        "--solver " +
        std::string(engine::ToString(*o.solver)) + ")");
  }
  if (!o.trace.empty()) engine::EnsureWritableDirectory(fs::absolute(o.trace).parent_path());
  const engine::SolverKind kind =
      o.compare ? engine::SolverKind::kStructured : o.solver.value_or(engine::kDefaultSolver);
  const Corridor corridor = BentCorridor();
  const engine::EllipseWorld world(corridor.ellipses);
  const engine::TrialConfig config = LoopConfig(corridor, o.seed, kind);
  std::fprintf(stderr, "bench mpc: seed %llu, bent corridor of %zu ellipses, solver %s\n",
               static_cast<unsigned long long>(o.seed), corridor.ellipses.size(),
               engine::ToString(kind));
  LoopSolves loop;
  // No fallback solver: the failures counted are the backend's own.
  const engine::TrialResult trial = engine::RunTrial(
      world, corridor.route, config, MakeBenchSolver(kind, o.ipopt), RecordSolves(&loop));
  if (!o.trace.empty()) engine::WriteFileAtomically(o.trace, loop.trace);

  // The same problems from a cold start.
  Replay cold;
  if (o.cold && !o.compare) {
    const auto solver = MakeBenchSolver(kind, o.ipopt);
    cold = ReplayRecorded({solver.get()}, config.nmpc, loop.recorded, /*cold=*/true)[0];
  }

  nlohmann::json out = {
      {"bench", "mpc"},
      {"solver", engine::ToString(kind)},
      {"seed", o.seed},
      {"solves", loop.ms.size()},
      {"median_ms", engine::Median(loop.ms)},
      {"p95_ms", engine::Percentile(loop.ms, 0.95)},
      {"p99_ms", engine::Percentile(loop.ms, 0.99)},
      {"max_ms", engine::Percentile(loop.ms, 1.0)},
      {"mean_iterations", loop.ms.empty() ? 0.0 : double(loop.iterations) / loop.ms.size()},
      {"failures", loop.failures},
      {"statuses", loop.statuses},
      {"fallbacks", trial.guide.fallbacks},
      {"cold_retries", trial.guide.cold_retries},
      {"ellipse_switches", loop.switches},
      {"reached", trial.reached},
      {"tmt_s", trial.tmt_s},
      {"attention_rate", trial.attention_rate},
      {"collisions", trial.collisions},
      {"cold_median_ms", engine::Median(cold.ms)},
      {"cold_p99_ms", engine::Percentile(cold.ms, 0.99)},
      {"cold_failures", cold.failures},
  };
  if (o.compare) CompareBackends(o, config.nmpc, loop.recorded, &out);
  std::cout << out.dump() << std::endl;
}

}  // namespace

void AddMpcBench(CLI::App* bench) {
  CLI::App* mpc = bench->add_subcommand(
      "mpc", "Receding-horizon NMPC solves along a bent corridor, warm and cold");
  static MpcBenchOptions options;
  guidance::IpoptSettings& settings = options.ipopt;
  AddSeedOption(mpc, &options.seed, "Seed of the start jitter")->capture_default_str();
  AddSolverOption(mpc, &options.solver,
                  std::string("NMPC backend of the closed loop, ipopt or structured (default: ") +
                      engine::ToString(engine::kDefaultSolver) + ")");
  mpc->add_flag("--compare", options.compare,
                "Run the loop with the structured solver, then replay its solves with both "
                "backends from the same starts");
  mpc->add_option("--tol", settings.tol, "Ipopt tol")->capture_default_str();
  mpc->add_option("--acceptable-tol", settings.acceptable_tol, "Ipopt acceptable_tol")
      ->capture_default_str();
  mpc->add_option("--mu-init", settings.warm_mu_init, "Ipopt mu_init of a warm start")
      ->capture_default_str();
  mpc->add_option("--bound-push", settings.warm_bound_push, "Ipopt warm_start_*_push")
      ->capture_default_str();
  mpc->add_option("--max-iter", settings.max_iter, "Ipopt max_iter, cold")->capture_default_str();
  mpc->add_option("--warm-max-iter", settings.warm_max_iter, "Ipopt max_iter, warm")
      ->capture_default_str();
  mpc->add_option("--acceptable-iter", settings.acceptable_iter, "Ipopt acceptable_iter")
      ->capture_default_str();
  static std::vector<std::string> ipopt_options;
  mpc->add_option("--ipopt-option", ipopt_options, "Further Ipopt option NAME=VALUE (repeatable)");
  mpc->add_flag("!--no-cold", options.cold, "Skip the cold-start replay (--compare skips it too)");
  mpc->add_option("--trace", options.trace,
                  "Write every solve of the closed loop (time, leg, status, iterations, the UAV's "
                  "and the person's state after it) to this CSV");
  mpc->callback([] {
    for (const std::string& kv : ipopt_options) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw std::invalid_argument("--ipopt-option needs NAME=VALUE (got '" +
                                    engine::Printable(kv) + "')");
      }
      options.ipopt.options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    RunMpcBench(options);
  });
}

}  // namespace evacsim::app
