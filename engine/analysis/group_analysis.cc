#include "engine/analysis/group_analysis.h"

#include <cstdio>
#include <set>
#include <stdexcept>

#include "engine/common/statistics.h"

namespace evacsim::engine {
namespace {

void CheckGroups(const std::vector<RunGroup>& groups) {
  if (groups.empty()) throw std::invalid_argument("analyze: no group given");
  std::set<std::string> names;
  for (const RunGroup& g : groups) {
    if (g.name.empty()) throw std::invalid_argument("analyze: a group without a name");
    if (!names.insert(g.name).second) {
      throw std::invalid_argument("analyze: group " + g.name + " is given twice");
    }
    if (g.paths.size() < 2) {
      throw std::invalid_argument("analyze: group " + g.name + " needs at least 2 runs, got " +
                                  std::to_string(g.paths.size()));
    }
  }
}

// The ANOVA and Tukey HSD of a metric, with two groups or more. Samples
// without spread (every peak speed the person's set one) have none: that is
// said in the report, and the other metric is still compared.
void Compare(MetricAnalysis* m) {
  if (m->values.size() < 2) {
    m->not_compared = "one group";
    return;
  }
  try {
    m->anova = OneWayAnova(m->values);
    m->tukey = TukeyHsd(m->values);
  } catch (const std::invalid_argument& e) {
    m->anova.reset();
    m->tukey.clear();
    m->not_compared = e.what();
  }
}

nlohmann::ordered_json Summary(const std::vector<double>& values) {
  return {{"mean", Mean(values)}, {"median", Median(values)}, {"values", values}};
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[128];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

void ReportMetric(const GroupAnalysis& a, const MetricAnalysis& m, const char* title,
                  const char* unit, std::string* out) {
  *out += std::string("\n## ") + title + "\n\n| group | runs | mean " + unit + " | median " + unit +
          " |\n| --- | --- | --- | --- |\n";
  for (size_t g = 0; g < a.groups.size(); ++g) {
    *out += "| " + a.groups[g].name + " | " + std::to_string(m.values[g].size()) + " | " +
            Format("%.3f | %.3f |\n", Mean(m.values[g]), Median(m.values[g]));
  }
  if (!m.anova) {
    *out += "\nNot compared: " + m.not_compared + ".\n";
    return;
  }
  *out += "\nOne-way ANOVA: F(" + std::to_string(m.anova->df_between) + ", " +
          std::to_string(m.anova->df_within) + ") = " +
          Format(
              "%.3f, p = %.4g.\n\n| a | b | diff (b - a) | p (Tukey HSD) |\n| --- | --- | --- | "
              "--- |\n",
              m.anova->f, m.anova->p);
  for (const TukeyPair& t : m.tukey) {
    *out += "| " + a.groups[t.a].name + " | " + a.groups[t.b].name + " | " +
            Format("%.3f | %.4g |\n", t.diff, t.p);
  }
}

}  // namespace

GroupAnalysis AnalyzeGroups(const std::vector<RunGroup>& groups, const PathMetricsParams& params) {
  CheckGroups(groups);
  params.Validate();
  GroupAnalysis a;
  a.params = params;
  a.groups = groups;
  a.frechet.name = "frechet_m";
  a.max_speed.name = "max_speed_mps";
  for (const RunGroup& g : groups) {
    a.runs.emplace_back();
    a.frechet.values.emplace_back();
    a.max_speed.values.emplace_back();
    for (const std::filesystem::path& path : g.paths) {
      const RunPaths run = ReadRunPaths(path);
      const RunMetrics m = AnalyzeRun(run, params);
      a.runs.back().push_back(run.source);
      a.frechet.values.back().push_back(m.frechet_m);
      a.max_speed.values.back().push_back(m.max_speed_mps);
    }
  }
  Compare(&a.frechet);
  Compare(&a.max_speed);
  return a;
}

nlohmann::ordered_json StatsJson(const GroupAnalysis& a) {
  nlohmann::ordered_json j;
  for (size_t g = 0; g < a.groups.size(); ++g) {
    nlohmann::ordered_json& group = j["groups"][a.groups[g].name];
    group["frechet_m"] = Summary(a.frechet.values[g]);
    group["max_speed_mps"] = Summary(a.max_speed.values[g]);
    group["runs"] = a.runs[g];
  }
  j["tukey"] = nlohmann::ordered_json::array();
  for (const MetricAnalysis* m : {&a.frechet, &a.max_speed}) {
    j["anova"][m->name] = nullptr;
    if (!m->anova) continue;
    j["anova"][m->name] = {{"F", m->anova->f},
                           {"p", m->anova->p},
                           {"df_between", m->anova->df_between},
                           {"df_within", m->anova->df_within}};
    for (const TukeyPair& t : m->tukey) {
      j["tukey"].push_back({{"a", a.groups[t.a].name},
                            {"b", a.groups[t.b].name},
                            {"metric", m->name},
                            {"diff", t.diff},
                            {"p", t.p}});
    }
  }
  return j;
}

std::string ReportMarkdown(const GroupAnalysis& a) {
  std::string out =
      "# Trajectory analysis\n\nPer run, both paths resampled every " +
      Format("%g s and smoothed by a %g s moving average", a.params.step_s, a.params.window_s) +
      ": the discrete Fréchet distance between the human's and the robot's "
      "paths, and the human's peak speed.\n";
  ReportMetric(a, a.frechet, "Fréchet distance", "m", &out);
  ReportMetric(a, a.max_speed, "Peak human speed", "m/s", &out);
  return out;
}

}  // namespace evacsim::engine
