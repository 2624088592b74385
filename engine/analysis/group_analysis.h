// `evacsim analyze`: runs in named groups, each run's Fréchet distance and
// peak human speed, and the groups compared by one-way ANOVA and Tukey HSD
// (the paper's Sec. IV-D and Fig. 9).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/one_way_anova.h"
#include "engine/analysis/path_metrics.h"
#include "engine/analysis/tukey_hsd.h"

namespace evacsim::engine {

struct RunGroup {
  std::string name;
  std::vector<std::filesystem::path> paths;  // run folders or trajectory logs
};

// One metric over every group, with its comparison.
struct MetricAnalysis {
  std::string name;                         // "frechet_m", "max_speed_mps"
  std::vector<std::vector<double>> values;  // per group, in run order
  std::optional<AnovaResult> anova;         // with two groups or more
  std::vector<TukeyPair> tukey;
  std::string not_compared;  // why there is no ANOVA (one group; no spread at all)
};

struct GroupAnalysis {
  PathMetricsParams params;
  std::vector<RunGroup> groups;
  std::vector<std::vector<std::string>> runs;  // the files read, per group
  MetricAnalysis frechet, max_speed;
};

// Reads and measures every run. Throws FileError for a run it cannot read,
// std::invalid_argument for a group of fewer than 2 runs, an unnamed or
// repeated group, or no group.
GroupAnalysis AnalyzeGroups(const std::vector<RunGroup>& groups,
                            const PathMetricsParams& params = {});

// stats.json: groups.NAME.{frechet_m, max_speed_mps: {mean, median, values}, runs},
// anova.{frechet_m, max_speed_mps}: {F, p, df_between, df_within} (null with
// one group), tukey: [{a, b, metric, diff, p}].
nlohmann::ordered_json StatsJson(const GroupAnalysis& analysis);
std::string ReportMarkdown(const GroupAnalysis& analysis);

}  // namespace evacsim::engine
