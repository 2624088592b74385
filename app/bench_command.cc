// evacsim bench mpc: a fixed, seeded receding-horizon run along a bent
// corridor of ellipses, timing every warm-started solve, then the same
// problems solved cold, or (--compare) solved again by both backends from
// the same starts.
#include <algorithm>
#include <chrono>
#include <cstdio>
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

#include "app/commands.h"
#include "app/solver_option.h"
#include "engine/batch/sweep.h"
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
};

void RunMpcBench(const MpcBenchOptions& o) {
  // --compare replays the structured backend's own closed loop.
  if (o.compare && o.solver && *o.solver != engine::SolverKind::kStructured) {
    throw std::invalid_argument(
        "--compare runs the closed loop with the structured solver (got "
        "--solver " +
        std::string(engine::ToString(*o.solver)) + ")");
  }
  const engine::SolverKind kind =
      o.compare ? engine::SolverKind::kStructured : o.solver.value_or(engine::kDefaultSolver);
  const std::uint64_t seed = o.seed;
  const Corridor corridor = BentCorridor();
  engine::EllipseWorld world(corridor.ellipses);
  engine::TrialConfig config;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  config.human_start = {{1.0 + jitter(rng), jitter(rng)}, 0.0};
  config.uav_start << 3.0 + jitter(rng), jitter(rng), 0.0, 0.0, 0.0;
  config.exit = corridor.exit;
  config.max_time_s = 120.0;
  config.seed = seed;
  config.solver = kind;

  std::vector<double> warm_ms;
  std::vector<Recorded> recorded;
  int iterations = 0, failures = 0, switches = 0, last_leg = 0;
  std::map<std::string, int> statuses;
  auto observe = [&](const guidance::Guide& guide, const engine::TrialStep& step) {
    if (step.status == guidance::SolveStatus::kInvalidInput) return;
    warm_ms.push_back(step.solve_ms);
    iterations += step.iterations;
    failures += guidance::IsUsable(step.status) ? 0 : 1;
    ++statuses[guidance::ToString(step.status)];
    switches += step.leg != last_leg ? 1 : 0;
    last_leg = step.leg;
    recorded.push_back(
        {guide.problem().input(), guide.problem().switch_step(), guide.last_start()});
  };
  std::fprintf(stderr, "bench mpc: seed %llu, bent corridor of %zu ellipses, solver %s\n",
               static_cast<unsigned long long>(seed), corridor.ellipses.size(),
               engine::ToString(kind));
  // No fallback solver: the failures counted are the backend's own.
  const engine::TrialResult trial =
      engine::RunTrial(world, corridor.route, config, MakeBenchSolver(kind, o.ipopt), observe);

  // The same problems from a cold start.
  std::vector<double> cold_ms;
  int cold_failures = 0;
  if (o.cold && !o.compare) {
    const auto solver = MakeBenchSolver(kind, o.ipopt);
    const Replay cold = ReplayRecorded({solver.get()}, config.nmpc, recorded, /*cold=*/true)[0];
    cold_ms = cold.ms;
    cold_failures = cold.failures;
  }

  nlohmann::json out = {
      {"bench", "mpc"},
      {"solver", engine::ToString(kind)},
      {"seed", seed},
      {"solves", warm_ms.size()},
      {"median_ms", engine::Median(warm_ms)},
      {"p95_ms", engine::Percentile(warm_ms, 0.95)},
      {"p99_ms", engine::Percentile(warm_ms, 0.99)},
      {"max_ms", engine::Percentile(warm_ms, 1.0)},
      {"mean_iterations", warm_ms.empty() ? 0.0 : double(iterations) / warm_ms.size()},
      {"failures", failures},
      {"statuses", statuses},
      {"fallbacks", trial.guide.fallbacks},
      {"cold_retries", trial.guide.cold_retries},
      {"ellipse_switches", switches},
      {"reached", trial.reached},
      {"tmt_s", trial.tmt_s},
      {"attention_rate", trial.attention_rate},
      {"collisions", trial.collisions},
      {"cold_median_ms", engine::Median(cold_ms)},
      {"cold_p99_ms", engine::Percentile(cold_ms, 0.99)},
      {"cold_failures", cold_failures},
  };

  if (o.compare) {
    // Both backends on the closed loop's problems, each from the start the
    // loop's solver got, so that they differ in the solver alone.
    std::fprintf(stderr, "bench mpc: replaying %zu solves with structured and ipopt in turn\n",
                 recorded.size());
    const auto structured_solver = MakeBenchSolver(engine::SolverKind::kStructured, o.ipopt);
    const auto ipopt_solver = MakeBenchSolver(engine::SolverKind::kIpopt, o.ipopt);
    const std::vector<Replay> both =
        ReplayRecorded({structured_solver.get(), ipopt_solver.get()}, config.nmpc, recorded, false);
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
      const double cost_diff =
          std::abs(structured.objectives[i] - f) / std::max(std::abs(f), 1e-12);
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
    out["structured"] = ReplayFigures(structured);
    out["ipopt"] = ReplayFigures(ipopt);
    out["speedup"] = structured_median > 0.0
                         ? nlohmann::json(engine::Median(ipopt.ms) / structured_median)
                         : nlohmann::json();
    out["compared"] = compared;
    out["max_control_diff"] = max_control_diff;
    out["max_objective_rel_diff"] = max_objective_rel_diff;
    out["disagreements"] = disagreements;
  }
  std::cout << out.dump() << std::endl;
}

