#include "engine/batch/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "engine/common/statistics.h"
#include "engine/common/worker_pool.h"
#include "engine/scene/trial_builder.h"

namespace evacsim::engine {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void Check(const char* name, double v, bool ok) {
  if (!std::isfinite(v) || !ok) {
    std::ostringstream text;
    text << name << " is invalid (got " << v << ")";
    throw std::invalid_argument(text.str());
  }
}

}  // namespace

void StartSampling::Validate() const {
  Check("starts", count, count >= 1);
  Check("start gap", gap_m, gap_m > 0.0);
  Check("min exit distance", min_exit_distance_m, min_exit_distance_m >= 0.0);
}

void SweepOptions::Validate() const {
  sampling.Validate();
  if (methods.empty()) throw std::invalid_argument("no method to run");
  Check("jobs", jobs, jobs >= 1);
  Check("shards", shards, shards >= 1);
  if (shard < 0 || shard >= shards) {
    throw std::invalid_argument("shard must be in 0.." + std::to_string(shards - 1) + " (got " +
                                std::to_string(shard) + ")");
  }
}

std::uint64_t TrialSeed(const Scene& scene, int index) {
  return SplitMix64(scene.sim.seed * 0x100000001b3ULL + std::uint64_t(index)) >> 1;
}

Scene TrialScene(const Scene& scene, const StartPose& start, GuidanceMethod method,
                 std::uint64_t seed) {
  Scene s = scene;
  s.human_start = start.human;
  s.uav_start = start.uav;
  s.guidance.method = method;
  s.sim.seed = seed;
  s.lines = {};  // the poses are not from the file any more
  return s;
}

StartPose SampleStart(const Scene& scene, const WorldModel& model, const StartSampling& sampling,
                      int index) {
  sampling.Validate();
  const guidance::OccupancyGrid& grid = *model.grid;
  std::vector<int> cells;  // free for both, far enough from the exit
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const Eigen::Vector2d c = grid.CellCenter(x, y);
      if (grid.Free(x, y) && !model.world->UavCollides(c) &&
          (c - scene.goal).norm() >= sampling.min_exit_distance_m) {
        cells.push_back(y * grid.width + x);
      }
    }
  }
  const std::string where = scene.file + ": start " + std::to_string(index) + ": ";
  if (cells.empty()) {
    throw SceneError(where + "no free cell is " + std::to_string(sampling.min_exit_distance_m) +
                     " m or more from the exit");
  }
  std::mt19937_64 rng(SplitMix64(scene.sim.seed ^ SplitMix64(std::uint64_t(index) + 1)));
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const int cell = cells[pick(rng)];
    const Eigen::Vector2d corner =
        grid.origin + grid.resolution * Eigen::Vector2d(cell % grid.width, cell / grid.width);
    const Eigen::Vector2d human = corner + grid.resolution * Eigen::Vector2d(unit(rng), unit(rng));
    const double angle = 2.0 * M_PI * unit(rng) - M_PI;
    const Eigen::Vector2d uav =
        human + sampling.gap_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    if ((human - scene.goal).norm() < sampling.min_exit_distance_m ||
        model.world->UavCollides(human) || model.world->UavCollides(uav) ||
        !model.world->LineOfSight(human, uav)) {
      continue;
    }
    StartPose pose{{human, angle}, {uav, angle}};
    try {  // both ends routed to the exit
      MakeTrialSetup(TrialScene(scene, pose, scene.guidance.method, 0), model);
    } catch (const SceneError&) {
      continue;
    }
    return pose;
  }
  throw SceneError(where + "no start with the exit in reach found in 10000 draws");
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
    row.summary = Summarize(setup, RunSetupTrial(setup));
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

