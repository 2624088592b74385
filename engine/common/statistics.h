// Order statistics of a sample, as the summaries and benchmarks report them.
#pragma once

#include <vector>

namespace evacsim::engine {

// 0 for an empty sample. q in [0, 1]; linear between the order statistics.
double Percentile(std::vector<double> values, double q);
double Median(std::vector<double> values);
double Mean(const std::vector<double>& values);  // 0 for an empty sample

}  // namespace evacsim::engine