struct MapTiming {
  double build_s;
  std::vector<double> query_ms;
  nlohmann::ordered_json facts;
};

// Builds the offline map `repeats` times (median), then times route queries
// between random free points of one free component.
MapTiming TimeMap(const guidance::OccupancyGrid& grid, int repeats, int queries,
                  std::uint64_t seed) {
  std::vector<double> build_s;
  std::unique_ptr<guidance::OfflineMap> map;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    map = std::make_unique<guidance::OfflineMap>(grid, guidance::OfflineMapParams{});
    build_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::vector<Eigen::Vector2d> covered;  // free cells inside an ellipse of the largest component
  std::vector<int> size(map->components(), 0);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (map->OwnerOf(x, y) >= 0) ++size[map->ComponentOf(map->OwnerOf(x, y))];
    }
  }
  const int main = int(std::max_element(size.begin(), size.end()) - size.begin());
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const int o = map->OwnerOf(x, y);
      if (o >= 0 && map->ComponentOf(o) == main) covered.push_back(grid.CellCenter(x, y));
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, covered.size() - 1);
  MapTiming t;
  int failed = 0;
  for (int i = 0; i < queries; ++i) {
    const Eigen::Vector2d a = covered[pick(rng)], b = covered[pick(rng)];
    const auto t0 = std::chrono::steady_clock::now();
    const guidance::RouteQuery q = map->Query(a, b);
    t.query_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    failed += q.status == guidance::RouteStatus::kOk ? 0 : 1;
  }
  t.build_s = engine::Median(build_s);
  t.facts = {{"ellipses", map->ellipses().size()},
             {"nodes", map->nodes().size()},
             {"edges", map->edges().size()},
             {"coverage", map->coverage()},
             {"components", map->components()},
             {"turns", map->turns().size()},
             {"query_p99_ms", engine::Percentile(t.query_ms, 0.99)},
             {"failed_queries", failed}};
  return t;
}

void RunMapBench(const std::string& depot, int repeats, int queries, std::uint64_t seed) {
  std::fprintf(stderr, "bench map: depot %s, maze seed %llu, %d builds and %d queries each\n",
               depot.c_str(), static_cast<unsigned long long>(seed), repeats, queries);
  const MapTiming d = TimeMap(engine::LoadMapServerMap(depot), repeats, queries, seed);
  const MapTiming m = TimeMap(engine::GenerateMaze(seed), repeats, queries, seed);
  std::vector<double> all = d.query_ms;
  all.insert(all.end(), m.query_ms.begin(), m.query_ms.end());
  const nlohmann::ordered_json out = {
      {"bench", "map"},
      {"depot_s", d.build_s},
      {"maze_s", m.build_s},
      {"route_query_ms", engine::Median(all)},
      {"route_query_p99_ms", engine::Percentile(all, 0.99)},
      {"depot", d.facts},
      {"maze", m.facts},
  };
  std::cout << out.dump() << std::endl;
}

}  // namespace