namespace {

// The shortest text that reads back to the same double.
std::string Number(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}
std::string Optional(const std::optional<double>& v) {
  return v ? Number(*v) : std::string();
}

constexpr const char* kColumns[] = {
    "trial",      "scene",           "method",          "start",         "seed",
    "human_x",    "human_y",         "human_yaw",       "uav_x",         "uav_y",
    "uav_yaw",    "exit_distance_m", "reached",         "tmt_s",         "attention_rate",
    "collisions", "geodesic_m",      "tmt_ratio",       "mpc_median_ms", "mpc_p95_ms",
    "steps",      "solves",          "fallbacks",       "brakes",        "regrown",
    "stalled",    "solver",          "solver_fallbacks"};
constexpr int kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

}  // namespace

std::string ResultsCsv(const std::vector<TrialRow>& rows) {
  std::string out;
  for (int c = 0; c < kColumnCount; ++c) out += std::string(c ? "," : "") + kColumns[c];
  out += "\n";
  for (const TrialRow& r : rows) {
    const TrialSummary& s = r.summary;
    const std::string fields[] = {std::to_string(r.trial),
                                  r.scene,
                                  ToString(r.method),
                                  std::to_string(r.start),
                                  std::to_string(r.seed),
                                  Number(r.pose.human.position.x()),
                                  Number(r.pose.human.position.y()),
                                  Number(r.pose.human.yaw),
                                  Number(r.pose.uav.position.x()),
                                  Number(r.pose.uav.position.y()),
                                  Number(r.pose.uav.yaw),
                                  Number(r.exit_distance_m),
                                  s.reached ? "1" : "0",
                                  Number(s.tmt_s),
                                  Optional(s.attention_rate),
                                  std::to_string(s.collisions),
                                  std::isfinite(s.geodesic_m) ? Number(s.geodesic_m) : "",
                                  Optional(s.tmt_ratio),
                                  Number(s.mpc_median_ms),
                                  Number(s.mpc_p95_ms),
                                  std::to_string(s.steps),
                                  std::to_string(s.solves),
                                  std::to_string(s.fallbacks),
                                  std::to_string(s.brakes),
                                  std::to_string(s.regrown),
                                  s.stalled ? "1" : "0",
                                  ToString(r.solver),
                                  std::to_string(s.solver_fallbacks)};
    for (int c = 0; c < kColumnCount; ++c) {
      if (fields[c].find_first_of(",\"\n") != std::string::npos) {
        throw std::invalid_argument("results.csv: scene name '" + r.scene +
                                    "' has a comma, quote or newline");
      }
      out += (c ? "," : "") + fields[c];
    }
    out += "\n";
  }
  return out;
}

std::vector<TrialRow> ParseResultsCsv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  const auto fail = [&](const std::string& problem) {
    return std::runtime_error(file + ":" + std::to_string(line_no) + ": " + problem);
  };
  std::string header;
  for (int c = 0; c < kColumnCount; ++c) header += std::string(c ? "," : "") + kColumns[c];
  if (!std::getline(in, line) || (++line_no, line != header)) {
    line_no = 1;
    throw fail("not a results.csv (the header differs)");
  }
  std::vector<TrialRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    if (int(f.size()) != kColumnCount) {
      throw fail("expected " + std::to_string(kColumnCount) + " fields, got " +
                 std::to_string(f.size()));
    }
    int column = 0;
    const auto number = [&](const std::string& cell) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || end != cell.data() + cell.size()) {
        throw fail("column " + std::string(kColumns[column - 1]) + ": not a number ('" + cell +
                   "')");
      }
      return v;
    };
    const auto integer = [&](const std::string& cell) {
      long long v = 0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || end != cell.data() + cell.size()) {
        throw fail("column " + std::string(kColumns[column - 1]) + ": not an integer ('" + cell +
                   "')");
      }
      return v;
    };
    const auto next = [&]() -> const std::string& { return f[column++]; };
    const auto optional = [&]() -> std::optional<double> {
      const std::string& cell = next();
      if (cell.empty()) return std::nullopt;
      --column;
      return number(next());
    };
    TrialRow r;
    r.trial = int(integer(next()));
    r.scene = next();
    if (!ParseGuidanceMethod(next(), &r.method)) throw fail("unknown method '" + f[2] + "'");
    r.start = int(integer(next()));
    {
      const std::string& cell = next();
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), r.seed);
      if (ec != std::errc() || end != cell.data() + cell.size()) throw fail("bad seed");
    }
    r.pose.human.position.x() = number(next());
    r.pose.human.position.y() = number(next());
    r.pose.human.yaw = number(next());
    r.pose.uav.position.x() = number(next());
    r.pose.uav.position.y() = number(next());
    r.pose.uav.yaw = number(next());
    r.exit_distance_m = number(next());
    TrialSummary& s = r.summary;
    s.reached = integer(next()) != 0;
    s.tmt_s = number(next());
    s.attention_rate = optional();
    s.collisions = int(integer(next()));
    const std::optional<double> geodesic = optional();
    s.geodesic_m = geodesic ? *geodesic : std::numeric_limits<double>::infinity();
    s.tmt_ratio = optional();
    s.mpc_median_ms = number(next());
    s.mpc_p95_ms = number(next());
    s.steps = int(integer(next()));
    s.solves = int(integer(next()));
    s.fallbacks = int(integer(next()));
    s.brakes = int(integer(next()));
    s.regrown = int(integer(next()));
    s.stalled = integer(next()) != 0;
    if (!ParseSolverKind(next(), &r.solver)) throw fail("unknown solver '" + f[column - 1] + "'");
    s.solver_fallbacks = int(integer(next()));
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {

double Mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / double(v.size());
}

