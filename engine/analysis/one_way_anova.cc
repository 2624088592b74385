#include "engine/analysis/one_way_anova.h"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine/common/statistics.h"

namespace evacsim::engine {

void CheckAnovaGroups(const std::vector<std::vector<double>>& groups) {
  if (groups.size() < 2) {
    throw std::invalid_argument("one-way ANOVA needs at least 2 groups (got " +
                                std::to_string(groups.size()) + ")");
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].size() < 2) {
      throw std::invalid_argument("one-way ANOVA: group " + std::to_string(g) + " has " +
                                  std::to_string(groups[g].size()) +
                                  " value(s); each group needs at least 2");
    }
    for (size_t i = 0; i < groups[g].size(); ++i) {
      if (!std::isfinite(groups[g][i])) {
        std::ostringstream message;
        message << "one-way ANOVA: value " << i << " of group " << g << " is not finite (got "
                << groups[g][i] << ")";
        throw std::invalid_argument(message.str());
      }
    }
  }
}

double GroupMean(const std::vector<double>& values) {
  if (values.empty()) return 0;
  const double first = values.front();
  if (std::all_of(values.begin(), values.end(), [&](double v) { return v == first; })) {
    return first;
  }
  return Mean(values);
}

AnovaResult OneWayAnova(const std::vector<std::vector<double>>& groups) {
  CheckAnovaGroups(groups);
  std::vector<double> means;
  size_t n = 0;
  double weighted = 0, ss_within = 0;
  for (const auto& group : groups) {
    means.push_back(GroupMean(group));
    for (double v : group) ss_within += (v - means.back()) * (v - means.back());
    n += group.size();
    weighted += group.size() * means.back();
  }
  const double grand = weighted / n;
  double ss_between = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    ss_between += groups[g].size() * (means[g] - grand) * (means[g] - grand);
  }
  AnovaResult r;
  r.df_between = static_cast<int>(groups.size()) - 1;
  r.df_within = static_cast<int>(n - groups.size());
  r.ss_between = ss_between;
  r.ss_within = ss_within;
  r.ms_between = ss_between / r.df_between;
  r.ms_within = ss_within / r.df_within;
  if (r.ms_within == 0) {
    // Compared exactly: grand-mean round-off leaves ss_between a little above 0.
    if (std::all_of(means.begin(), means.end(), [&](double m) { return m == means[0]; })) {
      throw std::invalid_argument(
          "one-way ANOVA: every value is the same, so F is 0/0 (no variance within or between "
          "groups)");
    }
    r.f = std::numeric_limits<double>::infinity();
    r.p = 0;
    return r;
  }
  r.f = r.ms_between / r.ms_within;
  const boost::math::fisher_f f_dist(r.df_between, r.df_within);
  r.p = boost::math::cdf(boost::math::complement(f_dist, r.f));
  return r;
}

}  // namespace evacsim::engine
