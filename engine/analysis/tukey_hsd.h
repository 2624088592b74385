// Tukey's honestly significant difference test between every pair of groups, in
// the Tukey-Kramer form for unequal group sizes (the paper's Sec. IV-D).
#pragma once

#include <cstddef>
#include <vector>

namespace evacsim::engine {

struct TukeyPair {
  size_t a, b;   // group indices, a < b
  double diff;   // mean_b - mean_a (as R's TukeyHSD reports "b-a")
  double q;      // |diff| / sqrt(ms_within / 2 * (1/n_a + 1/n_b))
  double p;      // P(Q > q) for the studentized range of k groups, df_within
  double lower;  // the 95% simultaneous confidence interval of diff
  double upper;
};

// Every pair a < b in the order (0,1), (0,2), ..., (0,k-1), (1,2), ..., using the
// one-way ANOVA's ms_within and df_within. Throws std::invalid_argument as
// OneWayAnova does. When every group is constant, a pair with different means
// has q = +infinity and p = 0, and one with equal means q = 0 and p = 1.
std::vector<TukeyPair> TukeyHsd(const std::vector<std::vector<double>>& groups);

}  // namespace evacsim::engine