// The rows of each (scene, method), scenes and methods in their first order.
std::vector<std::pair<std::pair<std::string, GuidanceMethod>, std::vector<const TrialRow*>>> Groups(
    const std::vector<TrialRow>& rows) {
  std::vector<std::pair<std::pair<std::string, GuidanceMethod>, std::vector<const TrialRow*>>> g;
  for (const TrialRow& r : rows) {
    auto it = std::find_if(g.begin(), g.end(), [&](const auto& e) {
      return e.first.first == r.scene && e.first.second == r.method;
    });
    if (it == g.end()) it = g.insert(g.end(), {{r.scene, r.method}, {}});
    it->second.push_back(&r);
  }
  return g;
}

struct GroupStats {
  int trials = 0, reached = 0, stalled = 0, collisions = 0, fallbacks = 0, solver_fallbacks = 0;
  std::vector<double> attention, tmt, ratio, distance;
};

GroupStats Stats(const std::vector<const TrialRow*>& rows) {
  GroupStats g;
  for (const TrialRow* r : rows) {
    ++g.trials;
    g.distance.push_back(r->exit_distance_m);
    g.collisions += r->summary.collisions;
    g.fallbacks += r->summary.fallbacks;
    g.solver_fallbacks += r->summary.solver_fallbacks;
    g.stalled += r->summary.stalled ? 1 : 0;
    if (r->summary.attention_rate) g.attention.push_back(*r->summary.attention_rate);
    if (!r->summary.reached) continue;
    ++g.reached;
    g.tmt.push_back(r->summary.tmt_s);
    if (r->summary.tmt_ratio) g.ratio.push_back(*r->summary.tmt_ratio);
  }
  return g;
}

nlohmann::ordered_json MeanMedian(const std::vector<double>& v) {
  if (v.empty()) return {{"mean", nullptr}, {"median", nullptr}};
  return {{"mean", Mean(v)}, {"median", Median(v)}};
}

