// One-way analysis of variance between groups of runs (the paper's Sec. IV-D).
#pragma once

#include <vector>

namespace evacsim::engine {

struct AnovaResult {
  double f;        // ms_between / ms_within
  double p;        // P(F(df_between, df_within) > f)
  int df_between;  // groups - 1
  int df_within;   // values - groups
  double ss_between, ss_within, ms_between, ms_within;
};

// Throws std::invalid_argument, naming the group and value, unless there are at
// least 2 groups, each of at least 2 values, all finite.
void CheckAnovaGroups(const std::vector<std::vector<double>>& groups);

// The mean of one group; exactly its value when the group is constant, so that a
// constant group has a within-group sum of squares of exactly 0.
double GroupMean(const std::vector<double>& values);

// Checks the groups as CheckAnovaGroups does. When every group is constant
// (ms_within == 0) but the means differ, f is +infinity and p is 0: the groups
// differ with certainty. When moreover all means are equal, F is 0/0 and this
// throws std::invalid_argument saying so.
AnovaResult OneWayAnova(const std::vector<std::vector<double>>& groups);

}  // namespace evacsim::engine
