#include "engine/analysis/tukey_hsd.h"

#include <cmath>
#include <limits>

#include "engine/analysis/one_way_anova.h"
#include "engine/analysis/studentized_range.h"

namespace evacsim::engine {

std::vector<TukeyPair> TukeyHsd(const std::vector<std::vector<double>>& groups) {
  const AnovaResult anova = OneWayAnova(groups);  // validates the groups
  const int k = static_cast<int>(groups.size());
  std::vector<double> means;
  for (const auto& group : groups) means.push_back(GroupMean(group));
  const double q_crit = StudentizedRangeQuantile(0.95, k, anova.df_within);
  std::vector<TukeyPair> pairs;
  for (size_t a = 0; a < groups.size(); ++a) {
    for (size_t b = a + 1; b < groups.size(); ++b) {
      TukeyPair pair;
      pair.a = a;
      pair.b = b;
      pair.diff = means[b] - means[a];
      const double se =
          std::sqrt(anova.ms_within / 2 * (1.0 / groups[a].size() + 1.0 / groups[b].size()));
      if (se == 0) {  // every group constant: the difference is exact
        pair.q = pair.diff == 0 ? 0 : std::numeric_limits<double>::infinity();
      } else {
        pair.q = std::abs(pair.diff) / se;
      }
      pair.p = StudentizedRangeSf(pair.q, k, anova.df_within);
      pair.lower = pair.diff - q_crit * se;
      pair.upper = pair.diff + q_crit * se;
      pairs.push_back(pair);
    }
  }
  return pairs;
}

}  // namespace evacsim::engine