// The paper's Table I: mean and median attention (%), mean and median TMT (s).
struct PaperRow {
  const char* scene;
  GuidanceMethod method;
  double attention_mean, attention_median, tmt_mean, tmt_median;  // NaN: not given
};
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
const PaperRow kPaper[] = {
    {"simple", GuidanceMethod::kHandoff, kNone, kNone, 204.6, 203.7},
    {"simple", GuidanceMethod::kNoContext, 86.7, 90.3, 181.5, 123.5},
    {"simple", GuidanceMethod::kContext, 87.4, 90.3, 140.4, 116.3},
    {"maze", GuidanceMethod::kHandoff, kNone, kNone, 195.3, 194.7},
    {"maze", GuidanceMethod::kNoContext, 88.1, 87.6, 209.3, 128.5},
    {"maze", GuidanceMethod::kContext, 87.3, 92.5, 189.3, 120.6},
    {"forest", GuidanceMethod::kHandoff, kNone, kNone, 274.3, 273.6},
    {"forest", GuidanceMethod::kNoContext, 84.5, 88.6, 570.6, 479.6},
    {"forest", GuidanceMethod::kContext, 87.9, 91.1, 542.2, 518.0},
};

const PaperRow* Paper(const std::string& scene, GuidanceMethod method) {
  const std::string stem = std::filesystem::path(scene).stem().string();
  for (const PaperRow& p : kPaper) {
    if (stem == p.scene && method == p.method) return &p;
  }
  return nullptr;
}

}  // namespace

nlohmann::ordered_json SweepSummary(const std::vector<TrialRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    nlohmann::ordered_json j;
    j["scene"] = key.first;
    j["method"] = ToString(key.second);
    // A scene's trials share its guidance.solver (run and trials set it
    // per scene).
    j["solver"] = ToString(group.front()->solver);
    j["trials"] = g.trials;
    j["success_rate"] = double(g.reached) / g.trials;
    j["stalled"] = g.stalled;
    j["attention_rate"] = MeanMedian(g.attention);
    j["tmt_s"] = MeanMedian(g.tmt);
    j["tmt_ratio"] = MeanMedian(g.ratio);
    j["collisions"] = g.collisions;
    j["fallbacks"] = g.fallbacks;
    j["solver_fallbacks"] = g.solver_fallbacks;
    j["mean_exit_distance_m"] = Mean(g.distance);
    out.push_back(std::move(j));
  }
  return out;
}

std::string SweepTable(const std::vector<TrialRow>& rows) {
  const auto cell = [](double v, int decimals) {
    if (std::isnan(v)) return std::string("-");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return std::string(buf);
  };
  const auto ours_paper = [&](double ours, double paper, int decimals) {
    return cell(ours, decimals) + " (" + cell(paper, decimals) + ")";
  };
  std::ostringstream t;
  t << "| Scene | Method | Trials | Success | Mean attention % | Median attention % | "
       "Mean TMT s | Median TMT s | Median tmt_ratio | Mean start distance m |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    const PaperRow* p = Paper(key.first, key.second);
    const auto pv = [&](double PaperRow::*field) { return p ? p->*field : kNone; };
    const auto pct = [&](const std::vector<double>& v, bool median) {
      return v.empty() ? kNone : 100.0 * (median ? Median(v) : Mean(v));
    };
    const auto val = [&](const std::vector<double>& v, bool median) {
      return v.empty() ? kNone : (median ? Median(v) : Mean(v));
    };
    t << "| " << std::filesystem::path(key.first).stem().string() << " | " << ToString(key.second)
      << " | " << g.trials << " | " << g.reached << "/" << g.trials << " | "
      << ours_paper(pct(g.attention, false), pv(&PaperRow::attention_mean), 1) << " | "
      << ours_paper(pct(g.attention, true), pv(&PaperRow::attention_median), 1) << " | "
      << ours_paper(val(g.tmt, false), pv(&PaperRow::tmt_mean), 1) << " | "
      << ours_paper(val(g.tmt, true), pv(&PaperRow::tmt_median), 1) << " | "
      << cell(val(g.ratio, true), 2) << " | " << cell(Mean(g.distance), 1) << " |\n";
  }
  t << "\nOurs, with the paper's Table I in brackets (- where it gives none). TMT and tmt_ratio "
       "are over the trials that reached the exit; tmt_ratio is TMT over the time to walk the "
       "grid geodesic at the person's speed. The paper's starts average 45.5 m from the exit.\n";
  return t.str();
}

}  // namespace evacsim::engine