// A small Table I sweep: trials per minute on `jobs` workers, and the full
// sweep (3 scenes x 3 methods x 40 starts) that rate implies.
void RunTrialsBench(const std::vector<std::string>& files, int starts, int jobs,
                    double min_distance, const std::optional<engine::SolverKind>& solver) {
  std::vector<engine::Scene> scenes;
  std::vector<engine::WorldModel> models(files.size());
  std::set<std::string> solvers;
  for (size_t i = 0; i < files.size(); ++i) {
    scenes.push_back(engine::LoadScene(files[i], &models[i]));  // the worlds, built once
    if (solver) scenes.back().guidance.solver = *solver;
    solvers.insert(engine::ToString(scenes.back().guidance.solver));
  }
  engine::SweepOptions options;
  options.sampling.count = starts;
  options.sampling.min_exit_distance_m = min_distance;
  options.jobs = jobs;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<engine::TrialRow> rows =
      engine::RunSweep(scenes, options, {}, std::move(models));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double simulated = 0.0;
  int reached = 0, solver_fallbacks = 0;
  for (const engine::TrialRow& r : rows) {
    simulated += r.summary.tmt_s;
    reached += r.summary.reached ? 1 : 0;
    solver_fallbacks += r.summary.solver_fallbacks;
  }
  const double per_minute = 60.0 * double(rows.size()) / wall;
  std::printf(
      "%zu trials (%d reached) on %d jobs in %.1f s: %.1f trials per minute, %.1f "
      "simulated seconds per second\n",
      rows.size(), reached, jobs, wall, per_minute, simulated / wall);
  nlohmann::ordered_json j;
  j["trials"] = rows.size();
  j["reached"] = reached;
  // The scenes' solver; "mixed" when they name different ones.
  j["solver"] = solvers.size() == 1 ? *solvers.begin() : "mixed";
  j["solver_fallbacks"] = solver_fallbacks;
  j["jobs"] = jobs;
  j["wall_s"] = wall;
  j["trials_per_minute"] = per_minute;
  j["simulated_s_per_wall_s"] = simulated / wall;
  j["full_sweep_min"] = 3 * 3 * 40 / per_minute;
  std::printf("%s\n", j.dump().c_str());
}

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks; the last stdout line is JSON");
  bench->require_subcommand(0, 1);
  bench->callback([bench] {
    if (bench->get_subcommands().empty()) {
      throw CLI::ValidationError("bench needs a benchmark: mpc, map or trials");
    }
  });
  CLI::App* mpc = bench->add_subcommand(
      "mpc", "Receding-horizon NMPC solves along a bent corridor, warm and cold");
  static MpcBenchOptions options;
  guidance::IpoptSettings& settings = options.ipopt;
  mpc->add_option("--seed", options.seed, "Seed of the start jitter")->capture_default_str();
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

  CLI::App* map =
      bench->add_subcommand("map", "Offline-map build of depot and a 54 m maze, and route queries");
  static std::string depot = "../shared/data/maps/depot.yaml";
  static int repeats = 5, queries = 1000;
  static std::uint64_t map_seed = 1;
  map->add_option("--depot", depot, "depot map YAML")->capture_default_str();
  map->add_option("--repeats", repeats, "Builds per map (median)")->capture_default_str();
  map->add_option("--queries", queries, "Route queries per map")->capture_default_str();
  map->add_option("--seed", map_seed, "Seed of the maze and the query points")
      ->capture_default_str();
  map->callback([] { RunMapBench(depot, repeats, queries, map_seed); });

  CLI::App* trials = bench->add_subcommand(
      "trials", "Throughput of evacsim trials: a small seeded sweep of every method");
  static std::vector<std::string> trial_scenes = {"scenes/simple.yaml", "scenes/maze.yaml",
                                                  "scenes/forest.yaml"};
  static int trial_starts = 4, trial_jobs = 2;
  static double trial_min_distance = engine::StartSampling{}.min_exit_distance_m;
  static std::optional<engine::SolverKind> trial_solver;
  trials->add_option("scenes", trial_scenes, "Scene files")->capture_default_str();
  trials->add_option("--starts", trial_starts, "Starts per scene")->capture_default_str();
  trials->add_option("--jobs", trial_jobs, "Worker processes")->capture_default_str();
  trials->add_option("--min-distance", trial_min_distance, "Least start distance to the exit (m)")
      ->capture_default_str();
  AddSolverOption(trials, &trial_solver,
                  "NMPC backend, ipopt or structured (default: each scene's guidance.solver)");
  trials->callback([] {
    RunTrialsBench(trial_scenes, trial_starts, trial_jobs, trial_min_distance, trial_solver);
  });
  mpc->callback([] {
    for (const std::string& kv : ipopt_options) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw std::invalid_argument("--ipopt-option needs NAME=VALUE (got '" + kv + "')");
      }
      options.ipopt.options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    RunMpcBench(options);
  });
}

}  // namespace evacsim::app
