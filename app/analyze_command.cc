// evacsim analyze: groups of runs (run folders, folders of them, or outside
// trajectory logs)
// compared by their Fréchet distances and peak human speeds (the paper's
// Sec. IV-D): report.md, stats.json and a box plot per metric.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "engine/analysis/group_analysis.h"
#include "engine/common/atomic_file.h"
#include "engine/pictures/box_plot.h"

namespace evacsim::app {
namespace {

struct AnalyzeOptions {
  std::vector<std::string> groups;  // NAME=PATH, repeated
  std::string out = "out/analysis";
  engine::PathMetricsParams params;
};

// A folder of run folders (a sweep's runs/METHOD) is its runs, in name
// order; any other path is one run.
std::vector<std::filesystem::path> RunsAt(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(path) || fs::exists(path / "trajectory.csv")) return {path};
  std::vector<fs::path> runs;
  for (const fs::directory_entry& e : fs::directory_iterator(path)) {
    const bool hidden = e.path().filename().string().front() == '.';  // being built
    if (!hidden && e.is_directory() && fs::exists(e.path() / "trajectory.csv")) {
      runs.push_back(e.path());
    }
  }
  std::sort(runs.begin(), runs.end());
  return runs.empty() ? std::vector<fs::path>{path} : runs;
}

// NAME=PATH in order, the paths of one NAME forming one group.
std::vector<engine::RunGroup> ParseGroups(const std::vector<std::string>& specs) {
  std::vector<engine::RunGroup> groups;
  for (const std::string& spec : specs) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      throw std::invalid_argument("--group " + spec + ": expected NAME=PATH");
    }
    const std::string name = spec.substr(0, eq);
    auto it = groups.begin();
    while (it != groups.end() && it->name != name) ++it;
    if (it == groups.end()) it = groups.insert(groups.end(), {name, {}});
    for (std::filesystem::path& run : RunsAt(spec.substr(eq + 1))) it->paths.push_back(run);
  }
  return groups;
}

void Write(const std::string& out, const engine::GroupAnalysis& a,
           const nlohmann::ordered_json& stats) {
  const std::filesystem::path dir(out);
  engine::EnsureWritableDirectory(dir);
  std::vector<std::string> names;
  for (const engine::RunGroup& g : a.groups) names.push_back(g.name);
  for (const engine::MetricAnalysis* m : {&a.frechet, &a.max_speed}) {
    const bool frechet = m == &a.frechet;
    engine::WriteFileAtomically(
        dir / (m->name + ".png"),
        engine::BoxPlotPng(frechet ? "Frechet distance, human to robot" : "Peak human speed",
                           frechet ? "m" : "m/s", names, m->values));
  }
  engine::WriteFileAtomically(dir / "stats.json", stats.dump(2) + "\n");
  engine::WriteFileAtomically(dir / "report.md", engine::ReportMarkdown(a));
}

}  // namespace

void AddAnalyzeCommand(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Fréchet distance and peak speed of groups of runs, with ANOVA and Tukey HSD");
  cmd->add_option("--group", o->groups,
                  "NAME=PATH: a run folder or a trajectory log (t, human_x, human_y, robot_x, "
                  "robot_y); repeat it, the same NAME forming one group")
      ->required();
  cmd->add_option("--out", o->out, "Output folder for report.md, stats.json and the box plots")
      ->capture_default_str();
  cmd->add_option("--window", o->params.window_s, "Moving average window, s")
      ->capture_default_str();
  cmd->add_option("--step", o->params.step_s, "Resampling step of both paths, s")
      ->capture_default_str();
  cmd->callback([o] {
    const engine::GroupAnalysis a = engine::AnalyzeGroups(ParseGroups(o->groups), o->params);
    const nlohmann::ordered_json stats = engine::StatsJson(a);
    Write(o->out, a, stats);
    std::printf("wrote report.md, stats.json, frechet_m.png and max_speed_mps.png to %s\n",
                o->out.c_str());
    std::printf("%s\n", stats.dump().c_str());
  });
}

}  // namespace evacsim::app
